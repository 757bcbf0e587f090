// SPDX-License-Identifier: MIT
#include "cull/NonLinearImplementation.h"

#include <osgTrilinear/Convert>

#include "cpu/SubgraphSignature.h"
#include "cull/Counters.h"
#include "cull/DeformedCulling.h"
#include "cull/DeformedDepth.h"
#include "cull/DeformedPlacement.h"
#include "cull/FoldCheck.h"
#include "cull/InnerStage.h"
#include "cull/PathStateSets.h"
#include "cull/PositionalState.h"
#include "state/ProgramAdapter.h"
#include "state/ReachingState.h"

#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <optional>

namespace osgTrilinear
{

namespace
{

// The non-linear deformations entered by the cull visitors of this thread, innermost last.
// What a nested step needs of the steps above comes from here, not from their paths' mutable
// state, which other threads' steps on those paths may be changing.
struct Active
{
    const osgUtil::CullVisitor* cv;
    std::shared_ptr<DeformationPath> path;
    DeformationPath* outermost; ///< the outermost path of this traversal (held by it)
    PathDefines defines;        ///< what its StateSet leaves in effect below
    DeformedSpace space;        ///< where the frames below land in eye space
    bool placed;                ///< the subgraph holds LODs, billboards or AutoTransforms
    bool perView;    ///< the subgraph holds transforms that follow the camera (paths per view)
    FrameMark frame; ///< frameMarkOf(cv) when it was entered
    const osgUtil::RenderStage* stage; ///< the render stage it was entered in
};

// What the cull steps of one thread share: the active deformations, and the caches they reached
// anew, filed with the registry when the thread's outermost step ends.
struct CullThread
{
    std::vector<Active> active;
    ReachedCaches reached;
};
// (Read once per cull step: each access of a thread_local in a shared library is a call.)
thread_local CullThread t_cull;

// Files what the steps reached when the outermost step of the thread ends (after every lock).
struct FileReached
{
    explicit FileReached(ReachedCaches* reached) : _reached(reached) {}
    ~FileReached()
    {
        if (_reached && !_reached->empty())
            PathCache::file(*_reached);
    }
    ReachedCaches* _reached;
};

const Active* activeEntry(const std::vector<Active>& active, const osgUtil::CullVisitor* cv)
{
    for (auto it = active.rbegin(); it != active.rend(); ++it)
        if (it->cv == cv)
            return &*it;
    return nullptr;
}

// The path is active while its subgraph is traversed.
struct ActivePath
{
    ActivePath(std::vector<Active>& active, const Active& entry) : _active(active)
    {
        _active.push_back(entry);
    }
    ~ActivePath() { _active.pop_back(); }
    std::vector<Active>& _active;
};

// The space below the node on the path entered: the outermost deformation's grid and
// model-view matrix, and for a nested path (parent: the deformation above) its inner stage.
DeformedSpace spaceBelow(const DeformationNode& node, const DeformationPath& entry,
                         const osgUtil::CullVisitor& cv, bool placed, const Active* parent)
{
    // (Copied from the parent's in place: no identity matrices made to be overwritten.)
    DeformedSpace space = parent ? parent->space : DeformedSpace();
    if (parent)
    {
        if (placed) // (only the placement of LODs reads it)
            space.innerLinear =
                parent->space.inner ? entry.between() * parent->space.innerLinear : entry.between();
        space.inner = &entry.inner();
    }
    else
    {
        space.outer = &node.getGrid();
        space.outerModelView = *cv.getModelViewMatrix();
        space.referenceViewPoint = cv.getReferenceViewPoint();
    }
    space.origin = convert::toOsg(entry.domainOrigin());
    return space;
}

// The render leaves below a state graph: what a cull step added below its StateSet.
std::size_t leavesBelow(const osgUtil::StateGraph& graph)
{
    std::size_t n = graph._leaves.size();
    for (const auto& child : graph._children)
        n += leavesBelow(*child.second);
    return n;
}

// The view point stacks of the cull visitor (osg::CullStack's, protected), reached through a
// class derived from it.
struct ViewPointStacks : osgUtil::CullVisitor
{
    static void setBack(osgUtil::CullVisitor& cv, const osg::Vec3& reference,
                        const osg::Vec3& viewPoint)
    {
        (cv.*(&ViewPointStacks::_referenceViewPoints)).back() = reference;
        (cv.*(&ViewPointStacks::_viewPointStack)).back() = viewPoint;
    }
};

// Pushes the translation to the local origin as the model-view matrix below, keeping the view
// point (what ABSOLUTE_RF_INHERIT_VIEWPOINT does) without OSG's inversion of the model-view
// matrix above: the cull stack keeps the local view point (the reference view point through
// the inverse model-view matrix) for every matrix pushed, so the reference view point below is
// that point through the translation.
void pushLocalOrigin(osgUtil::CullVisitor& cv, osg::RefMatrix* toLocalOrigin,
                     const math::Vec3& origin)
{
    const osg::Vec3d viewPoint(cv.getViewPointLocal());
    cv.pushModelViewMatrix(toLocalOrigin, osg::Transform::ABSOLUTE_RF);
    const osg::Vec3d o(origin.x, origin.y, origin.z);
    const osg::Vec3 reference(viewPoint - o);
    ViewPointStacks::setBack(cv, reference, osg::Vec3(osg::Vec3d(reference) + o));
}

unsigned int frameNumber(const osgUtil::CullVisitor& cv)
{
    return cv.getFrameStamp() ? cv.getFrameStamp()->getFrameNumber() : 0;
}

} // namespace

void NonLinearImplementation::cull(DeformationNode& node, osgUtil::CullVisitor& cv, bool gpu)
{
    // (Programs and the GPU path are checked by the outermost deformation, for its whole
    // subgraph.)
    CullThread& thread = t_cull;
    std::vector<Active>& actives = thread.active;
    const Active* above = activeEntry(actives, &cv);
    const FileReached filing(above ? nullptr : &thread.reached);
    if (!above && ((!gpu && !usesGpuPath(cv)) || _programs.needsCpu(cv)))
    {
        cullOnCpu(node, cv, thread.reached);
        return;
    }
    // (Before the path's StateSet is resolved: what they push is state above the deformation.)
    std::optional<DeformedStateFrustums> stateFrustums;
    if (DeformedStateFrustums::needed(cv, !above))
        stateFrustums.emplace(node, cv);
    std::shared_ptr<DeformationPath> entry;
    osg::StateSet* stateSet = nullptr;
    PathDefines defines;
    PathCache::Entries dropped; // released after the locks
    bool placedBelow = false;
    bool turningBelow = false;
    bool programsBelow = true;
    osg::ref_ptr<osg::Drawable> boundsLeaf;
    // Below an active deformation of the same render stage the frame is the one it found (and
    // began).
    const bool frameBegun = above && above->stage == cv.getRenderStage();
    const FrameMark frame = frameBegun ? above->frame : frameMarkOf(cv);
    if (!frameBegun)
        PathCache::beginFrame(frame, dropped);
    {
        // The node's own lock: another camera's cull thread may be culling this node too (its
        // paths, the watch, the same nested StateSet).
        const OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_paths.mutex());
        entry = enterPath(node, cv, frame, above ? above->path : nullptr,
                          above ? above->outermost : nullptr, above && above->perView,
                          thread.reached, dropped);
        if (!entry)
        {
            _paths.stepDone();
            return; // no valid stage to draw with (warned)
        }
        stateSet = entry->isNested() ? nestedStateSet(entry, cv, above->defines, defines)
                                     : outermostStateSet(*entry, *_outer, node.getEvaluationMode(),
                                                         cv, frame, defines);
        if (!entry->isNested() && entry->belowShadowedScene())
        {
            node.getBound();
            if (node.getDeformedBox().valid())
                boundsLeaf = _boundsLeaf.drawableFor(node.getDeformedBox());
        }
        placedBelow = _subgraphState.hasPlacedNodes();
        turningBelow = _subgraphState.hasViewDependentTransforms();
        programsBelow = _subgraphState.mayHoldPrograms();
        _paths.stepDone();
    }
    const DeformedCulling culling(node, cv, !entry->isNested());
    // (Held by the model-view stack until this step returns.)
    const osg::RefMatrix& modelView = *cv.getModelViewMatrix();
    const Active* parent = entry->isNested() ? above : nullptr; // (entry's parent is above's path)
    const bool placed = parent ? parent->placed : placedBelow;
    // (A nested path kept per view makes the paths below it per view too.)
    const bool perView = parent ? parent->perView || entry->cullView() : turningBelow;
    const Active active{&cv,
                        entry,
                        parent ? parent->outermost : entry.get(),
                        defines,
                        spaceBelow(node, *entry, cv, placed, parent),
                        placed,
                        perView,
                        frame,
                        cv.getRenderStage()};
    cv.pushStateSet(stateSet);
    // The view point below is the undeformed eye (OSG's LOD and paging distances of nodes the
    // placement below does not handle), the eye point the domain origin.
    pushLocalOrigin(cv, entry->toLocalOrigin(), entry->domainOrigin());
    // Application programs below the outermost deformation draw with derived programs.
    osgUtil::StateGraph* programRoot = entry->isNested() ? nullptr : cv.getCurrentStateGraph();
    if (programRoot)
        _programs.beginSubgraph(*programRoot);
    const DepthSortMark depthSorted = programRoot ? markDepthSorted(cv) : DepthSortMark();
    // (A shadow camera's traversal mask may leave every drawable below out: no box then.)
    const std::size_t leavesBefore = boundsLeaf && programRoot ? leavesBelow(*programRoot) : 0;
    {
        const ActivePath activePath(actives, active);
        const PositionalStateMark positional = markPositionalState(cv);
        if (active.placed)
            cullChildrenPlaced(node, cv, active.space);
        else
            node.osg::Transform::traverse(cv);
        deformPositionalState(positional, cv, entry->isNested() ? entry->inner() : node.getGrid(),
                              !entry->isNested(), modelView, convert::toOsg(entry->domainOrigin()));
    }
    if (programRoot)
        defineTexGenNodeModes(cv, programRoot->_parent, *stateSet);
    // (The walk of the state graph below looks for what the subgraph's StateSets held at the
    // watch's walk this frame; where nothing could be there, it is passed over.)
    const bool programsAdapted =
        !programRoot || !programsBelow ||
        _programs.endSubgraph(*programRoot, node.getEvaluationMode(), cv.getState());
    if (programRoot && programsAdapted)
        deformDepths(depthSorted, cv, *programRoot, active.space);
    cv.popModelViewMatrix();
    cv.popStateSet();
    // Where a shadow technique reading the leaves' boxes finds the content, if it drew any.
    if (boundsLeaf && programRoot && leavesBelow(*programRoot) > leavesBefore)
        cv.addDrawableAndDepth(boundsLeaf.get(), const_cast<osg::RefMatrix*>(&modelView), 0.0f);
    if (!programsAdapted) // a program below cannot be adapted: this frame's leaves were removed
        cullOnCpu(node, cv, thread.reached);
}

