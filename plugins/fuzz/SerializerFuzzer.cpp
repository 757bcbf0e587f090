// SPDX-License-Identifier: MIT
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
// Attachments and anchors: an Attachment holds an osg::Geometry (its Host, an OSG object) before
// its own properties, so its template is a fixed attachment whose prefix runs through the host and
// the inline marker of its anchor array: the anchors (plain numbers since the inline form),
// thickness, offset, width and the host-transform flag are free, and the read attachment is
// updated once on that host (anchor frames, the grid rebuilt). An Anchor alone is read as an
// object (osgDB readObject) with its own three properties free, and its frame is computed on a
// fixed triangle. The nested osgTrilinear::Anchor objects of older attachment files are not
// admitted: they are read by OSG's readObject (class names, block sizes, osg::Object fields).
// An UpdateAttachment (the driver of a plain grid, a node callback) has the Attachment's
// properties and the same kind of template, read as an object: it is set as the update
// callback of a plain grid beside its read host and updated once.
// An UpdateLattice (a node callback: its osg::Callback fields are OSG's) is read as an object with
// its poses free (names, counts, points), and blended into a fixed 2 x 1 x 1 grid, its weights
// set by name.
// Every template is made twice, for versions 0 and 1 of the osgTrilinear domain (a version-1
// file names the domain in its header and holds DeformationNode's composition settings after its
// EvaluationMode, where the fuzzed part of grids and cuboids begins).
// These templates' own files are the seeds for them: with OSGTRILINEAR_FUZZ_TEMPLATE_SEEDS=dir
// set, the fuzzer writes them into dir at start (scripts/fuzz.sh passes dir as a corpus).
//
//   osgTrilinearSerializerFuzzer -max_total_time=60 corpus/ <build>/fuzz-seeds

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>
#include <osgTrilinear/lattice/UpdateLattice>

