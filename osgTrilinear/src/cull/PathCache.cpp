#include "cull/PathCache.h"

#include "cull/Counters.h"

#include <algorithm>

namespace osgTrilinear
{

namespace
{

// Paths unseen for this many frames are dropped.
const unsigned int PruneAfterFrames = 240;

} // namespace

DeformationPath::DeformationPath()
{
    counters::countPaths(1);
}

DeformationPath::~DeformationPath()
{
    counters::countPaths(-1);
}

std::shared_ptr<DeformationPath> PathCache::find(const osg::NodePath& path, unsigned int frame)
{
    for (const std::shared_ptr<DeformationPath>& p : _paths)
        if (p->path == path)
        {
            p->lastFrame = frame;
            return p;
        }
    // Drop paths that no traversal has reached for a while (removed parents, closed views).
    if (frame - _lastPrune > PruneAfterFrames)
    {
        _lastPrune = frame;
        _paths.erase(std::remove_if(_paths.begin(), _paths.end(),
                                    [frame](const std::shared_ptr<DeformationPath>& p)
                                    { return frame - p->lastFrame > PruneAfterFrames; }),
                     _paths.end());
    }
    auto p = std::make_shared<DeformationPath>();
    p->path = path;
    p->lastFrame = frame;
    _paths.push_back(p);
    return p;
}

} // namespace osgTrilinear