std::shared_ptr<DeformationPath> NonLinearImplementation::enterPath(
    DeformationNode& node, osgUtil::CullVisitor& cv, const FrameMark& mark,
    const std::shared_ptr<DeformationPath>& parent, DeformationPath* outermost, bool perView,
    ReachedCaches& reached, PathCache::Entries& dropped)
{
    const unsigned int frame = frameNumber(cv);
    checkFold(node);
    const void* view = parent && (perView || _nestedPerView) ? viewKey(cv) : nullptr;
    std::shared_ptr<DeformationPath> entry = _paths.find(cv.getNodePath(), view, mark, reached);
    // Drawables below see their linear transforms followed by the translation to the domain's
    // centre: small coordinates on the GPU wherever the domain lies.
    const bool moved = entry->placeAt(node.getGrid().domain().center());
    if (!parent)
    {
        // Outermost: the node's own grid is the outer stage, shared by all paths below.
        prepareSubgraph(node);
        updateOuterStage(node);
        if (std::shared_ptr<DeformationPath> previous = entry->becomeOutermost(moved))
            dropped.push_back(std::move(previous));
        return entry;
    }
    // Nested: below another non-linear deformation the model-view matrix holds only the linear
    // transforms between the two, then the parent's translation to its domain origin.
    // (The parent's and the outermost path's stages are read without their locks: a path's
    // stage changes only in the first step of a frame that reaches it, which the check below
    // keeps true, and this thread's step on the parent took the parent's lock after that; see
    // PathCache.)
    outermost->noteNestedBelow(frame);
    const math::Vec3& po = parent->domainOrigin();
    osg::Matrixd between = *cv.getModelViewMatrix();
    between.postMultTranslate(osg::Vec3d(po.x, po.y, po.z));
    if (entry->innerStageStale(parent, node.getRevision(), between))
    {
        if (!view && entry->stageCheckedIn(mark))
        {
            // Another view's step of this frame composed or kept the shared path's stage from
            // other inputs: the matrix between follows the camera, through a node the subgraph
            // watch cannot tell (an application's transform under osg's class names, a cull
            // callback that pushes a matrix). Composing it again would change what that view's
            // nested steps read without this path's lock and what its draw reads: this view
            // takes a path of its own, and the node keeps its nested paths per view from now on.
            _nestedPerView = true;
            entry = _paths.find(cv.getNodePath(), viewKey(cv), mark, reached);
            entry->placeAt(node.getGrid().domain().center());
        }
        if (entry->innerStageStale(parent, node.getRevision(), between))
        {
            if (std::shared_ptr<DeformationPath> previous =
                    entry->setInnerInputs(parent, node.getRevision(), between))
                dropped.push_back(std::move(previous));
            composeInnerStage(node, *entry, outermost->domainOrigin());
        }
    }
    entry->markStageChecked(mark);
    return entry->kind() == DeformationPath::NO_INNER ? nullptr : entry;
}

