// SPDX-License-Identifier: MIT
// The StateSets a non-linear deformation pushes during cull (internal).
#pragma once

#include "cull/PathCache.h"

namespace osgUtil
{
class CullVisitor;
}

namespace osgTrilinear
{

/** The values of the path's defines in effect below a pushed StateSet (0: not set), which the
 *  nested paths below inherit: handed down the cull steps of one traversal, so that a nested
 *  step reads nothing of its parent's StateSets (another thread may be choosing them). */
struct PathDefines
{
    int normalMethod = 0; ///< OSGTRILINEAR_NORMAL_METHOD
    int inner = 0;        ///< OSGTRILINEAR_INNER
};

/** The StateSet of an outermost path for one cull visitor, made on first use: the outer stage
 *  (the node's grid texture), the model-view matrix at the node, the program and the lighting
 *  defines of the state that reaches the node (resolved from the cull visitor's state graph).
 *  below: the defines it leaves in effect. */
osg::StateSet* outermostStateSet(DeformationPath& entry, const GridTexture& outer,
                                 DeformationNode::EvaluationMode mode, osgUtil::CullVisitor& cv,
                                 const FrameMark& frame, PathDefines& below);

/** The StateSet of a nested path for this frame (of its pair, see PushedPair): its inner stage
 *  (bound again when the path's innerVersion moved on) and the defines that differ from above,
 *  those of the StateSet pushed above it (everything else is inherited from the outermost
 *  path's StateSet). below: the defines it leaves in effect. A StateSet is marked with its path
 *  when it is made (markNestedStateSet()). */
osg::StateSet* nestedStateSet(const std::shared_ptr<DeformationPath>& path,
                              const osgUtil::CullVisitor& cv, const PathDefines& above,
                              PathDefines& below);

} // namespace osgTrilinear

namespace osgTrilinear
{

/** The normal method of the nearest deformation node on the path (from its end) that sets one. */
DeformationNode::NormalMethod resolveNormalMethod(const osg::NodePath& path);

/** Makes paths resolve their normal methods again (normalMethodEpoch()). */
void bumpNormalMethodEpoch();

} // namespace osgTrilinear