#include <osg/FrameStamp>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/NodeVisitor>
#include <osg/Notify>
#include <osgDB/FileUtils>
#include <osgDB/Registry>
#include <osgUtil/UpdateVisitor>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace
{

class Silent : public osg::NotifyHandler
{
public:
    void notify(osg::NotifySeverity, const char*) override {}
};

bool finite(const osg::Vec3d& p)
{
    return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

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
            if (!finite(d->deform(domain.center())))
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
    bool object = false;          // read with readObject (an Anchor), not readNode
    // ASCII: the words that may follow the prefix (empty: any, the prefix ends inside one of
    // our properties).
    std::vector<std::string> next;
};

const std::vector<std::string> NodeWords = {"EvaluationMode",
                                            "CompositionTolerance",
                                            "MaxCompositionResolution",
                                            "Domain",
                                            "Resolution",
                                            "ControlPoints",
                                            "Corners",
                                            "}",
                                            ""};
const std::vector<std::string> AnchorWords = {"Vertices", "Position", "TangentPoint", "}", ""};
const std::vector<std::string> LatticeWords = {"Poses", "}", ""};

osgDB::ReaderWriter* reader = nullptr;
osg::ref_ptr<osgDB::Options> asciiOptions, binaryOptions; // reading (the file names its version)
std::vector<Template> binaryTemplates, asciiTemplates;

// How the templates being made are written: one set per version of the osgTrilinear domain
// (a file of version 1 names it in its header, which is part of every template's prefix, and
// holds the properties added in it), their seeds' names prefixed by the version's.
struct Writing
{
    osg::ref_ptr<osgDB::Options> ascii, binary;
    std::string seedPrefix;
} writing;

// Version 0 as ordinary writers write it, with no domain in the header.
void writeVersion(int version)
{
    writing.ascii = new osgDB::Options;
    writing.ascii->setPluginStringData("fileType", "Ascii");
    writing.binary = new osgDB::Options;
    if (version > 0)
        for (osgDB::Options* options : {writing.ascii.get(), writing.binary.get()})
            options->setPluginStringData("CustomDomains",
                                         "osgTrilinear:" + std::to_string(version));
    writing.seedPrefix = "v" + std::to_string(version) + "-";
}

std::string write(const osg::Object& object, const osgDB::Options* options)
{
    std::ostringstream out(std::ios::out | std::ios::binary);
    if (const osg::Node* node = dynamic_cast<const osg::Node*>(&object))
        reader->writeNode(*node, out, options);
    else
        reader->writeObject(object, out, options);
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
    const std::string a = write(*plain, writing.binary.get());
    const std::string b = write(*moded, writing.binary.get());
    Template t;
    t.sizeAt = firstDifference(a, b, 0);
    t.propertiesAt = firstDifference(a, b, t.sizeAt + 8);
    t.prefix = a.substr(0, t.propertiesAt);
    binaryTemplates.push_back(t);
    // ASCII: everything before the first property (after "UniqueID 1").
    const std::string at = write(*plain, writing.ascii.get());
    const std::size_t id = at.find("UniqueID");
    const std::size_t eol = at.find('\n', id);
    Template ta;
    ta.propertiesAt = eol + 1;
    ta.prefix = at.substr(0, ta.propertiesAt);
    ta.next = NodeWords;
    asciiTemplates.push_back(ta);
}

// The binary block size of the root object lies right after its class name; checked against
// what it must hold (the bytes to the end of the file, the root being the file's last object).
std::size_t blockSizeAt(const std::string& bytes, const std::string& className)
{
    const std::size_t at = bytes.find(className) + className.size();
    std::int64_t size = 0;
    if (at >= bytes.size() || at + 8 > bytes.size() ||
        (std::memcpy(&size, bytes.data() + at, 8), size != std::int64_t(bytes.size() - at)))
    {
        std::fprintf(stderr, "no block size after %s in its binary file\n", className.c_str());
        std::abort();
    }
    return at;
}

osg::ref_ptr<osg::Geometry> makeHost()
{
    // A 3 x 2 quad plane, z = 0 (12 vertices), two triangles per quad.
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int j = 0; j <= 2; ++j)
        for (int i = 0; i <= 3; ++i)
            v->push_back(osg::Vec3(float(i), float(j), 0.0f));
    osg::ref_ptr<osg::DrawElementsUShort> t = new osg::DrawElementsUShort(GL_TRIANGLES);
    for (unsigned short j = 0; j < 2; ++j)
        for (unsigned short i = 0; i < 3; ++i)
        {
            const unsigned short a = j * 4 + i, b = a + 1, c = a + 4, d = c + 1;
            for (unsigned short e : {a, b, d, a, d, c})
                t->push_back(e);
        }
    g->setVertexArray(v.get());
    g->addPrimitiveSet(t.get());
    return g;
}

// A 2 x 2 anchor array on the host (anchor n on the quad n's first triangle); first vertex
// `v0` of anchor 0 (so that two of them differ first there). T: an Attachment or its driver
// alone, an UpdateAttachment (the same accessors).
template <class T> osg::ref_ptr<T> makeDriven(osg::Geometry* host, unsigned int v0)
{
    osg::ref_ptr<T> a = new T;
    a->setHost(host);
    std::vector<osg::ref_ptr<osgTrilinear::Anchor>> anchors;
    for (unsigned int n = 0; n < 4; ++n)
    {
        const unsigned int first = (n / 2) * 4 + (n % 2) * 2;
        anchors.push_back(new osgTrilinear::Anchor(n == 0 ? v0 : first, first + 1, first + 5,
                                                   osg::Vec3d(0.25, 0.25, 0.5),
                                                   osg::Vec3d(0.1, 0.8, 0.1)));
    }
    a->setAnchors(2, 2, anchors);
    return a;
}

std::vector<std::pair<std::string, std::string>> templateSeeds; // file name, bytes

