// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// A write that would lose the nodekit's objects fails instead. When osgDB finds no wrapper for a
// class, OutputStream writes only "osgTrilinear::DeformationGrid { UniqueID 1 }", warns
// "Unsupported wrapper class" and the write still returns success: the model is gone from the
// file. The nodekit puts a write callback on osgDB's Registry when it is loaded: before an .osgt,
// .osgb or .osgx file is written it looks up the wrapper of every osgTrilinear object of the
// graph (node, drawable, callback) and refuses the write, with one message, when one is missing.
// A callback the application had installed before keeps running after the check; one installed
// later replaces the check (osgDB has a single slot).
//
// In binary writes the same callback asks for the nodekit's serializer version: osgDB writes a
// custom domain's version, and the binary form of the properties added in it, only when the
// CustomDomains option names the domain, which no ordinary writer does (osgconv, an
// application's writeNodeFile). So unless the writer's options name osgTrilinear already (e.g.
// "CustomDomains=osgTrilinear:0", for readers built before version 1), an .osgb write goes on
// with "osgTrilinear:N" added, N = OSGTRILINEAR_SERIALIZER_VERSION (<osgTrilinear/Version>).
// Text files carry those properties by name and need no version; .osgx must not have one
// (OpenSceneGraph 3.6.5's XML reader cannot read the header line back).

#include <osgTrilinear/Version>

#include <osgDB/FileNameUtils>
#include <osgDB/ObjectWrapper>
#include <osgDB/Registry>

#include <osg/Callback>
#include <osg/NodeVisitor>
#include <osg/Notify>
#include <osg/Version>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

namespace
{

const char* const Library = "osgTrilinear";

std::string extensionOf(const std::string& fileName)
{
    return osgDB::convertToLowerCase(osgDB::getFileExtension(fileName));
}

bool writtenBySerializers(const std::string& fileName)
{
    const std::string ext = extensionOf(fileName);
    return ext == "osgt" || ext == "osgb" || ext == "osgx" || ext == "osg2";
}

// The binary forms (.osg2 is binary unless told otherwise).
bool writtenInBinary(const std::string& fileName)
{
    const std::string ext = extensionOf(fileName);
    return ext == "osgb" || ext == "osg2";
}

// The classes of the nodekit in a graph, by "osgTrilinear::Class".
class CollectClasses : public osg::NodeVisitor
{
public:
    CollectClasses() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    std::set<std::string> classes;

    void apply(osg::Node& node) override
    {
        note(&node);
        for (const osg::Callback* cb :
             {node.getUpdateCallback(), node.getEventCallback(), node.getCullCallback()})
            for (; cb; cb = cb->getNestedCallback())
                note(cb);
        traverse(node);
    }

private:
    void note(const osg::Object* object)
    {
        if (std::string(object->libraryName()) == Library)
            classes.insert(std::string(Library) + "::" + object->className());
    }
};

// True when a CustomDomains value ("domain:version;...") names the nodekit's domain.
bool namesDomain(const std::string& domains)
{
    std::istringstream in(domains);
    std::string entry;
    while (std::getline(in, entry, ';'))
        if (entry.compare(0, entry.find(':'), Library) == 0)
            return true;
    return false;
}

// Empty when CustomDomains names no version of the nodekit's domain or one this build writes;
// otherwise why not ("osgTrilinear:7": this build writes 0..1). OpenSceneGraph would write the
// number into the file's header whatever it is.
std::string badDomainVersion(const std::string& domains)
{
    std::istringstream in(domains);
    std::string entry;
    while (std::getline(in, entry, ';'))
    {
        const std::size_t colon = entry.find(':');
        if (entry.compare(0, colon, Library) != 0)
            continue;
        const std::string version = colon == std::string::npos ? "" : entry.substr(colon + 1);
        const bool digits = !version.empty() && version.size() < 6 &&
                            version.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || std::stoi(version) > OSGTRILINEAR_SERIALIZER_VERSION)
            return "the option CustomDomains=" + domains + " asks for version '" + version +
                   "' of the osgTrilinear domain; this build writes versions 0 to " +
                   std::to_string(OSGTRILINEAR_SERIALIZER_VERSION);
    }
    return "";
}

// The writer's options, with the nodekit's domain at `version` added to CustomDomains unless
// they name it already. OpenSceneGraph 3.6.5 parses one domain of that option right (with
// "a:1;b:2" it writes "a 2"): beside a domain of the writer's, the nodekit's stays at 0, with a
// warning, since the properties of later versions are then not in the binary file.
osg::ref_ptr<const osgDB::Options> withDomainVersion(const osgDB::Options* options, int version,
                                                     const std::string& fileName)
{
    const std::string domains = options ? options->getPluginStringData("CustomDomains") : "";
    if (version == 0 || namesDomain(domains))
        return options;
    if (!domains.empty())
    {
        OSG_WARN << "osgTrilinear: writing '" << fileName << "' with CustomDomains=" << domains
                 << ", osgTrilinear's serializers at version 0 (OpenSceneGraph 3.6.5 writes one "
                    "custom domain right): the composition settings of its deformation nodes "
                    "are not in the file"
                 << std::endl;
        return options;
    }
    osg::ref_ptr<osgDB::Options> copy =
        options ? static_cast<osgDB::Options*>(options->clone(osg::CopyOp::SHALLOW_COPY))
                : new osgDB::Options;
    copy->setPluginStringData("CustomDomains",
                              std::string(Library) + ":" + std::to_string(version));
    return copy;
}

