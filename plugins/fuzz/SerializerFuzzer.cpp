/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// libFuzzer target of the osgTrilinear wrappers: each input is a whole .osgb or .osgt file (the
// seeds are the files the plugin tests write), read by osgDB's own reader (the osgdb_osg plugin)
// into the wrappers, which are linked in. A scene that reads back is then used the way a viewer
// would (bound, evaluation), so that a node left in a bad state shows up too.
//
// OpenSceneGraph 3.6.5's reader itself does not survive arbitrary bytes in the parts it owns (a
// truncated binary header leaves its fields uninitialised and can loop for minutes over a garbage
// custom-domain count; string and array sizes are trusted, so one mutated byte allocates
// gigabytes). Those are OSG's, not the wrappers': inputs whose OSG-owned part differs from what
// osgDB writes for a node of our classes are rejected (-1), so that the fuzzer spends its time
// on the osgTrilinear properties. Everything from the first osgTrilinear property on is free.
//
//   osgTrilinearSerializerFuzzer -max_total_time=60 corpus/ <build>/fuzz-seeds

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>

#include <osg/NodeVisitor>
#include <osg/Notify>
#include <osgDB/Registry>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace
{

class Silent : public osg::NotifyHandler
{
public:
    void notify(osg::NotifySeverity, const char*) override {}
};

// Touches every deformation node of a scene that was read.
class Exercise : public osg::NodeVisitor
{
public:
    Exercise() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Transform& t) override
    {
        if (auto* d = dynamic_cast<osgTrilinear::DeformationNode*>(&t))
        {
            const osg::BoundingBoxd domain = d->getDomain();
            const osg::Vec3d p = d->deform(domain.center());
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
                std::abort(); // the reader let a non-finite deformation through
            d->computeDeformedBound(domain);
        }
        traverse(t);
    }
};

// What osgDB writes for a default node of one class, up to the first osgTrilinear property.
struct Template
{
    std::string prefix;           // binary: with the block size masked out
    std::size_t sizeAt = 0;       // binary: where the object's block size (int64) lies
    std::size_t propertiesAt = 0; // where the osgTrilinear properties begin
};

osgDB::ReaderWriter* reader = nullptr;
osg::ref_ptr<osgDB::Options> asciiOptions, binaryOptions;
std::vector<Template> binaryTemplates, asciiTemplates;

std::string write(const osg::Node& node, const osgDB::Options* options)
{
    std::ostringstream out(std::ios::out | std::ios::binary);
    reader->writeNode(node, out, options);
    return out.str();
}

std::size_t firstDifference(const std::string& a, const std::string& b, std::size_t from)
{
    std::size_t i = from;
    while (i < a.size() && i < b.size() && a[i] == b[i])
        ++i;
    return i;
}

void addTemplates(osgTrilinear::DeformationNode* plain, osgTrilinear::DeformationNode* moded)
{
    moded->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
    // Binary: the block size is the first difference, the properties the next one after it.
    const std::string a = write(*plain, binaryOptions.get());
    const std::string b = write(*moded, binaryOptions.get());
    Template t;
    t.sizeAt = firstDifference(a, b, 0);
    t.propertiesAt = firstDifference(a, b, t.sizeAt + 8);
    t.prefix = a.substr(0, t.propertiesAt);
    binaryTemplates.push_back(t);
    // ASCII: everything before the first property (after "UniqueID 1").
    const std::string at = write(*plain, asciiOptions.get());
    const std::size_t id = at.find("UniqueID");
    const std::size_t eol = at.find('\n', id);
    Template ta;
    ta.propertiesAt = eol + 1;
    ta.prefix = at.substr(0, ta.propertiesAt);
    asciiTemplates.push_back(ta);
}

bool startsWith(const std::string& s, const std::string& prefix, std::size_t from = 0,
                std::size_t to = std::string::npos)
{
    to = std::min(to, prefix.size());
    return s.size() >= to && std::memcmp(s.data() + from, prefix.data() + from, to - from) == 0;
}

// The accepted form of an input (binary block size patched), or false.
bool admit(std::string& bytes, bool& ascii)
{
    for (const Template& t : binaryTemplates)
        if (startsWith(bytes, t.prefix, 0, t.sizeAt) && startsWith(bytes, t.prefix, t.sizeAt + 8))
        {
            const std::int64_t size = std::int64_t(bytes.size() - t.sizeAt);
            std::memcpy(&bytes[t.sizeAt], &size, 8);
            ascii = false;
            return true;
        }
    for (const Template& t : asciiTemplates)
        if (startsWith(bytes, t.prefix))
        {
            // The next token must be ours (or the end): an OSG property here would be read by
            // OSG's serializers of the base classes.
            std::istringstream rest(bytes.substr(t.propertiesAt));
            std::string token;
            rest >> token;
            static const char* const ours[] = {
                "EvaluationMode", "Domain", "Resolution", "ControlPoints", "Corners", "}", ""};
            for (const char* o : ours)
                if (token == o)
                {
                    ascii = true;
                    return true;
                }
            return false;
        }
    return false;
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
    osg::setNotifyHandler(new Silent);
    osg::setNotifyLevel(osg::WARN);
    reader = osgDB::Registry::instance()->getReaderWriterForExtension("osgt");
    if (!reader)
    {
        std::fprintf(stderr, "no osgDB reader for .osgt (osgdb_osg plugin)\n");
        std::abort();
    }
    asciiOptions = new osgDB::Options("Ascii");
    binaryOptions = new osgDB::Options;
    osg::ref_ptr<osgTrilinear::DeformationGrid> g1 = new osgTrilinear::DeformationGrid,
                                                g2 = new osgTrilinear::DeformationGrid;
    osg::ref_ptr<osgTrilinear::TrilinearTransform> t1 = new osgTrilinear::TrilinearTransform,
                                                   t2 = new osgTrilinear::TrilinearTransform;
    addTemplates(g1.get(), g2.get());
    addTemplates(t1.get(), t2.get());
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string bytes(reinterpret_cast<const char*>(data), size);
    bool ascii = false;
    if (!admit(bytes, ascii))
        return -1; // not added to the corpus
    std::istringstream in(bytes, std::ios::in | std::ios::binary);
    osgDB::ReaderWriter::ReadResult rr =
        reader->readNode(in, ascii ? asciiOptions.get() : binaryOptions.get());
    if (osg::Node* node = rr.getNode())
    {
        node->getBound();
        Exercise exercise;
        node->accept(exercise);
    }
    return 0;
}