// An Attachment (a node) or an UpdateAttachment (an object: the driver of a plain grid), named
// `name` in the seeds' file names.
template <class T> void addAttachmentTemplates(const std::string& className, const char* name)
{
    const bool object = !std::is_base_of<osg::Node, T>::value;
    osg::ref_ptr<osg::Geometry> host = makeHost();
    osg::ref_ptr<T> a = makeDriven<T>(host.get(), 0), b = makeDriven<T>(host.get(), 1);
    const std::string ab = write(*a, writing.binary.get()), bb = write(*b, writing.binary.get());
    Template t;
    t.object = object;
    t.sizeAt = blockSizeAt(ab, className);
    // The first difference is anchor 0's first vertex, after the column and row counts.
    t.propertiesAt = firstDifference(ab, bb, t.sizeAt + 8) - 8;
    const std::string inlineMarker(4, '\xff');
    const std::string at = write(*a, writing.ascii.get());
    const std::string marker = "Anchors INLINE ";
    if (t.propertiesAt < 4 || ab.compare(t.propertiesAt - 4, 4, inlineMarker) != 0 ||
        at.find(marker) == std::string::npos)
    {
        std::fprintf(stderr, "the %s template has no inline anchor array\n", name);
        std::abort();
    }
    t.prefix = ab.substr(0, t.propertiesAt);
    binaryTemplates.push_back(t);
    Template ta;
    ta.object = object;
    ta.propertiesAt = at.find(marker) + marker.size();
    ta.prefix = at.substr(0, ta.propertiesAt);
    asciiTemplates.push_back(ta);
    // Seeds: the template itself and one with every optional property written.
    const std::string seed = writing.seedPrefix + name;
    templateSeeds.emplace_back(seed + ".osgb", ab);
    templateSeeds.emplace_back(seed + ".osgt", at);
    a->setThickness(-0.5);
    a->setOffset(0.25);
    a->setWidth(2.0);
    a->setFollowHostTransforms(false);
    templateSeeds.emplace_back(seed + "-properties.osgb", write(*a, writing.binary.get()));
    templateSeeds.emplace_back(seed + "-properties.osgt", write(*a, writing.ascii.get()));
}

void addAnchorTemplates()
{
    osg::ref_ptr<osgTrilinear::Anchor> a = new osgTrilinear::Anchor(0, 1, 5,
                                                                    osg::Vec3d(0.25, 0.25, 0.5),
                                                                    osg::Vec3d(0.1, 0.8, 0.1)),
                                       b = new osgTrilinear::Anchor(*a);
    b->setVertices(7, 1, 5);
    const std::string ab = write(*a, writing.binary.get()), bb = write(*b, writing.binary.get());
    Template t;
    t.object = true;
    t.sizeAt = blockSizeAt(ab, "osgTrilinear::Anchor");
    // The first difference is the first vertex; the property's presence flag (bool) before it.
    t.propertiesAt = firstDifference(ab, bb, t.sizeAt + 8) - 1;
    t.prefix = ab.substr(0, t.propertiesAt);
    binaryTemplates.push_back(t);
    const std::string at = write(*a, writing.ascii.get());
    Template ta;
    ta.object = true;
    ta.propertiesAt = at.find('\n', at.find("UniqueID")) + 1;
    ta.prefix = at.substr(0, ta.propertiesAt);
    ta.next = AnchorWords;
    asciiTemplates.push_back(ta);
    templateSeeds.emplace_back(writing.seedPrefix + "anchor.osgb", ab);
    templateSeeds.emplace_back(writing.seedPrefix + "anchor.osgt", at);
}

// The fixed grid that poses are blended into (12 points).
osg::ref_ptr<osgTrilinear::DeformationGrid> latticeGrid()
{
    osg::ref_ptr<osgTrilinear::DeformationGrid> g = new osgTrilinear::DeformationGrid;
    g->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 2.0, 1.0, 1.0));
    g->setResolution(2, 1, 1);
    return g;
}

