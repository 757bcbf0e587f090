// SPDX-License-Identifier: MIT
// The CPU path of a non-linear deformation: where the context cannot run the GPU path, and for
// picking, the subgraph is deformed on the CPU into a plain copy (internal).
#pragma once

#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationNode>

#include <OpenThreads/Mutex>

#include <memory>

namespace osgUtil
{
class CullVisitor;
class IntersectionVisitor;
} // namespace osgUtil

namespace osgTrilinear
{

/** Whether this cull visitor's context runs the GPU path; warns once per context that cannot. */
bool usesGpuPath(const osgUtil::CullVisitor& cv);

/** The children of node deformed into its parent space by the exact nested evaluation, for
 *  drawing and picking: the float vertices relative to the centre of the deformed box, below a
 *  MatrixTransform to it (precise far from the origin). With origins, the
 *  copy's own two nodes above the baked children map to null (no original). */
osg::ref_ptr<osg::Node> bakeChildren(DeformationNode& node, DeformationNode::NormalMethod method,
                                     BakeOrigins* origins = nullptr);

/** The copy the CPU path draws: bakeChildren() with each baked geometry drawn through a
 *  callback that, at its first draw in a context, makes the state set every vertex array again.
 *  (OSG 3.6's VertexArrayState skips setting an array whose address and modified count equal
 *  those of the array it set last. The copies are replaced during the cull, so a new copy's array
 *  can take the address of a freed one; drawn through the freed array's pointers, into a deleted
 *  buffer object, it crashes the driver.) */
osg::ref_ptr<osg::Node> bakeChildrenForDrawing(DeformationNode& node,
                                               DeformationNode::NormalMethod method);

/** Picking: intersects the visitor with a baked copy and reports hits on the originals. */
class PickingCopy
{
public:
    void intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv);
    void releaseGLObjects(osg::State* state) const;

private:
    osg::ref_ptr<osg::Node> _baked;
    std::shared_ptr<const BakeOrigins> _origins;
    std::size_t _signature = 0;
    OpenThreads::Mutex _mutex; ///< intersection visitors of several threads meet on one node
};

} // namespace osgTrilinear
