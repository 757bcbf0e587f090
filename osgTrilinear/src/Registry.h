// SPDX-License-Identifier: MIT
// The one owner of the nodekit's process-wide state (internal): its locks and the notices it
// says once. Made on first use and never destroyed (nodes may be released by static
// destructors after this unit's own).
#pragma once

#include <osg/Referenced>
#include <osg/observer_ptr>

#include <OpenThreads/Mutex>
#include <OpenThreads/ReentrantMutex>

#include <string>
#include <utility>
#include <vector>

namespace osgTrilinear
{

class Registry
{
public:
    static Registry& instance();

    /** The lock of the cull's schedule: the registry of path caches and what each viewer's
     *  frames have to look at (cull/PathCache.h). Held briefly: by the sweep when a viewer's
     *  frame begins (it takes each cache's own lock in turn under it), by a cull step that
     *  files the caches it reached, by a cache that goes. Outermost: taken before a node's cull
     *  lock (PathCache::mutex()), never under one; nothing is released while it is held. A
     *  node's cull step holds only its node's lock, so that culls of different nodes on
     *  several threads do not wait for each other. */
    OpenThreads::Mutex& cullMutex() { return _cull; }

    /** Held while the shared programs are made, found or released (the default programs, the
     *  shared shaders, the derived programs and substitute StateSets of application programs).
     *  Re-entrant: making a derived program makes shared shaders. Taken below a node's cull
     *  lock (a StateSet binding its program), never the other way round; cullMutex() is never
     *  taken under it. */
    OpenThreads::Mutex& programMutex() { return _programs; }

    /** Whether the notice (topic) about subject is said for the first time while subject lives
     *  (then it is noted as said). */
    bool firstNotice(const osg::Referenced* subject, const std::string& topic);
    /** The same for a GL context. */
    bool firstNotice(unsigned int contextID, const std::string& topic);

private:
    Registry() = default;

    OpenThreads::Mutex _cull;
    OpenThreads::ReentrantMutex _programs;
    OpenThreads::Mutex _notices; ///< for the lists below (a leaf: nothing is taken under it)
    std::vector<std::pair<osg::observer_ptr<const osg::Referenced>, std::string>> _said;
    std::vector<std::pair<unsigned int, std::string>> _saidForContexts;
};

} // namespace osgTrilinear
