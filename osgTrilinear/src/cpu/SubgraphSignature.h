// SPDX-License-Identifier: MIT
// What a subgraph's CPU-deformed copy depends on (internal).
#pragma once

#include <osg/Node>

#include <cstddef>

namespace osgTrilinear
{

class DeformationNode;

/** A hash of a deformation node's subgraph: structure, matrices, deformation revisions, switch
 *  values, LOD ranges, vertex arrays. A new value means a baked copy is out of date. */
std::size_t subgraphSignature(const DeformationNode& node);

} // namespace osgTrilinear