void addLatticeTemplates()
{
    osg::ref_ptr<osgTrilinear::UpdateLattice> a = new osgTrilinear::UpdateLattice,
                                              b = new osgTrilinear::UpdateLattice;
    std::vector<osg::Vec3d> points = latticeGrid()->getControlPoints();
    points[4] += osg::Vec3d(0.0, 0.0, 0.5);
    b->addPose("bend", points);
    const std::string ab = write(*a, writing.binary.get()), bb = write(*b, writing.binary.get());
    Template t;
    t.object = true;
    t.sizeAt = blockSizeAt(ab, "osgTrilinear::UpdateLattice");
    // The first difference is the presence flag of the poses.
    t.propertiesAt = firstDifference(ab, bb, t.sizeAt + 8);
    t.prefix = ab.substr(0, t.propertiesAt);
    binaryTemplates.push_back(t);
    const std::string at = write(*a, writing.ascii.get());
    Template ta;
    ta.object = true;
    ta.propertiesAt = at.find('\n', at.find("UniqueID")) + 1;
    ta.prefix = at.substr(0, ta.propertiesAt);
    ta.next = LatticeWords;
    asciiTemplates.push_back(ta);
    points[7] -= osg::Vec3d(0.25, 0.0, 0.0);
    b->addPose("squash", points);
    templateSeeds.emplace_back(writing.seedPrefix + "lattice.osgb",
                               write(*b, writing.binary.get()));
    templateSeeds.emplace_back(writing.seedPrefix + "lattice.osgt", write(*b, writing.ascii.get()));
}

// With OSGTRILINEAR_FUZZ_TEMPLATE_SEEDS set: the templates' files into that folder.
void writeTemplateSeeds()
{
    const char* dir = std::getenv("OSGTRILINEAR_FUZZ_TEMPLATE_SEEDS");
    if (!dir || !osgDB::makeDirectory(dir))
        return;
    for (const auto& seed : templateSeeds)
        std::ofstream(std::string(dir) + "/" + seed.first, std::ios::binary) << seed.second;
}

bool startsWith(const std::string& s, const std::string& prefix, std::size_t from = 0,
                std::size_t to = std::string::npos)
{
    to = std::min(to, prefix.size());
    return s.size() >= to && std::memcmp(s.data() + from, prefix.data() + from, to - from) == 0;
}

// The accepted form of an input (binary block size patched) and its template, or null.
const Template* admit(std::string& bytes, bool& ascii)
{
    for (const Template& t : binaryTemplates)
        if (startsWith(bytes, t.prefix, 0, t.sizeAt) && startsWith(bytes, t.prefix, t.sizeAt + 8))
        {
            const std::int64_t size = std::int64_t(bytes.size() - t.sizeAt);
            std::memcpy(&bytes[t.sizeAt], &size, 8);
            ascii = false;
            return &t;
        }
    for (const Template& t : asciiTemplates)
        if (startsWith(bytes, t.prefix))
        {
            ascii = true;
            if (t.next.empty())
                return &t;
            // The next token must be ours (or the end): an OSG property here would be read by
            // OSG's serializers of the base classes.
            std::istringstream rest(bytes.substr(t.propertiesAt));
            std::string token;
            rest >> token;
            for (const std::string& word : t.next)
                if (token == word)
                    return &t;
            return nullptr;
        }
    return nullptr;
}

// An anchor read on its own: its frame on a fixed triangle.
void exercise(const osgTrilinear::Anchor& a)
{
    const osgTrilinear::AnchorFrame f = a.computeFrame(
        osg::Vec3d(0.0, 0.0, 0.0), osg::Vec3d(1.0, 0.0, 0.0), osg::Vec3d(0.0, 1.0, 0.0));
    if (!finite(f.origin) || !finite(f.tangent) || !finite(f.normal))
        std::abort(); // the reader let weights through that the frame cannot take
}

