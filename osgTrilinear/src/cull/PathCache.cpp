// SPDX-License-Identifier: MIT
#include "cull/PathCache.h"

#include "Registry.h"

#include "Fnv1a.h"
#include "cull/Counters.h"

#include <osg/FrameStamp>
#include <osg/View>
#include <osgUtil/CullVisitor>
#include <osgUtil/RenderStage>

#include <OpenThreads/ScopedLock>

#include <osgTrilinear/Statistics>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <map>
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

// The caches that hold paths, and the frame each viewer (frame counter) culls, with the caches
// it has to look at when its next frame begins. Never destroyed: nodes may be released by static
// destructors after this unit's own.
struct PathRegistry
{
    /** A cache to look at, and the frame its viewer last reached it in when it was filed (a
     *  cache reached again since is filed again: the older entry is passed over). */
    struct Filed
    {
        PathCache* cache;
        unsigned int reached;
    };
    struct Counter
    {
        unsigned int frame = 0;
        unsigned int generation = 0; ///< the value of frames started at its last frame
        /** The caches reached in its frame (frame), and in the frame it began before. */
        std::vector<PathCache*> reached;
        std::vector<PathCache*> reachedBefore;
        unsigned int reachedBeforeFrame = ~0u;
        /** Hidden caches by the frame whose end makes them due (a graph check or the end of a
         *  path's grace). */
        std::map<unsigned int, std::vector<Filed>> due;
    };
    std::unordered_map<const void*, Counter> counters;
    unsigned int framesStarted = 0; ///< by all viewers
    /** Caches destroyed while the lists above may name them: taken out of the lists when the
     *  next frame begins (purge()), so that the lists name live caches only and a frame reads
     *  no set of every cache. Empty in steady frames. */
    std::unordered_set<PathCache*> gone;

    /** Takes the caches destroyed since out of every list. */
    void purge()
    {
        auto dead = [this](PathCache* c) { return gone.count(c) != 0; };
        auto dropFrom = [&](std::vector<PathCache*>& list)
        { list.erase(std::remove_if(list.begin(), list.end(), dead), list.end()); };
        for (auto& counter : counters)
        {
            Counter& c = counter.second;
            dropFrom(c.reached);
            dropFrom(c.reachedBefore);
            for (auto it = c.due.begin(); it != c.due.end();)
            {
                std::vector<Filed>& bucket = it->second;
                bucket.erase(std::remove_if(bucket.begin(), bucket.end(),
                                            [&](const Filed& f) { return dead(f.cache); }),
                             bucket.end());
                it = bucket.empty() ? c.due.erase(it) : std::next(it);
            }
        }
        gone.clear();
    }
    /** A cache that is put into a list is alive: a cache made at the address of one destroyed
     *  since is not taken out by purge(). */
    void listed(PathCache* cache)
    {
        cache->_listed = true;
        if (!gone.empty())
            gone.erase(cache);
    }
};

namespace
{

PathRegistry& registry()
{
    static PathRegistry* r = new PathRegistry;
    return *r;
}

using Lock = OpenThreads::ScopedLock<OpenThreads::Mutex>;

} // namespace

// What a sweep keeps: for the viewer starting a frame, what it reached in its frame before (and
// its hidden paths during their grace); for the others, what they reached while they go on.
struct KeepRule
{
    const PathRegistry& registry;
    FrameMark previous; ///< the starting viewer's frame before (none: nothing of it is kept)
    bool hasPrevious;
    unsigned int graceFrames;       ///< of the starting viewer, for paths (views get none)
    mutable unsigned int swept = 0; ///< the paths looked at (DeformationStatistics::sweptPaths)

    /** Whether state last seen in seen was seen in the starting viewer's frame before. */
    bool seenBefore(const FrameMark& seen) const
    {
        return hasPrevious && seen.counter == previous.counter && seen.frame == previous.frame;
    }

    /** Whether a viewer other than the starting one stopped drawing. */
    bool idle(const void* counter) const
    {
        auto c = registry.counters.find(counter);
        return c == registry.counters.end() ||
               registry.framesStarted - c->second.generation > IdleFrames;
    }

    /** Whether per-view state last seen in seen goes (no grace). */
    bool dropsView(const FrameMark& seen) const
    {
        if (seen.counter != previous.counter)
            return idle(seen.counter);
        return !hasPrevious || seen.frame != previous.frame;
    }

    /** Whether a path goes: unseen past its grace, or its nodes no longer in the graph (checked
     *  once per sighting, in the first frame that misses it: a subgraph removed goes at once;
     *  a hidden one is not looked at again before its grace ends). */
    bool dropsPath(DeformationPath& p) const
    {
        const FrameMark& seen = p.lastSeen();
        if (seen.counter != previous.counter)
            return idle(seen.counter);
        if (!hasPrevious)
            return true;
        if (seen.frame == previous.frame)
            return false;
        // (unsigned: a frame count that went back reads as far in the past)
        if (previous.frame - seen.frame > graceFrames)
            return true;
        if (p.graphCheckedForLastSighting())
            return false;
        p.markGraphChecked();
        return !inGraph(p.nodePath());
    }

