// SPDX-License-Identifier: MIT
// The inner stage of a nested path: its node's local space mapped into the outermost
// deformation's local space (internal).
#pragma once

#include "cull/PathCache.h"

namespace osgTrilinear
{

/**
 * Composes the inner stage of entry (whose parent and inputs are set): the linear transforms
 * between the parent and the node (exact), the node's grid, and the parent's inner stage (exact
 * when the parent is outermost, else error-bounded by math::compose). Sets the entry's inner
 * stage and writes the cuboid uniform or the inner texture (relative on the GPU: from the node's
 * domain origin to pointOrigin, the outermost path's); counts one composition. Returns false
 * (warned) when the composition failed; the entry keeps its last valid stage then. Called with
 * the entry's cache lock held; the parent's stage is read without its lock (a path's stage
 * changes only in the first cull step of a frame that reaches it, see PathCache).
 */
bool composeInnerStage(const DeformationNode& node, DeformationPath& entry,
                       const math::Vec3& pointOrigin);

/** The uniform value of an identity inner stage (outermost StateSets hold it for drawables that
 *  sit directly below the outermost deformation while nested paths exist). */
osg::Uniform* identityInnerCuboid();

/** The name of the uniform array of an inner cuboid. */
extern const char* const InnerCuboidUniform;

} // namespace osgTrilinear