void NonLinearImplementation::checkFold(const DeformationNode& node)
{
    if (_foldRevision == node.getGridRevision())
        return;
    _foldRevision = node.getGridRevision();
    math::IVec3 cell;
    if (!findFold(node.getGrid(), cell))
        return;
    counters::countFold();
    if (_foldReported)
        return;
    _foldReported = true;
    OSG_WARN << "osgTrilinear::" << node.className() << " \"" << node.getName()
             << "\": the lattice folds over at control cell (" << cell.x << ", " << cell.y << ", "
             << cell.z << ") (its Jacobian determinant changes sign), so the model renders "
             << "inside out there. To change: move the control points of that cell (lattice "
             << "points " << cell.x << ".." << cell.x + 1 << ", " << cell.y << ".." << cell.y + 1
             << ", " << cell.z << ".." << cell.z + 1 << ") until none crosses the cell's "
             << "opposite face; a bend or wrap folds where its radius is below the model's "
             << "thickness towards the centre: a smaller angle or a larger radius (a .deform "
             << "torus(major,minor,R,r) with R above r plus the model's z extent). Said once "
             << "per node; DeformationStatistics::foldedLattices counts." << std::endl;
}

void NonLinearImplementation::updateOuterStage(const DeformationNode& node)
{
    if (_outer && _outerRevision == node.getGridRevision())
        return;
    if (!_outer)
        _outer.reset(new GridTexture("osgTrilinear_"));
    const math::Grid& grid = node.getGrid();
    _outer->update(grid, node.getEvaluationMode() == DeformationNode::HARDWARE,
                   grid.domain().center(), grid.bounds().center());
    _outerRevision = node.getGridRevision();
}