    /** The frame whose end makes a hidden path of the starting viewer due: the one it was first
     *  missed in (its graph check), then the last of its grace. */
    unsigned int due(const DeformationPath& p) const
    {
        const unsigned int seen = p.lastSeen().frame;
        return p.graphCheckedForLastSighting() ? seen + graceFrames + 1 : seen + 1;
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

FrameMark frameMarkOf(osgUtil::CullVisitor& cv)
{
    FrameMark m;
    const osg::FrameStamp* stamp = cv.getFrameStamp();
    m.frame = stamp ? stamp->getFrameNumber() : 0;
    // The frame stamp of the view of the root camera: the views of a CompositeViewer share
    // their viewer's, and count frames together. (osgViewer gives each SceneView a copy of the
    // frame stamp, the cull visitor's: no key.)
    osgUtil::RenderStage* stage = cv.getRenderStage();
    osg::Camera* camera = stage ? stage->getCamera() : nullptr;
    osg::View* view = camera ? camera->getView() : nullptr;
    if (view && view->getFrameStamp())
        m.counter = view->getFrameStamp();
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

std::size_t PathCache::PathHash::operator()(const PathKey& key) const
{
    Fnv1a h;
    for (const osg::Node* n : key.path)
        h.mix(n);
    h.mix(key.cullView);
    return std::size_t(h.value ^ (h.value >> 29));
}

PathCache::~PathCache()
{
    decltype(_paths) paths;
    std::shared_ptr<DeformationPath> first;
    {
        const Lock scheduleLock(Registry::instance().cullMutex());
        if (_listed)
            registry().gone.insert(this);
        const Lock lock(_mutex);
        paths.swap(_paths);
        first.swap(_first);
        _last.reset();
    }
    // (The paths are released here, without the locks.)
}

std::shared_ptr<DeformationPath> PathCache::find(const osg::NodePath& path, const void* cullView,
                                                 const FrameMark& frame, ReachedCaches& reached)
{
    const bool newlyReached = touch(frame);
    if (_last && _last->cullView() == cullView && _last->nodePath() == path)
    {
        _last->markSeen(frame);
        if (newlyReached)
            reached.add(frame.counter, this);
        return _last;
    }
    std::shared_ptr<DeformationPath>* found = nullptr;
    if (_first && _first->cullView() == cullView && _first->nodePath() == path)
        found = &_first;
    else if (!_first && _paths.empty())
    {
        _first = std::make_shared<DeformationPath>(path, cullView);
        found = &_first;
    }
    else
        found = &_paths[PathKey{path, cullView}];
    std::shared_ptr<DeformationPath>& p = *found;
    if (!p)
        p = std::make_shared<DeformationPath>(path, cullView);
    if (newlyReached)
        reached.add(frame.counter, this);
    p->markSeen(frame);
    _last = p;
    return p;
}

bool PathCache::touch(const FrameMark& frame)
{
    for (FrameMark& t : _touched)
        if (t.counter == frame.counter)
        {
            if (t.frame == frame.frame)
                return false;
            t.frame = frame.frame;
            return true;
        }
    _touched.push_back(frame);
    return true;
}

void PathCache::file(ReachedCaches& reached)
{
    PathRegistry& r = registry();
    {
        const Lock lock(Registry::instance().cullMutex());
        if (!reached.caches.empty())
        {
            PathRegistry::Counter& counter = r.counters[reached.counter];
            for (PathCache* c : reached.caches)
            {
                c->_filed = FrameMark{reached.counter, counter.frame};
                r.listed(c);
            }
            // (Most often the first list of the frame: taken over, its buffer given back.)
            std::vector<PathCache*>& list = counter.reached;
            if (list.empty())
                list.swap(reached.caches);
            else
                list.insert(list.end(), reached.caches.begin(), reached.caches.end());
        }
        for (const auto& c : reached.ofOthers)
        {
            PathRegistry::Counter& counter = r.counters[c.first];
            c.second->_filed = FrameMark{c.first, counter.frame};
            r.listed(c.second);
            counter.reached.push_back(c.second);
        }
    }
    reached.caches.clear();
    reached.ofOthers.clear();
}

unsigned int PathCache::touchedFrame(const void* counter) const
{
    for (const FrameMark& t : _touched)
        if (t.counter == counter)
            return t.frame;
    return ~0u;
}

unsigned int PathCache::nextDue(const KeepRule& keep) const
{
    unsigned int due = ~0u;
    forEach(
        [&](const DeformationPath& p)
        {
            const FrameMark& seen = p.lastSeen();
            if (seen.counter == keep.previous.counter && seen.frame != keep.previous.frame)
                due = std::min(due, keep.due(p));
        });
    return due;
}

void PathCache::beginFrame(const FrameMark& frame, Entries& dropped)
{
    PathRegistry& r = registry();
    const Lock scheduleLock(Registry::instance().cullMutex());
    auto known = r.counters.find(frame.counter);
    if (known != r.counters.end() && known->second.frame == frame.frame)
        return;
    ++r.framesStarted;
    if (!r.gone.empty())
        r.purge();
    // A frame count that went back starts the viewer anew: what it reached goes.
    const bool hasPrevious = known != r.counters.end() && known->second.frame < frame.frame;
    const KeepRule keep{r, FrameMark{frame.counter, hasPrevious ? known->second.frame : 0},
                        hasPrevious, getPathGraceFrames()};
    // (The lists name live caches only: purge().)
    auto visit = [&](PathCache* cache)
    {
        const Lock lock(cache->_mutex);
        cache->sweep(keep, dropped);
    };
    auto sweepAll = [&](PathRegistry::Counter& c)
    {
        for (PathCache* cache : c.reached)
            visit(cache);
        for (PathCache* cache : c.reachedBefore)
            visit(cache);
        for (auto& bucket : c.due)
            for (const PathRegistry::Filed& f : bucket.second)
                visit(f.cache);
    };
    if (known != r.counters.end())
    {
        PathRegistry::Counter& c = known->second;
        if (!hasPrevious)
        {
            sweepAll(c);
            c.reached.clear();
            c.reachedBefore.clear();
            c.due.clear();
        }
        else
        {
            const unsigned int previous = c.frame;
            // Reached in the frame before: per-view state of views that did not reach them, and
            // their other paths (nothing goes of a quiet cache, see updateQuiet()).
            for (PathCache* cache : c.reached)
                if (!cache->_quiet.load(std::memory_order_relaxed))
                {
                    const Lock lock(cache->_mutex);
                    cache->sweep(keep, dropped);
                }
            // Reached in the frame before that, and not since: first missed; then filed by the
            // frame they fall due in (a cache whose paths are gone has nothing due).
            auto sweepMissed = [&](PathCache* cache, unsigned int reached)
            {
                if (cache->_filed.counter == frame.counter && cache->_filed.frame != reached)
                    return; // reached since (filed with that frame): no need of its lock
                const Lock lock(cache->_mutex);
                const unsigned int touched = cache->touchedFrame(frame.counter);
                if (touched != reached)
                    return; // reached since: filed with that frame
                cache->sweep(keep, dropped);
                const unsigned int due = cache->nextDue(keep);
                if (due != ~0u)
                {
                    c.due[due].push_back(PathRegistry::Filed{cache, touched});
                    r.listed(cache);
                }
            };
            for (PathCache* cache : c.reachedBefore)
                sweepMissed(cache, c.reachedBeforeFrame);
            while (!c.due.empty() && c.due.begin()->first <= previous)
            {
                std::vector<PathRegistry::Filed> bucket = std::move(c.due.begin()->second);
                c.due.erase(c.due.begin());
                for (const PathRegistry::Filed& f : bucket)
                    sweepMissed(f.cache, f.reached);
            }
            c.reachedBefore.swap(c.reached);
            c.reached.clear();
            c.reachedBeforeFrame = previous;
        }
    }
    // Idle viewers are forgotten: what they reached goes.
    for (auto it = r.counters.begin(); it != r.counters.end();)
    {
        if (it->first != frame.counter && r.framesStarted - it->second.generation > IdleFrames)
        {
            sweepAll(it->second);
            it = r.counters.erase(it);
        }
        else
            ++it;
    }
    PathRegistry::Counter& c = r.counters[frame.counter];
    c.frame = frame.frame;
    c.generation = r.framesStarted;
    if (keep.swept)
        counters::countSweptPaths(keep.swept);
}

void PathCache::sweep(const KeepRule& keep, Entries& dropped)
{
    // Most nodes have one path with no per-view state (nested paths): seen in the frame before,
    // nothing of it goes.
    if (_first && _paths.empty() && !_first->hasViews() && keep.seenBefore(_first->lastSeen()))
        return;
    // Whether the path goes (into dropped); else the state of the views (cull visitors) that did
    // not push it in that frame goes.
    auto drops = [&](std::shared_ptr<DeformationPath>& p)
    {
        ++keep.swept;
        if (keep.dropsPath(*p))
        {
            if (_last == p)
                _last.reset();
            dropped.push_back(std::move(p));
            return true;
        }
        p->dropViews([&keep](const FrameMark& seen) { return keep.dropsView(seen); });
        return false;
    };
    if (_first)
        drops(_first);
    for (auto it = _paths.begin(); it != _paths.end();)
        it = drops(it->second) ? _paths.erase(it) : std::next(it);
    if (_first || !_paths.empty())
        updateQuiet();
    // Viewers that were forgotten are forgotten here too.
    if (_touched.size() > 1)
        _touched.erase(std::remove_if(_touched.begin(), _touched.end(),
                                      [&](const FrameMark& t)
                                      { return keep.registry.counters.count(t.counter) == 0; }),
                       _touched.end());
}

} // namespace osgTrilinear
