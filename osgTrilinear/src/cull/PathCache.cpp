#include "cull/PathCache.h"

#include "Fnv1a.h"
#include "cull/Counters.h"

#include <osg/FrameStamp>
#include <osgUtil/CullVisitor>
#include <osgUtil/RenderStage>
#include <osgViewer/View>

#include <OpenThreads/ReentrantMutex>
#include <OpenThreads/ScopedLock>

#include <osgTrilinear/Statistics>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <unordered_set>

namespace osgTrilinear
{

// A viewer that started no frame while this many frames of others began is gone (destroyed or
// paused): what it reached last is dropped (it composes again if it comes back).
const unsigned int IdleFrames = 8;

namespace
{
std::atomic<unsigned int> g_graceFrames{DefaultPathGraceFrames};
} // namespace

void setPathGraceFrames(unsigned int frames)
{
    g_graceFrames.store(frames, std::memory_order_relaxed);
}

unsigned int getPathGraceFrames()
{
    return g_graceFrames.load(std::memory_order_relaxed);
}

// The caches that hold paths, and the frame each viewer (frame counter) culls. Never destroyed:
// nodes may be released by static destructors after this unit's own.
struct PathRegistry
{
    struct Counter
    {
        unsigned int frame = 0;
        unsigned int generation = 0; ///< the value of frames started at its last frame
    };
    std::unordered_set<PathCache*> caches;
    std::unordered_map<const void*, Counter> counters;
    unsigned int framesStarted = 0; ///< by all viewers
};

namespace
{

PathRegistry& registry()
{
    static PathRegistry* r = new PathRegistry;
    return *r;
}

} // namespace

// What a sweep keeps: for the viewer starting a frame, what it reached in its frame before;
// for the others, what they reached while they go on.
struct KeepRule
{
    const PathRegistry& registry;
    FrameMark previous; ///< the starting viewer's frame before (none: nothing of it is kept)
    bool hasPrevious;
    unsigned int graceFrames; ///< of the starting viewer, for paths (views get none)

    /** Whether state last seen in seen goes; path: the path's nodes, checked to be still in the
     *  graph when it was not seen in the frame before (null: per-view state, no grace). */
    /** Whether state last seen in seen was seen in the starting viewer's frame before. */
    bool seenBefore(const FrameMark& seen) const
    {
        return hasPrevious && seen.counter == previous.counter && seen.frame == previous.frame;
    }

    bool drops(const FrameMark& seen, const osg::NodePath* path = nullptr) const
    {
        if (seen.counter == previous.counter)
        {
            if (!hasPrevious)
                return true;
            if (seen.frame == previous.frame)
                return false;
            if (!path)
                return true;
            // (unsigned: a frame count that went back reads as far in the past)
            const unsigned int unseen = previous.frame - seen.frame;
            if (unseen > graceFrames)
                return true;
            // Whether its nodes are still in the graph: when it is first missed (a subgraph
            // removed), then every eighth frame (what was hidden, then removed).
            return (unseen == 1 || unseen % 8 == 0) && !inGraph(*path);
        }
        auto c = registry.counters.find(seen.counter);
        return c == registry.counters.end() ||
               registry.framesStarted - c->second.generation > IdleFrames;
    }

