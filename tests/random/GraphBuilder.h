// SPDX-License-Identifier: MIT
// Runs a scenario's operations on a real graph (RandomScenario.h): the nodes, their StateSets
// from the drop-in corpus's vocabulary, and the edits.
//
// Every space of the graph keeps its content inside the ball of radius ContentRadius around its
// origin: leaves are drawn inside it, matrices are rotations with a uniform scale in [0.85, 1]
// and a translation that keeps the ball inside itself, and deformations are 0.8 times a
// rotation plus a translation of at most 0.03 and a smooth wave of at most 0.04 per axis
// (0.8 * 0.6 + 0.03 + 0.04 * sqrt(3) < 0.6), over domains of half extent 0.7 to 1.2 that an
// edit only grows (the shape then shrinks). So every deformation's content lies inside its domain,
// where HARDWARE (which clamps outside the domain) and PRECISE agree with the exact evaluation,
// and nested content lies inside the outer domains. Matrices and linear cuboids stay conformal.
// Other deformations can be affine without being conformal: every "bent" cuboid is (the corners
// of its shape, a rotation plus one wave per axis along one other axis, form a parallelepiped),
// and so is a one-cell grid or an identity grid whose domain grew. Such a node takes OSG's
// matrix path, where a normal follows the inverse transpose, not J n: the oracle does the same
// (PathOracle.h).
#pragma once

#include "RandomScenario.h"

#include <osgTrilinear/DeformationNode>
#include <osgTrilinear/attachment/UpdateAttachment>

#include <osg/Group>
#include <osgAnimation/MorphGeometry>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace figure
{
struct Figure;
}

namespace randomgraph
{

constexpr double ContentRadius = 0.6;

/** The node mask of the attachments' hosts (hosts()): the update traversal reaches them, the
 *  pictures' cull masks leave them out. */
constexpr unsigned int HostMask = 0x40000000u;

/** The node mask bits the shadowed passes' ShadowedScene reads: receivers and casters (a
 *  CastsNoShadow operation clears the second). */
constexpr unsigned int ReceivesShadowMask = 0x1u, CastsShadowMask = 0x2u;

/** The folder of this process where PagedLOD children are written (made on first use, emptied
 *  and removed at exit). */
const std::string& pagedFolder();

class GraphBuilder
{
public:
    GraphBuilder();

    /** The scene: the root group of the scenario (parent -1). */
    osg::Group* root() const { return _root.get(); }

    /** The skeletons (with their skinned figures) and the morph geometries that the
     *  attachments take as hosts: updated before the scene, drawn nowhere (HostMask). */
    osg::Group* hosts() const { return _hosts.get(); }

    /** The oracle's update: the hosts' update traversal (skeletons, skinning), then every
     *  attachment's refresh() (and every UpdateAttachment's, on its grid) through the public API,
     *  whether the graph reaches it or not. */
    void updateHostsAndRefresh(unsigned int frame);

    /** Runs one operation; false when it did nothing (its nodes gone, a cycle refused). */
    bool apply(const Op& op);

    /** Releases the GL objects of every node made, in the graph or not (see DifferentialRun). */
    void releaseGLObjects(osg::State* state) const;

    /** The normal method every deformation follows (DIRECT where nodes inherit). */
    osgTrilinear::DeformationNode::NormalMethod normalMethod() const { return _normalMethod; }

private:
    struct Info
    {
        NodeKind kind;
        std::uint32_t shape = 0;              ///< seed of the deformation's current shape
        osg::Vec3d sampledHalf;               ///< domain half extents the shape was sampled on
        std::shared_ptr<figure::Figure> host; ///< an attachment's skinned figure
        osg::ref_ptr<osgAnimation::MorphGeometry> morph;     ///< a morph attachment's host
        osg::ref_ptr<osgTrilinear::UpdateAttachment> driver; ///< and its grid's driver
    };

    osg::Node* node(int id) const;
    osg::Group* group(int id) const;
    void makeNode(const Op& op);
    osg::ref_ptr<osg::Node> makeAttachment(std::mt19937& rng, const osg::Vec3d& half, Info& info);
    osg::ref_ptr<osg::Node> makeMorphAttachment(std::mt19937& rng, const osg::Vec3d& half,
                                                Info& info);
    bool link(osg::Group* parent, osg::Node* child, std::uint32_t seed);
    bool edit(const Op& op);
    bool editDeformation(const Op& op, osgTrilinear::DeformationNode& d, Info& info);
    void applyNormalMethod(osgTrilinear::DeformationNode& d, std::uint32_t seed) const;

    osg::ref_ptr<osg::Group> _root, _hosts;
    std::map<int, osg::ref_ptr<osg::Node>> _nodes;
    std::map<int, Info> _info;
    osgTrilinear::DeformationNode::NormalMethod _normalMethod =
        osgTrilinear::DeformationNode::DIRECT;
};

} // namespace randomgraph
