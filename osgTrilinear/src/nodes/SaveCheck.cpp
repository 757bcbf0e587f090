/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// A write that would lose the nodekit's objects fails instead. When osgDB finds no wrapper for a
// class, OutputStream writes only "osgTrilinear::DeformationGrid { UniqueID 1 }", warns
// "Unsupported wrapper class" and the write still returns success: the model is gone from the
// file. The nodekit puts a write callback on osgDB's Registry when it is loaded: before an .osgt,
// .osgb or .osgx file is written it looks up the wrapper of every osgTrilinear object of the
// graph (node, drawable, callback) and refuses the write, with one message, when one is missing.
// A callback the application had installed before keeps running after the check; one installed
// later replaces the check (osgDB has a single slot).

#include <osgDB/FileNameUtils>
#include <osgDB/ObjectWrapper>
#include <osgDB/Registry>

#include <osg/Callback>
#include <osg/NodeVisitor>
#include <osg/Version>

#include <set>
#include <string>

namespace
{

const char* const Library = "osgTrilinear";

bool writtenBySerializers(const std::string& fileName)
{
    const std::string ext = osgDB::convertToLowerCase(osgDB::getFileExtension(fileName));
    return ext == "osgt" || ext == "osgb" || ext == "osgx" || ext == "osg2";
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

class SaveCheck : public osgDB::Registry::WriteFileCallback
{
public:
    explicit SaveCheck(osgDB::Registry::WriteFileCallback* next) : _next(next) {}

    osgDB::ReaderWriter::WriteResult writeNode(const osg::Node& node, const std::string& fileName,
                                               const osgDB::Options* options) override
    {
        const std::string problem = writtenBySerializers(fileName) ? missingWrappers(node) : "";
        if (!problem.empty())
            return refused(fileName, problem);
        return _next.valid() ? _next->writeNode(node, fileName, options)
                             : WriteFileCallback::writeNode(node, fileName, options);
    }

    osgDB::ReaderWriter::WriteResult writeObject(const osg::Object& object,
                                                 const std::string& fileName,
                                                 const osgDB::Options* options) override
    {
        const osg::Node* node = dynamic_cast<const osg::Node*>(&object);
        const std::string problem =
            node && writtenBySerializers(fileName) ? missingWrappers(*node) : "";
        if (!problem.empty())
            return refused(fileName, problem);
        return _next.valid() ? _next->writeObject(object, fileName, options)
                             : WriteFileCallback::writeObject(object, fileName, options);
    }

private:
    // osgDB::writeNodeFile() prints the message ("Error writing file ...").
    static osgDB::ReaderWriter::WriteResult refused(const std::string& fileName,
                                                    const std::string& problem)
    {
        return osgDB::ReaderWriter::WriteResult("osgTrilinear: not writing '" + fileName +
                                                "': " + problem);
    }

    // Empty when every object of the nodekit in the graph has its wrapper.
    static std::string missingWrappers(const osg::Node& node)
    {
        CollectClasses collect;
        const_cast<osg::Node&>(node).accept(collect);
        osgDB::ObjectWrapperManager* wrappers =
            osgDB::Registry::instance()->getObjectWrapperManager();
        std::string missing;
        for (const std::string& name : collect.classes)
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
