// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Lets an application that links the nodekit save and read its nodes without OSG_LIBRARY_PATH.
// The wrappers live in the serializer plugin (OSG's layout: osgdb_serializers_<library>), which
// osgDB looks for only on its library path. When the nodekit is loaded it puts the folder it was
// loaded from on that path, so that osgDB finds <folder>/osgPlugins-<version>/ (the build tree
// and the default install) and the install's own plugin folder, relative to the library (a
// relocated install keeps working). They go after OSG_LIBRARY_PATH's entries, which stay first
// as OSG documents them, and before the system folders, which may hold an older install.

#include <osgDB/FileNameUtils>
#include <osgDB/FileUtils>
#include <osgDB/Registry>

#include <osg/Version>

#include <cstdlib>
#include <dlfcn.h>
#include <string>

namespace
{

std::string folderOfThisLibrary()
{
    Dl_info info{};
    static const int marker = 0;
    if (dladdr(&marker, &info) == 0 || !info.dli_fname)
        return std::string();
    const std::string real = osgDB::getRealPath(info.dli_fname);
    return osgDB::getFilePath(real);
}

bool contains(const osgDB::FilePathList& list, const std::string& folder)
{
    for (const std::string& entry : list)
        if (osgDB::getRealPath(entry) == folder)
            return true;
    return false;
}

void addPluginFolders()
{
    const std::string libDir = folderOfThisLibrary();
    if (libDir.empty())
        return;
    osgDB::FilePathList folders{libDir};
    // osgDB itself tries <libDir>/osgPlugins-<version>/: add the install's folder only if other.
    const std::string fromLibDir = OSGTRILINEAR_PLUGIN_DIR_FROM_LIBDIR;
    const std::string installed = osgDB::concatPaths(libDir, fromLibDir);
    if (fromLibDir != std::string("osgPlugins-") + osgGetVersion() &&
        osgDB::fileType(installed) == osgDB::DIRECTORY)
        folders.push_back(osgDB::getRealPath(installed));

    osgDB::FilePathList& paths = osgDB::Registry::instance()->getLibraryFilePathList();
    // Skip the leading entries that came from OSG_LIBRARY_PATH (Registry puts them first).
    osgDB::FilePathList fromEnvironment;
    if (const char* env = std::getenv("OSG_LIBRARY_PATH"))
        osgDB::convertStringPathIntoFilePathList(env, fromEnvironment);
    auto at = paths.begin();
    for (const std::string& entry : fromEnvironment)
    {
        if (at == paths.end() || *at != entry)
            break;
        ++at;
    }
    for (const std::string& folder : folders)
        if (!contains(paths, folder))
            at = std::next(paths.insert(at, folder));
}

struct AddPluginFoldersOnLoad
{
    AddPluginFoldersOnLoad() { addPluginFolders(); }
} addPluginFoldersOnLoad;

} // namespace
