// SPDX-License-Identifier: MIT
// Depth sorting below a non-linear deformation by the deformed depth of each drawable (internal).
#pragma once

#include "cull/DeformedSpace.h"

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace osg
{
class StateSet;
}

namespace osgUtil
{
class CullVisitor;
class RenderBin;
class RenderStage;
class StateGraph;
} // namespace osgUtil

namespace osgTrilinear
{

/** The render bins that sort by depth, and how many state graphs each held, before an outermost
 *  deformation's subgraph is culled. */
struct DepthSortMark
{
    osgUtil::RenderStage* stage = nullptr;
    std::vector<std::pair<const osgUtil::RenderBin*, std::size_t>> bins;
};

DepthSortMark markDepthSorted(osgUtil::CullVisitor& cv);

class DeformationPath;

/** Marks a nested deformation's StateSet with its path (its user data), so that the depths of the
 *  leaves below it are placed through its inner stage. */
void markNestedStateSet(osg::StateSet& stateSet, const std::shared_ptr<DeformationPath>& path);

/**
 * After the subgraph is culled: the render leaves it added to render bins that sort by depth
 * (the transparent bin, any bin sorting back to front or front to back) get the deformed depth of
 * their drawable's bound centre (osgUtil::CullVisitor's depth of the undeformed one is of the
 * inner model-view matrix). root is the outermost deformation's state graph node; leaves below
 * the StateSet of a nested deformation (markNestedStateSet()) are placed through its inner stage.
 * Bins that do not sort by depth, and subgraphs that add nothing to those that do, cost a look at
 * the stage's bins.
 */
void deformDepths(const DepthSortMark& mark, osgUtil::CullVisitor& cv,
                  const osgUtil::StateGraph& root, const DeformedSpace& space);

} // namespace osgTrilinear
