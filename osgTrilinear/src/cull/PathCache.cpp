#include "cull/PathCache.h"

#include "cull/Counters.h"

#include <OpenThreads/ReentrantMutex>
#include <OpenThreads/ScopedLock>

#include <cstdint>
#include <unordered_set>

namespace osgTrilinear
{

namespace
{

// The caches that hold paths, and the frame culled so far. Never destroyed: nodes may be
// released by static destructors after this unit's own.
struct Registry
{
    std::unordered_set<PathCache*> caches;
    unsigned int frame = 0;
    bool started = false;
};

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

std::shared_ptr<DeformationPath> PathCache::find(const osg::NodePath& path, unsigned int frame)
{
    std::shared_ptr<DeformationPath>& p = _paths[path];
    if (!p)
    {
        if (_paths.size() == 1)
            registry().caches.insert(this);
        p = std::make_shared<DeformationPath>();
        p->path = path;
    }
    p->lastFrame = frame;
    return p;
}

void PathCache::beginFrame(unsigned int frame, Entries& dropped)
{
    Registry& r = registry();
    if (r.started && frame == r.frame)
        return;
    if (r.started)
    {
        for (auto it = r.caches.begin(); it != r.caches.end();)
        {
            (*it)->sweep(r.frame, dropped);
            it = (*it)->_paths.empty() ? r.caches.erase(it) : std::next(it);
        }
    }
    r.frame = frame;
    r.started = true;
}

void PathCache::sweep(unsigned int keepFrame, Entries& dropped)
{
    for (auto it = _paths.begin(); it != _paths.end();)
    {
        DeformationPath& p = *it->second;
        if (p.lastFrame != keepFrame)
        {
            dropped.push_back(std::move(it->second));
            it = _paths.erase(it);
            continue;
        }
        // The state of views (cull visitors) that did not push the path in that frame.
        for (auto v = p.views.begin(); v != p.views.end();)
            v = v->second.lastFrame != keepFrame ? p.views.erase(v) : std::next(v);
        ++it;
    }
}

} // namespace osgTrilinear
