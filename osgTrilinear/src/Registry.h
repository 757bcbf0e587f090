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

    /** Held by every cull step of a non-linear deformation while it finds and updates its path
     *  (the paths' caches, their schedule, the StateSets they push): cull threads of several
     *  cameras meet on the same paths. Re-entrant: a path released while it is held (a CPU copy
     *  baked again) may hold deformation nodes, whose caches then leave the schedule. */
    OpenThreads::Mutex& cullMutex() { return _cull; }

    /** Held while the shared programs are made, found or released (the default programs, the
     *  shared shaders, the derived programs and substitute StateSets of application programs).
     *  Re-entrant: making a derived program makes shared shaders. Taken below cullMutex(),
     *  never the other way round. */
    OpenThreads::Mutex& programMutex() { return _programs; }

    /** Whether the notice (topic) about subject is said for the first time while subject lives
     *  (then it is noted as said). */
    bool firstNotice(const osg::Referenced* subject, const std::string& topic);
    /** The same for a GL context. */
    bool firstNotice(unsigned int contextID, const std::string& topic);

private:
    Registry() = default;

    OpenThreads::ReentrantMutex _cull;
    OpenThreads::ReentrantMutex _programs;
    OpenThreads::Mutex _notices; ///< for the lists below (a leaf: nothing is taken under it)
    std::vector<std::pair<osg::observer_ptr<const osg::Referenced>, std::string>> _said;
    std::vector<std::pair<unsigned int, std::string>> _saidForContexts;
};

} // namespace osgTrilinear
