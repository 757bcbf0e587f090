// The StateSets a non-linear deformation pushes during cull (internal).
#pragma once

#include "cull/PathCache.h"

namespace osgUtil
{
class CullVisitor;
}

namespace osgTrilinear
{

/** The StateSet of an outermost path for one cull visitor, made on first use: the outer stage
 *  (the node's grid texture), the model-view matrix at the node, the program and the lighting
 *  defines of the state that reaches the node (resolved from the cull visitor's state graph). */
osg::StateSet* outermostStateSet(DeformationPath& entry, const GridTexture& outer,
                                 DeformationNode::EvaluationMode mode, osgUtil::CullVisitor& cv,
                                 const FrameMark& frame);

/** The StateSet of a nested path for this frame (of its pair, see PushedPair): its
 *  inner stage (bound again when the path's innerVersion moved on; everything else is inherited
 *  from the outermost path's StateSet). */
osg::StateSet* nestedStateSet(DeformationPath& entry, const osgUtil::CullVisitor& cv);

} // namespace osgTrilinear

namespace osgTrilinear
{

/** The normal method of the nearest deformation node on the path (from its end) that sets one. */
DeformationNode::NormalMethod resolveNormalMethod(const osg::NodePath& path);

/** Makes paths resolve their normal methods again (normalMethodEpoch()). */
void bumpNormalMethodEpoch();

} // namespace osgTrilinear
