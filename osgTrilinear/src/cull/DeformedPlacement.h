// SPDX-License-Identifier: MIT
// LODs, billboards and AutoTransforms below a non-linear deformation, placed where the
// deformation puts them (internal).
#pragma once

#include "cull/DeformedSpace.h"

namespace osg
{
class Group;
class Node;
} // namespace osg

namespace osgUtil
{
class CullVisitor;
}

namespace osgTrilinear
{

/**
 * Culls node's children as node.osg::Group::traverse(cv) does, with the nodes that OpenSceneGraph
 * places from the model-view matrix placed by the deformation (space) instead:
 * - osg::LOD and osg::PagedLOD select their children with OSG's formula (distance to the view
 *   point, or pixel size on screen) at the deformed centre, expressed in the LOD's own frame by
 *   its linear transforms;
 * - osg::Billboard and osg::AutoTransform compute their matrices as OSG does, with the
 *   deformation's local affine map at their position as the model-view matrix (its eye point, up
 *   direction and pixel size), so that they face the eye where the deformation puts them.
 * The groups and transforms on the way (osg::Group, Switch, MatrixTransform,
 * PositionAttitudeTransform) are culled the way osgUtil::CullVisitor culls them; any other node,
 * a node with a cull callback and a transform with an absolute reference frame are handed to the
 * cull visitor as they are (what lies below them sees the inner model-view matrix).
 */
void cullChildrenPlaced(osg::Group& node, osgUtil::CullVisitor& cv, const DeformedSpace& space);

} // namespace osgTrilinear
