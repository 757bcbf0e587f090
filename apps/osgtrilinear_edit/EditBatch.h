// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The batch edits of osgtrilinear_edit: control points moved by index (--move), set (--set), and
// named poses keyed at times (--pose) that become an osgTrilinear::UpdateLattice animation
// written with the scene (played once). Edits run in the order of the command line (and of an
// --edits file).
#pragma once

#include <osgTrilinear/DeformationNode>
#include <osgTrilinear/lattice/UpdateLattice>

#include <osg/Node>

#include <string>
#include <vector>

namespace edit
{

struct Edit
{
    enum Kind
    {
        MOVE, ///< point (i, j, k) += (x, y, z)
        SET,  ///< point (i, j, k) = (x, y, z)
        POSE  ///< the current points as pose `name`, keyed at `time` seconds
    };
    Kind kind = MOVE;
    int i = 0, j = 0, k = 0;
    double x = 0.0, y = 0.0, z = 0.0;
    std::string name;
    double time = 0.0;
};

/** The UpdateLattice of node that poses are recorded into: its own, or a new one named after the
 *  node (set as its update callback); null with a message when node has another callback. */
osgTrilinear::UpdateLattice* poseCallback(osgTrilinear::DeformationNode& node, std::string& error);

/** Parses one edit: kind "move", "set" or "pose" and its comma-separated arguments
 *  ("1,0,2,0.5,0,0", "bent,1.5"); false with a message naming the mistake. */
bool parseEdit(const std::string& kind, const std::string& arguments, Edit& edit,
               std::string& error);

/** Reads an edits file: one edit a line ("move 1,0,2,0.5,0,0", "set ...", "pose name,time"),
 *  '#' starts a comment; false with the line number and the mistake. */
bool readEdits(const std::string& file, std::vector<Edit>& edits, std::string& error);

/**
 * Removes --move, --set, --pose and --edits (each with its argument) from argv, in order, into
 * edits (an --edits file's lines in its place); argc shrinks. False with a message on a bad edit.
 */
bool takeEdits(int& argc, char** argv, std::vector<Edit>& edits, std::string& error);

/**
 * Applies the edits to node in order. With poses, node gets an osgTrilinear::UpdateLattice (its
 * own, or a new one named after the node) holding them, and the returned scene is a group above
 * scene whose osgTrilinear::PlayingAnimationManager plays animation "edit": each pose's weight
 * channel is 1 at its pose's time and 0 at the other poses' times, so the lattice passes through
 * every pose at its time. Without poses the scene itself is returned; null with a message on a
 * bad index, a bad time order or a node that has another update callback.
 */
osg::ref_ptr<osg::Node> applyEdits(osg::Node* scene, osgTrilinear::DeformationNode& node,
                                   const std::vector<Edit>& edits, std::string& error);

} // namespace edit
