// SPDX-License-Identifier: MIT
// The oracle of the differential test: every root-to-leaf path of a graph evaluated exactly by
// the math core (the nested evaluation N1(N2(...Nk(x))) of every vertex, matrices included;
// normals by the product of the nodes' Jacobians: the non-linear deformations and what lies
// between them by the path's normal method, the linear parts above and below them by their
// inverse transposes as OSG's normal matrix takes them) and drawn as plain geometry by plain
// OpenSceneGraph. The oracle graph holds no osgTrilinear node and no transform: a chain of plain
// osg::Groups per path with the path's StateSets, so that the state below a deformation is what
// plain OSG makes of it.
#pragma once

#include <osgTrilinear/DeformationNode>

#include <osg/Group>

namespace randomgraph
{

struct OracleGraph
{
    osg::ref_ptr<osg::Group> root;
    unsigned int paths = 0;           ///< root-to-drawable paths drawn
    unsigned int deformedPaths = 0;   ///< of those, paths below a non-linear deformation
    unsigned int nestedPaths = 0;     ///< below two or more non-linear deformations
    unsigned int attachedPaths = 0;   ///< below an attachment
    unsigned int pagedPaths = 0;      ///< through a PagedLOD
    unsigned int twistedPaths = 0;    ///< below a twist grid (named "TwistGrid#...")
    unsigned int morphedPaths = 0;    ///< below a grid an UpdateAttachment drives (a morph host)
    unsigned int controlledPaths = 0; ///< below a strength under 1 or a cubic grid's other rule
};

/** The oracle of the graph below root (Switch values and LOD ranges of 0 included, other LOD
 *  children left out: the generator's ranges are all or nothing; a PagedLOD's children not
 *  loaded are read from their files). */
OracleGraph buildPathOracle(osg::Node* root, osgTrilinear::DeformationNode::NormalMethod method);

} // namespace randomgraph
