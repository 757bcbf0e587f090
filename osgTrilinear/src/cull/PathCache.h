// SPDX-License-Identifier: MIT
// The paths that reach one non-linear deformation node, and what each needs to be drawn
// (internal).
#pragma once

#include "cull/DeformationPath.h"

#include <osg/Node>

#include <OpenThreads/Mutex>

#include <atomic>
#include <memory>
#include <unordered_map>
#include <vector>

namespace osgUtil
{
class CullVisitor;
}

namespace osg
{
class FrameStamp;
}

namespace osgTrilinear
{

/** The frame a cull visitor traverses: counted by the frame stamp of its root camera's view
 *  (a viewer's, shared by the views of a CompositeViewer; osgViewer gives each SceneView its
 *  own copy of it, so the cull visitor's stamp is no key), else by that view, that camera or
 *  the cull visitor's frame stamp. */
FrameMark frameMarkOf(osgUtil::CullVisitor& cv);

/** What an outermost path's per-view state is found by: the cull visitor's Identifier where it
 *  has one, else the cull visitor. (osgViewer's Renderer culls into two SceneViews in turn when
 *  the draw has a thread of its own; their cull visitors share the camera's Identifier, so the
 *  state of a view is not dropped and made again at every frame.) */
const void* viewKey(const osgUtil::CullVisitor& cv);

struct KeepRule;
class PathCache;

/** The caches a thread's cull steps reached for the first time in a frame of their viewer: what
 *  the registry is told at the end of the thread's outermost cull step (PathCache::file()), so
 *  that no step takes the registry's lock under its own. */
struct ReachedCaches
{
    const void* counter = nullptr; ///< the viewer of caches
    std::vector<PathCache*> caches;
    std::vector<std::pair<const void*, PathCache*>> ofOthers; ///< of other viewers (rare)

    void add(const void* viewer, PathCache* cache)
    {
        if (caches.empty())
            counter = viewer;
        if (viewer == counter)
            caches.push_back(cache);
        else
            ofOthers.emplace_back(viewer, cache);
    }
    bool empty() const { return caches.empty() && ofOthers.empty(); }
};

/**
 * The paths of one node, found by their node path, and the node's cull lock.
 *
 * A path that no cull traversal reached in a frame keeps its state for the grace period
 * (getPathGraceFrames()); its per-view state, and a path whose nodes left the graph (checked
 * once, in the first frame that misses it), go when the next frame's cull begins
 * (beginFrame()). Each viewer's frames schedule the caches they have to look at: the caches
 * reached in the frame before and the one before that, and the hidden caches whose grace ends.
 * A frame's sweep costs what the culled paths cost plus the hidden ones whose grace ends, never
 * what all cached paths do; the schedule's lists name live caches only (a cache destroyed is
 * taken out of them when the next frame begins). Frames are those of the viewer that last reached a
 * path (frameMarkOf()): viewers that count their frames each on their own do not drop each other's
 * paths, and what a viewer that stopped drawing reached goes after a few frames of the others.
 *
 * Locks (docs/ARCHITECTURE.md, "Threads and locks"): each cache has its own (mutex()), held by the
 * node's cull step while it finds and updates its path (the node's own state with it, see
 * NonLinearImplementation) and by the sweep while it looks at the cache; culls of different nodes
 * do not wait for each other. The registry and the schedule have one lock (Registry::cullMutex()),
 * held briefly: by beginFrame() (the sweep: it takes each cache's lock in turn under it) and by
 * file(). The order is the registry's lock, then one cache's: a cull step never holds two cache
 * locks, nor takes the registry's under its own (what it reached is filed after), and nothing
 * is released under either lock (paths, CPU copies and parents that go are handed out to be
 * released after), since a node deleted there would take them again. Only the release and
 * resize of GL objects (NonLinearImplementation) take the locks of the nodes in a CPU copy, under
 * the lock of the node that holds the copy. A nested path's step reads its parent's stage (origin,
 * inner stage, version) without the parent's lock: a path's stage changes only in the first
 * cull step of a frame that reaches it (the graph changes between frames; a later step of the
 * frame that finds other inputs takes a per-view path instead, NonLinearImplementation::
 * enterPath()), and the thread's own step on the parent took the parent's lock after that. find()
 * and forEach() are called with mutex() held; the static members and the destructor take the locks
 * they need.
 */
class PathCache
{
public:
    using Entries = std::vector<std::shared_ptr<DeformationPath>>;

