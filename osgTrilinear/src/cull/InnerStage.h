// The inner stage of a nested path: its node's local space mapped into the outermost
// deformation's local space (internal).
#pragma once

#include "cull/PathCache.h"

namespace osgTrilinear
{

/**
 * Composes the inner stage of entry (whose parent is set): the linear transforms between the
 * parent and the node (exact), the node's grid, and the parent's inner stage (exact when the
 * parent is outermost, else error-bounded by math::compose). Fills entry.inner, kind, error and
 * the cuboid uniform or the inner texture (relative on the GPU: from the node's domain origin to
 * the outermost path's); counts one composition. Returns false (warned) when
 * the composition failed; the entry keeps its last valid stage then.
 */
bool composeInnerStage(const DeformationNode& node, DeformationPath& entry);

/** The path's outermost ancestor (the entry itself for an outermost path). */
const DeformationPath& outermostOf(const DeformationPath& entry);

/** The uniform value of an identity inner stage (outermost StateSets hold it for drawables that
 *  sit directly below the outermost deformation while nested paths exist). */
osg::Uniform* identityInnerCuboid();

/** The name of the uniform array of an inner cuboid. */
extern const char* const InnerCuboidUniform;

} // namespace osgTrilinear