void NonLinearImplementation::cullOnCpu(DeformationNode& node, osgUtil::CullVisitor& cv,
                                        ReachedCaches& reached)
{
    // Everything below is deformed into this node's parent space by the exact nested
    // evaluation; the copy is culled and drawn as plain geometry.
    const std::size_t signature = subgraphSignature(node);
    osg::ref_ptr<osg::Node> baked;
    osg::ref_ptr<osg::Node> previous; // released after the lock (it may hold deformation nodes)
    PathCache::Entries dropped;       // released after the locks
    const FrameMark frame = frameMarkOf(cv);
    PathCache::beginFrame(frame, dropped);
    {
        const OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_paths.mutex());
        std::shared_ptr<DeformationPath> entry =
            _paths.find(cv.getNodePath(), nullptr, frame, reached);
        if (!entry->bakedFor(signature))
        {
            previous = entry->setBaked(
                bakeChildrenForDrawing(node, resolveNormalMethod(cv.getNodePath())), signature);
            counters::countComposition();
        }
        baked = entry->baked();
        _paths.stepDone();
    }
    baked->accept(cv);
}

void NonLinearImplementation::intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv)
{
    _picking.intersect(node, iv);
}

void NonLinearImplementation::dirtySubgraphState()
{
    const OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_paths.mutex());
    _subgraphState.invalidate();
}

void NonLinearImplementation::prepareSubgraph(DeformationNode& node)
{
    _subgraphState.update(node);
}

void NonLinearImplementation::resizeGLObjectBuffers(unsigned int maxSize)
{
    resizeDerivedPrograms(maxSize);
    resizeDefaultPrograms(maxSize);
    const OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_paths.mutex());
    if (_outer && _outer->valid())
        _outer->getTexture()->resizeGLObjectBuffers(maxSize);
    _paths.forEach([maxSize](DeformationPath& p) { p.resizeGLObjectBuffers(maxSize); });
}

void NonLinearImplementation::releaseGLObjects(osg::State* state) const
{
    // The StateSets pushed in cull carry the default program and the grid textures: release
    // them with the node, or a context created later under the same ID would meet stale names.
    // The programs are shared and outlive the paths (whose StateSets may be gone already).
    releaseDerivedPrograms(state);
    releaseDefaultPrograms(state);
    const OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_paths.mutex());
    if (_outer && _outer->valid())
        _outer->getTexture()->releaseGLObjects(state);
    _paths.forEach([state](const DeformationPath& p) { p.releaseGLObjects(state); });
    _picking.releaseGLObjects(state);
}

} // namespace osgTrilinear