    PathCache() = default;
    ~PathCache();
    PathCache(const PathCache&) = delete;
    PathCache& operator=(const PathCache&) = delete;

    /** The node's cull lock (of this cache and of the node's cull state). */
    OpenThreads::Mutex& mutex() const { return _mutex; }

    /** The entry of a path, made on first use; marks it seen in this frame. A cache reached
     *  anew in the frame is noted in reached, for file(). cullView: nullptr for a path every
     *  view shares, else the view (viewKey()) the entry is for. A nested path below a transform
     *  that follows the camera (an osg::AutoTransform turning to the screen) has per-view inputs
     *  (the matrix between it and its parent differs per camera), so each view keeps its own
     *  inner stage and StateSets: composed once per view, not once per cull, and never written
     *  while another view's draw reads it. (An LOD only chooses children: paths below it stay
     *  shared.) */
    std::shared_ptr<DeformationPath> find(const osg::NodePath& path, const void* cullView,
                                          const FrameMark& frame, ReachedCaches& reached);
    /** At the end of a cull step on the cache (mutex() held). */
    void stepDone() { updateQuiet(); }

    template <typename F> void forEach(F f) const
    {
        if (_first)
            f(*_first);
        for (const auto& p : _paths)
            f(*p.second);
    }

    /** Called by every cull step that begins a traversal of deformations, before find() and
     *  without a cache lock: when frame is a new frame of its viewer, drops (into dropped, to
     *  be released after: releasing a path can delete nodes) every path and per-view state that
     *  this viewer reached last, but not in its frame before. Culls of the viewer's other
     *  cameras wait here until the sweep is done. */
    static void beginFrame(const FrameMark& frame, Entries& dropped);

    /** Files with the registry what the thread's cull steps reached (then cleared); called
     *  without a cache lock, before the thread's cull of the frame ends. */
    static void file(ReachedCaches& reached);

private:
    struct PathKey
    {
        osg::NodePath path;
        const void* cullView;
        bool operator==(const PathKey& k) const { return cullView == k.cullView && path == k.path; }
    };
    struct PathHash
    {
        std::size_t operator()(const PathKey& key) const;
    };

    friend struct PathRegistry;

    // (With mutex() held.)
    void sweep(const KeepRule& keep, Entries& dropped);
    /** Marks the cache reached in frame; whether it was not yet in that frame. */
    bool touch(const FrameMark& frame);
    /** The frame (of the viewer) this cache was last reached in by it, ~0u: never. */
    unsigned int touchedFrame(const void* counter) const;
    /** The earliest frame of the viewer keep sweeps for at whose start a hidden path of the
     *  cache falls due (a graph check or the end of its grace), ~0u: none. */
    unsigned int nextDue(const KeepRule& keep) const;

    /** After a step or a sweep (mutex() held): whether the cache holds one path with no
     *  per-view state, of which a sweep in the frame after it was reached drops nothing; read
     *  by the sweep without the lock, so that it passes most caches over. */
    void updateQuiet()
    {
        const bool quiet = _first && _paths.empty() && !_first->hasViews();
        if (_quiet.load(std::memory_order_relaxed) != quiet)
            _quiet.store(quiet, std::memory_order_relaxed);
    }

    mutable OpenThreads::Mutex _mutex;
    std::atomic<bool> _quiet{false};
    /** The first path made while the cache held none: most nodes are reached by one path, kept
     *  here without a hash table's entry (nor a second copy of its node path as a key). */
    std::shared_ptr<DeformationPath> _first;
    /** The other paths. */
    std::unordered_map<PathKey, std::shared_ptr<DeformationPath>, PathHash> _paths;
    /** The path found last, found again without a hash (nor a look at _first's path). */
    std::shared_ptr<DeformationPath> _last;
    /** The frame each viewer last reached the cache in (most caches know one viewer). */
    std::vector<FrameMark> _touched;
    /** The frame of a viewer the cache was last filed as reached in (file()): guarded by the
     *  registry's lock, so that the sweep tells a cache reached since without taking its lock. */
    FrameMark _filed;
    /** Whether the registry's lists ever named the cache (guarded by the registry's lock): its
     *  destructor then has it taken out of them. */
    bool _listed = false;
};

} // namespace osgTrilinear
