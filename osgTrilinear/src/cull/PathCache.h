// The paths that reach one non-linear deformation node, and what each needs to be drawn
// (internal).
#pragma once

#include "cull/DeformationPath.h"

#include <osg/Node>

#include <OpenThreads/Mutex>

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

/** The lock of every deformation cache (and of the registry of path caches): cull threads of
 *  several cameras may meet on the same path (its parent entries belong to other nodes).
 *  Registry::cullMutex(). */
OpenThreads::Mutex& pathCacheMutex();

struct KeepRule;

/**
 * The paths of one node, found by their node path.
 *
 * A path that no cull traversal reached in a frame keeps its state for the grace period
 * (getPathGraceFrames()); its per-view state, and a path whose nodes left the graph, go when
 * the next frame's cull begins (beginFrame()). Every cache that holds paths is in a registry,
 * and each viewer's frames schedule the caches they have to look at: the caches reached in the
 * frame before and the one before that, and the hidden caches whose next check or end of grace
 * falls due. A frame's sweep costs what the culled paths cost plus the hidden ones that fall
 * due, never what all cached paths do. Frames are those of the viewer that last reached a path
 * (frameMarkOf()): viewers that count their frames each on their own do not drop each other's
 * paths, and what a viewer that stopped drawing reached goes after a few frames of the others.
 * Every member is called with pathCacheMutex() held, the destructor excepted (it takes the
 * lock).
 */
class PathCache
{
public:
    using Entries = std::vector<std::shared_ptr<DeformationPath>>;

    PathCache() = default;
    ~PathCache();
    PathCache(const PathCache&) = delete;
    PathCache& operator=(const PathCache&) = delete;

    /** The entry of a path, made on first use; marks it seen in this frame. */
    std::shared_ptr<DeformationPath> find(const osg::NodePath& path, const FrameMark& frame);

    template <typename F> void forEach(F f) const
    {
        for (const auto& p : _paths)
            f(*p.second);
    }

    std::size_t size() const { return _paths.size(); }

    /** Called by every cull step before find(): when frame is a new frame of its viewer, drops
     *  (into dropped, to be released once the lock is given back: releasing a path can delete
     *  nodes) every path and per-view state that this viewer reached last, but not in its frame
     *  before. */
    static void beginFrame(const FrameMark& frame, Entries& dropped);

private:
    struct PathHash
    {
        std::size_t operator()(const osg::NodePath& path) const;
    };

    friend struct PathRegistry;

    void sweep(const KeepRule& keep, Entries& dropped);
    /** Marks the cache reached in frame (filed with its viewer once per frame). */
    void touch(const FrameMark& frame);
    /** The frame (of the viewer) this cache was last reached in by it, ~0u: never. */
    unsigned int touchedFrame(const void* counter) const;
    /** The earliest frame of the viewer keep sweeps for at whose start a hidden path of the
     *  cache falls due (a graph check or the end of its grace), ~0u: none. */
    unsigned int nextDue(const KeepRule& keep) const;

    std::unordered_map<osg::NodePath, std::shared_ptr<DeformationPath>, PathHash> _paths;
    /** The path found last: most nodes are reached by one path, found again without a hash. */
    std::shared_ptr<DeformationPath> _last;
    /** The frame each viewer last reached the cache in (most caches know one viewer). */
    std::vector<FrameMark> _touched;
};

} // namespace osgTrilinear