    /** Whether each node of the path is still a child of the one before it, and its root still
     *  held by something. Walked up from the deformation node that owns the path (alive): a node
     *  is dereferenced only once it is known to be a parent of a live node (a deleted group
     *  leaves its children's parent lists). */
    static bool inGraph(const osg::NodePath& path)
    {
        for (std::size_t i = path.size(); i-- > 1;)
        {
            const osg::Node::ParentList& parents = path[i]->getParents();
            const osg::Node* above = path[i - 1];
            if (std::none_of(parents.begin(), parents.end(),
                             [above](const osg::Group* g)
                             { return static_cast<const osg::Node*>(g) == above; }))
                return false;
        }
        // The cull visitor's paths start below the camera: a root no camera (or group) holds
        // any more was taken out of its view (setSceneData() of another scene).
        return path.empty() || path[0]->getNumParents() > 0;
    }
};

OpenThreads::Mutex& pathCacheMutex()
{
    // Re-entrant: a path released while the lock is held (a CPU copy baked again) may hold
    // deformation nodes, whose caches then leave the registry.
    static OpenThreads::ReentrantMutex* mutex = new OpenThreads::ReentrantMutex;
    return *mutex;
}

FrameMark frameMarkOf(osgUtil::CullVisitor& cv)
{
    FrameMark m;
    const osg::FrameStamp* stamp = cv.getFrameStamp();
    m.frame = stamp ? stamp->getFrameNumber() : 0;
    // The viewer of the view of the root camera: views of a CompositeViewer count frames
    // together. (osgViewer gives each SceneView a copy of the frame stamp: no key.)
    osgUtil::RenderStage* stage = cv.getRenderStage();
    osg::Camera* camera = stage ? stage->getCamera() : nullptr;
    osg::View* view = camera ? camera->getView() : nullptr;
    osgViewer::View* viewerView = dynamic_cast<osgViewer::View*>(view);
    if (viewerView && viewerView->getViewerBase())
        m.counter = viewerView->getViewerBase();
    else if (view)
        m.counter = view;
    else if (camera)
        m.counter = camera;
    else
        m.counter = stamp;
    return m;
}

const void* viewKey(const osgUtil::CullVisitor& cv)
{
    return cv.getIdentifier() ? static_cast<const void*>(cv.getIdentifier())
                              : static_cast<const void*>(&cv);
}

DeformationPath::DeformationPath()
{
    counters::countPaths(1);
}

DeformationPath::~DeformationPath()
{
    counters::countPaths(-1);
}

std::size_t PathCache::PathHash::operator()(const osg::NodePath& path) const
{
    Fnv1a h;
    for (const osg::Node* n : path)
        h.mix(n);
    return std::size_t(h.value ^ (h.value >> 29));
}

PathCache::~PathCache()
{
    decltype(_paths) paths;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(pathCacheMutex());
        registry().caches.erase(this);
        paths.swap(_paths);
        _last.reset();
    }
    // (The paths are released here, without the lock.)
}

std::shared_ptr<DeformationPath> PathCache::find(const osg::NodePath& path, const FrameMark& frame)
{
    if (_last && _last->path == path)
    {
        _last->lastSeen = frame;
        return _last;
    }
    std::shared_ptr<DeformationPath>& p = _paths[path];
    if (!p)
    {
        if (_paths.size() == 1)
            registry().caches.insert(this);
        p = std::make_shared<DeformationPath>();
        p->path = path;
    }
    p->lastSeen = frame;
    _last = p;
    return p;
}

void PathCache::beginFrame(const FrameMark& frame, Entries& dropped)
{
    PathRegistry& r = registry();
    auto known = r.counters.find(frame.counter);
    if (known != r.counters.end() && known->second.frame == frame.frame)
        return;
    ++r.framesStarted;
    const bool hasPrevious = known != r.counters.end();
    const KeepRule keep{r, FrameMark{frame.counter, hasPrevious ? known->second.frame : 0},
                        hasPrevious, getPathGraceFrames()};
    for (auto it = r.caches.begin(); it != r.caches.end();)
    {
        (*it)->sweep(keep, dropped);
        it = (*it)->_paths.empty() ? r.caches.erase(it) : std::next(it);
    }
    // Idle viewers are forgotten (what they reached went above).
    for (auto it = r.counters.begin(); it != r.counters.end();)
        it = it->first != frame.counter && r.framesStarted - it->second.generation > IdleFrames
                 ? r.counters.erase(it)
                 : std::next(it);
    r.counters[frame.counter] = PathRegistry::Counter{frame.frame, r.framesStarted};
}

void PathCache::sweep(const KeepRule& keep, Entries& dropped)
{
    // Most nodes have one path with no per-view state (nested paths): seen in the frame before,
    // nothing of it goes.
    if (_paths.size() == 1)
    {
        const DeformationPath& p = *_paths.begin()->second;
        if (p.views.empty() && keep.seenBefore(p.lastSeen))
            return;
    }
    for (auto it = _paths.begin(); it != _paths.end();)
    {
        DeformationPath& p = *it->second;
        if (keep.drops(p.lastSeen, &p.path))
        {
            if (_last == it->second)
                _last.reset();
            dropped.push_back(std::move(it->second));
            it = _paths.erase(it);
            continue;
        }
        // The state of views (cull visitors) that did not push the path in that frame.
        for (auto v = p.views.begin(); v != p.views.end();)
            v = keep.drops(v->second.lastSeen) ? p.views.erase(v) : std::next(v);
        ++it;
    }
}

} // namespace osgTrilinear