class SaveCheck : public osgDB::Registry::WriteFileCallback
{
public:
    explicit SaveCheck(osgDB::Registry::WriteFileCallback* next) : _next(next) {}

    osgDB::ReaderWriter::WriteResult writeNode(const osg::Node& node, const std::string& fileName,
                                               const osgDB::Options* options) override
    {
        osg::ref_ptr<const osgDB::Options> versioned = options;
        const std::string problem = prepare(&node, fileName, versioned);
        if (!problem.empty())
            return refused(fileName, problem);
        return withReason(fileName,
                          _next.valid()
                              ? _next->writeNode(node, fileName, versioned.get())
                              : WriteFileCallback::writeNode(node, fileName, versioned.get()));
    }

    osgDB::ReaderWriter::WriteResult writeObject(const osg::Object& object,
                                                 const std::string& fileName,
                                                 const osgDB::Options* options) override
    {
        osg::ref_ptr<const osgDB::Options> versioned = options;
        const std::string problem =
            prepare(dynamic_cast<const osg::Node*>(&object), fileName, versioned);
        if (!problem.empty())
            return refused(fileName, problem);
        return withReason(fileName,
                          _next.valid()
                              ? _next->writeObject(object, fileName, versioned.get())
                              : WriteFileCallback::writeObject(object, fileName, versioned.get()));
    }

private:
    // OSG's writers fail without a message where the file cannot be opened (osgDB then prints
    // "write error"): the system's reason instead, found by opening the file for appending (an
    // existing file is not truncated; one this creates is removed again).
    static osgDB::ReaderWriter::WriteResult withReason(const std::string& fileName,
                                                       const osgDB::ReaderWriter::WriteResult& r)
    {
        if (r.success() || !r.message().empty() ||
            r.status() != osgDB::ReaderWriter::WriteResult::ERROR_IN_WRITING_FILE)
            return r;
        const bool existed = ::access(fileName.c_str(), F_OK) == 0;
        errno = 0;
        std::FILE* file = std::fopen(fileName.c_str(), "ab");
        if (file)
        {
            std::fclose(file);
            if (!existed)
                std::remove(fileName.c_str());
            return r;
        }
        return osgDB::ReaderWriter::WriteResult(std::string(std::strerror(errno)));
    }

    // osgDB::writeNodeFile() prints the message ("Error writing file ...").
    static osgDB::ReaderWriter::WriteResult refused(const std::string& fileName,
                                                    const std::string& problem)
    {
        return osgDB::ReaderWriter::WriteResult("osgTrilinear: not writing '" + fileName +
                                                "': " + problem);
    }

    // Why the write of node (null: not a node) must not happen, empty when it may; options
    // become the ones to write with.
    static std::string prepare(const osg::Node* node, const std::string& fileName,
                               osg::ref_ptr<const osgDB::Options>& options)
    {
        if (!node || !writtenBySerializers(fileName))
            return "";
        const std::set<std::string> classes = classesOf(*node);
        if (!classes.empty() && options)
        {
            const std::string bad = badDomainVersion(options->getPluginStringData("CustomDomains"));
            if (!bad.empty())
                return bad;
        }
        const std::string problem = missingWrappers(classes);
        if (problem.empty() && !classes.empty() && writtenInBinary(fileName))
            options = withDomainVersion(options.get(), OSGTRILINEAR_SERIALIZER_VERSION, fileName);
        return problem;
    }

    static std::set<std::string> classesOf(const osg::Node& node)
    {
        CollectClasses collect;
        const_cast<osg::Node&>(node).accept(collect);
        return collect.classes;
    }

    // Empty when every object of the nodekit in the graph has its wrapper.
    static std::string missingWrappers(const std::set<std::string>& classes)
    {
        osgDB::ObjectWrapperManager* wrappers =
            osgDB::Registry::instance()->getObjectWrapperManager();
        std::string missing;
        for (const std::string& name : classes)
            if (!wrappers->findWrapper(name))
                missing += (missing.empty() ? "" : ", ") + name;
        if (missing.empty())
            return missing;
        // With the plugin loaded, a class still without a wrapper is one that is never saved.
        if (wrappers->findWrapper("osgTrilinear::DeformationGrid"))
            return missing + " cannot be saved (no serializer); remove it from the graph first";
        return "no serializer for " + missing +
               ": the plugin osgdb_serializers_osgtrilinear was not found on osgDB's library "
               "path (beside the nodekit in osgPlugins-" +
               std::string(osgGetVersion()) + "/, or set OSG_LIBRARY_PATH)";
    }

public:
    /** The callback that was installed before this one. */
    osgDB::Registry::WriteFileCallback* next() const { return _next.get(); }

private:
    osg::ref_ptr<osgDB::Registry::WriteFileCallback> _next;
};

// Installed when the library is loaded, taken back when it is unloaded: the Registry outlives a
// nodekit that came with a plugin (osgviewer unloads its plugins in the Registry's destructor,
// whose callback would then call into unmapped code).
struct InstallSaveCheckOnLoad
{
    InstallSaveCheckOnLoad()
    {
        osgDB::Registry* registry = osgDB::Registry::instance();
        check = new SaveCheck(registry->getWriteFileCallback());
        registry->setWriteFileCallback(check.get());
    }
    ~InstallSaveCheckOnLoad()
    {
        osgDB::Registry* registry = osgDB::Registry::instance();
        if (registry && registry->getWriteFileCallback() == check.get())
            registry->setWriteFileCallback(check->next());
    }
    osg::ref_ptr<SaveCheck> check;
} installSaveCheckOnLoad;

} // namespace
