// SPDX-License-Identifier: MIT
// What a deformation node does while it is not linear (internal): its cull step (the GPU path,
// or the CPU path's deformed copy), its picking, and the GL objects it holds for them: paths,
// its grid on the GPU, the CPU copies. DeformationNode hands these over when its grid is not
// affine (an affine node culls and picks as a matrix).
#pragma once

#include <osgTrilinear/DeformationNode>

#include "cpu/CpuDeformation.h"
#include "cull/GridTexture.h"
#include "cull/PathCache.h"
#include "nodes/DeformedBounds.h"
#include "state/FixedFunctionState.h"
#include "state/ProgramBinding.h"

#include <vector>

namespace osgUtil
{
class CullVisitor;
class IntersectionVisitor;
} // namespace osgUtil

namespace osgTrilinear
{

class NonLinearImplementation
{
public:
    /** The node's cull step: pushes the path's StateSet and an identity model-view matrix, and
     *  traverses the children (on the CPU path: a deformed copy of them). gpu: the caller
     *  already knows that the context runs the GPU path. */
    void cull(DeformationNode& node, osgUtil::CullVisitor& cv, bool gpu = false);

    /** Whether the cull visitor's context takes the GPU path (else the CPU path, warned once). */
    bool usesGpu(const osgUtil::CullVisitor& cv) const { return usesGpuPath(cv); }

    void intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv);
    void dirtySubgraphState();
    void resizeGLObjectBuffers(unsigned int maxSize);
    void releaseGLObjects(osg::State* state) const;

private:
    /** The path being culled, its inner stage composed again if its inputs changed (a shared
     *  nested path only in the first step of a frame that reaches it); null when no valid
     *  stage exists. parent: the path of the non-linear deformation being culled above
     *  (null: this one is outermost), outermost: the outermost one of the traversal; perView:
     *  the outermost one's subgraph holds a transform that follows the camera (a nested path is
     *  then kept per view, PathCache::find()). A cache reached anew goes into reached, paths let
     *  go into dropped. Called with the node's lock held (_paths.mutex()). */
    std::shared_ptr<DeformationPath> enterPath(DeformationNode& node, osgUtil::CullVisitor& cv,
                                               const FrameMark& frame,
                                               const std::shared_ptr<DeformationPath>& parent,
                                               DeformationPath* outermost, bool perView,
                                               ReachedCaches& reached, PathCache::Entries& dropped);
    void updateOuterStage(const DeformationNode& node);
    /** Looks for a fold once per revision of the node's grid (lock held). */
    void checkFold(const DeformationNode& node);
    void prepareSubgraph(DeformationNode& node);
    void cullOnCpu(DeformationNode& node, osgUtil::CullVisitor& cv, ReachedCaches& reached);

    ProgramBinding _programs; ///< application programs: derived programs, CPU fallback
    /** The node's paths; its lock (mutex()) guards them and the members below. */
    PathCache _paths;
    /** The node's own grid: the outer stage of every path on which it is outermost (made when
     *  the node is first outermost on a path). */
    std::unique_ptr<GridTexture> _outer;
    unsigned int _outerRevision = ~0u;
    unsigned int _foldRevision = ~0u;
    bool _foldReported = false; ///< a fold of this node was reported (once per node)
    /** The matrix between this node and the deformation above differed between the views of
     *  one frame on a shared path: its nested paths are kept per view (enterPath()). */
    bool _nestedPerView = false;
    /** The defines mirrored from the StateSets below (and whether _programs has anything to
     *  look at after the subgraph's cull). */
    SubgraphStateWatch _subgraphState{&ProgramBinding::concerns};
    PickingCopy _picking;
    /** The render leaf of the deformed box below a ShadowedScene (outermost paths). */
    DeformedBoundsLeaf _boundsLeaf;
};

} // namespace osgTrilinear
