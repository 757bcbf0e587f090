#include "cull/PathCache.h"

#include "cull/Counters.h"

#include <osg/FrameStamp>
#include <osgUtil/CullVisitor>
#include <osgUtil/RenderStage>

#include <OpenThreads/ReentrantMutex>
#include <OpenThreads/ScopedLock>

#include <cstdint>
#include <unordered_set>

namespace osgTrilinear
{

namespace
{

// The caches that hold paths, and the frame each view (frame counter) culls. Never destroyed:
// nodes may be released by static destructors after this unit's own.
struct Registry
{
    std::unordered_set<PathCache*> caches;
    std::unordered_map<const void*, unsigned int> frames; ///< the frame of each counter
};

// Whether what was last seen in seen is to be dropped now that keep is over: seen by the same
// viewer, in an earlier frame.
bool unseenSince(const FrameMark& seen, const FrameMark& keep)
{
    return seen.counter == keep.counter && seen.frame != keep.frame;
}

Registry& registry()
{
    static Registry* r = new Registry;
    return *r;
}

} // namespace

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
    const osgUtil::RenderStage* stage = cv.getRenderStage();
    const osg::Camera* camera = stage ? stage->getCamera() : nullptr;
    if (camera && camera->getView())
        m.counter = camera->getView();
    else if (camera)
        m.counter = camera;
    else
        m.counter = stamp;
    return m;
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
    std::uint64_t h = 1469598103934665603ull;
    for (const osg::Node* n : path)
        h = (h ^ std::uint64_t(reinterpret_cast<std::uintptr_t>(n))) * 1099511628211ull;
    return std::size_t(h ^ (h >> 29));
}

PathCache::~PathCache()
{
    decltype(_paths) paths;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(pathCacheMutex());
        registry().caches.erase(this);
        paths.swap(_paths);
    }
    // (The paths are released here, without the lock.)
}

std::shared_ptr<DeformationPath> PathCache::find(const osg::NodePath& path, const FrameMark& frame)
{
    std::shared_ptr<DeformationPath>& p = _paths[path];
    if (!p)
    {
        if (_paths.size() == 1)
            registry().caches.insert(this);
        p = std::make_shared<DeformationPath>();
        p->path = path;
    }
    p->lastSeen = frame;
    return p;
}

void PathCache::beginFrame(const FrameMark& frame, Entries& dropped)
{
    Registry& r = registry();
    auto known = r.frames.find(frame.counter);
    if (known != r.frames.end() && known->second == frame.frame)
        return;
    if (known != r.frames.end())
    {
        // What this viewer reached last, in a frame before its previous one, goes.
        const FrameMark keep{frame.counter, known->second};
        for (auto it = r.caches.begin(); it != r.caches.end();)
        {
            (*it)->sweep(keep, dropped);
            it = (*it)->_paths.empty() ? r.caches.erase(it) : std::next(it);
        }
    }
    r.frames[frame.counter] = frame.frame;
}

void PathCache::sweep(const FrameMark& keep, Entries& dropped)
{
    for (auto it = _paths.begin(); it != _paths.end();)
    {
        DeformationPath& p = *it->second;
        if (unseenSince(p.lastSeen, keep))
        {
            dropped.push_back(std::move(it->second));
            it = _paths.erase(it);
            continue;
        }
        // The state of views (cull visitors) that did not push the path in that frame.
        for (auto v = p.views.begin(); v != p.views.end();)
            v = unseenSince(v->second.lastSeen, keep) ? p.views.erase(v) : std::next(v);
        ++it;
    }
}

} // namespace osgTrilinear
