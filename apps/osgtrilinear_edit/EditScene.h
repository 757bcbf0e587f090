// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The scene work of osgtrilinear_edit: loading, new lattices around a model, the cages, saving
// and baking. No display here: the program's main() adds the viewer.
#pragma once

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/lattice/LatticeCage>

#include <osg/Group>

#include <string>
#include <vector>

namespace edit
{

/** Loads a model with osgDB; null (and a message in error) on failure. */
osg::ref_ptr<osg::Node> loadModel(const std::string& file, std::string& error);

/**
 * A new DeformationGrid around model (which becomes its child): the domain is the model's
 * bounding box (axes of zero extent padded as the .deform pseudo-loader pads them). kind is empty
 * for the identity lattice of resolution res, or a pseudo-loader kind with its arguments
 * ("twist(90)", "bend(45,y)"), sampled at res (all zero: the kind's default resolution).
 */
osg::ref_ptr<osgTrilinear::DeformationGrid> wrapModel(osg::Node* model, const std::string& kind,
                                                      const osg::Vec3i& res, std::string& error);

/** Every DeformationNode below node (node included), in traversal order. */
std::vector<osgTrilinear::DeformationNode*> findDeformations(osg::Node* node);

/** One cage per deformation, in a group to add beside the model. */
osg::ref_ptr<osg::Group> makeCages(const std::vector<osgTrilinear::DeformationNode*>& nodes,
                                   std::vector<osgTrilinear::LatticeCage*>& cages);

/** A few lines on each deformation (class, resolution, points, linearity, folded cells). */
std::string describe(const std::vector<osgTrilinear::DeformationNode*>& nodes);

/** Writes the scene with its deformations; fails (with a message) when the serializer plugin
 *  that the nodes need cannot be found, instead of osgDB's silent "Unsupported wrapper". */
bool saveScene(const osg::Node& scene, const std::string& file, std::string& error);

/** Writes the scene baked into plain geometry (osgTrilinear::bakeDeformations). */
bool bakeScene(const osg::Node& scene, const std::string& file, std::string& error);

} // namespace edit