// One update traversal, as a viewer's first frame: attachments build their grids there.
void runUpdate(osg::Node& node)
{
    osg::ref_ptr<osgUtil::UpdateVisitor> update = new osgUtil::UpdateVisitor;
    osg::ref_ptr<osg::FrameStamp> stamp = new osg::FrameStamp;
    stamp->setFrameNumber(1);
    update->setFrameStamp(stamp.get());
    update->setTraversalNumber(1);
    node.accept(*update);
}

// Poses read: blended into the fixed grid at half weight each, and applied by an update.
void exercise(osgTrilinear::UpdateLattice& lattice)
{
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = latticeGrid();
    for (const osgTrilinear::UpdateLattice::Pose& pose : lattice.getPoses())
        lattice.setWeight(pose.name, 0.5f);
    std::vector<osg::Vec3d> points;
    if (lattice.blend(*grid, points))
        for (const osg::Vec3d& p : points)
            if (!finite(p))
                std::abort(); // the reader let poses through whose blend is not finite
    grid->setUpdateCallback(&lattice);
    runUpdate(*grid);
    Exercise e;
    grid->accept(e);
    grid->setUpdateCallback(nullptr);
}

// A driver read: the update callback of a plain grid beside its read host, updated once (anchor
// frames, the grid rebuilt through the grid's setters).
void exercise(osgTrilinear::UpdateAttachment& driver)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    if (osg::Geometry* host = driver.getHost())
    {
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(host);
        root->addChild(geode.get());
    }
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->setUpdateCallback(&driver);
    root->addChild(grid.get());
    runUpdate(*root);
    Exercise e;
    root->accept(e);
    grid->setUpdateCallback(nullptr);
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
    // The osgdb_osg plugin writes text to a stream only when told by the plugin string data
    // "fileType" (its option string "Ascii" is not read there: with it alone, every template
    // was binary and no text input was ever admitted). Reading detects the format itself.
    asciiOptions = new osgDB::Options;
    asciiOptions->setPluginStringData("fileType", "Ascii");
    binaryOptions = new osgDB::Options;
    osg::ref_ptr<osgTrilinear::DeformationGrid> g1 = new osgTrilinear::DeformationGrid,
                                                g2 = new osgTrilinear::DeformationGrid;
    osg::ref_ptr<osgTrilinear::TrilinearTransform> t1 = new osgTrilinear::TrilinearTransform,
                                                   t2 = new osgTrilinear::TrilinearTransform;
    for (int version : {0, 1})
    {
        writeVersion(version);
        addTemplates(g1.get(), g2.get());
        addTemplates(t1.get(), t2.get());
        addAttachmentTemplates<osgTrilinear::Attachment>("osgTrilinear::Attachment", "attachment");
        addAttachmentTemplates<osgTrilinear::UpdateAttachment>("osgTrilinear::UpdateAttachment",
                                                               "driver");
        addAnchorTemplates();
        addLatticeTemplates();
    }
    writeTemplateSeeds();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    std::string bytes(reinterpret_cast<const char*>(data), size);
    bool ascii = false;
    const Template* t = admit(bytes, ascii);
    if (!t)
        return -1; // not added to the corpus
    std::istringstream in(bytes, std::ios::in | std::ios::binary);
    const osgDB::Options* options = ascii ? asciiOptions.get() : binaryOptions.get();
    if (t->object)
    {
        osgDB::ReaderWriter::ReadResult rr = reader->readObject(in, options);
        if (auto* a = dynamic_cast<osgTrilinear::Anchor*>(rr.getObject()))
            exercise(*a);
        else if (auto* l = dynamic_cast<osgTrilinear::UpdateLattice*>(rr.getObject()))
            exercise(*l);
        else if (auto* d = dynamic_cast<osgTrilinear::UpdateAttachment*>(rr.getObject()))
            exercise(*d);
        return 0;
    }
    osgDB::ReaderWriter::ReadResult rr = reader->readNode(in, options);
    if (osg::Node* node = rr.getNode())
    {
        runUpdate(*node);
        node->getBound();
        Exercise exercise;
        node->accept(exercise);
    }
    return 0;
}
