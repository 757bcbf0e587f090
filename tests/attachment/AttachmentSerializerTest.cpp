// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Attachments and anchors through the serializer plugin (.osgt, .osgb, .osgx): every property
// read back, the host shared with the scene (one object, referenced by its unique ID), and the
// grid rebuilt from the read anchors equal to the original.
#include "AttachmentSerializerTestUtil.h"

#include <osgTrilinear/attachment/Attachment>

#include <osg/Geode>
#include <osgDB/FileUtils>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <osgDB/WriteFile>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using osgTrilinear::Anchor;
using osgTrilinear::Attachment;
using namespace attachtest;

namespace
{

osg::ref_ptr<osg::Group> makeScene(bool hostFirst)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Geometry> host = makePlane(8, 4);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(host.get());
    osg::ref_ptr<Attachment> a = new Attachment;
    a->setName("patch");
    a->setHost(host.get());
    a->setAnchors(3, 2, patchAnchors());
    a->setThickness(-0.3333333333333333);
    a->setOffset(0.0123456789012345);
    a->setWidth(0.7);
    a->setFollowHostTransforms(false);
    a->setDomain(osg::BoundingBoxd(-1.0, -2.0, -3.0, 1.0, 2.0, 3.0));
    // A child shared with the root: one object in the file (by its unique ID), one after reading.
    osg::ref_ptr<osg::Geode> shared = new osg::Geode;
    shared->setName("shared child");
    a->addChild(shared.get());
    if (hostFirst)
        root->addChild(geode.get());
    root->addChild(a.get());
    if (!hostFirst)
        root->addChild(geode.get());
    root->addChild(shared.get());
    return root;
}

Attachment* attachmentOf(osg::Node* root)
{
    return childOf<Attachment>(root);
}

} // namespace

TEST(AttachmentSerializerTest, EveryPropertyRoundTripsAndTheHostIsShared)
{
    for (const char* ext : {"osgt", "osgb", "osgx"})
        for (bool hostFirst : {true, false})
        {
            osg::ref_ptr<osg::Group> scene = makeScene(hostFirst);
            Attachment* a = attachmentOf(scene.get());
            // The composition settings (version 1), the last properties, after the anchors.
            a->setCompositionTolerance(0.0625);
            a->setMaxCompositionResolution(7);
            update(scene.get(), 1, 0.0);
            const std::string path = std::string("attachment_roundtrip_") +
                                     (hostFirst ? "hostfirst." : "hostlast.") + ext;
            ASSERT_TRUE(osgDB::writeNodeFile(*scene, path)) << path;
            osg::ref_ptr<osg::Node> read = osgDB::readRefNodeFile(path);
            ASSERT_TRUE(read.valid()) << path;
            Attachment* b = attachmentOf(read.get());
            ASSERT_NE(b, nullptr) << path << ": no Attachment read (wrapper missing?)";
            EXPECT_EQ(b->getName(), "patch");
            ASSERT_NE(b->getHost(), nullptr) << path;
            EXPECT_EQ(b->getHost(), geometryOf(read.get())) << path << ": the host is not shared";
            EXPECT_EQ(b->getNumColumns(), 3u);
            EXPECT_EQ(b->getNumRows(), 2u);
            ASSERT_EQ(b->getAnchors().size(), a->getAnchors().size());
            for (std::size_t n = 0; n < a->getAnchors().size(); ++n)
            {
                const Anchor &x = *a->getAnchors()[n], &y = *b->getAnchors()[n];
                for (unsigned int v = 0; v < 3; ++v)
                    EXPECT_EQ(x.getVertex(v), y.getVertex(v));
                EXPECT_EQ(x.getPosition(), y.getPosition()) << path;
                EXPECT_EQ(x.getTangentPoint(), y.getTangentPoint()) << path;
            }
            EXPECT_EQ(b->getThickness(), a->getThickness()) << path;
            EXPECT_EQ(b->getOffset(), a->getOffset()) << path;
            EXPECT_EQ(b->getWidth(), a->getWidth()) << path;
            EXPECT_EQ(b->getFollowHostTransforms(), a->getFollowHostTransforms());
            EXPECT_EQ(b->getDomain(), a->getDomain()) << path;
            EXPECT_EQ(b->getCompositionTolerance(), 0.0625) << path;
            EXPECT_EQ(b->getMaxCompositionResolution(), 7) << path;
            ASSERT_EQ(b->getNumChildren(), 1u);
            osg::Group* readRoot = read->asGroup();
            EXPECT_EQ(b->getChild(0), readRoot->getChild(readRoot->getNumChildren() - 1))
                << path << ": the shared child was read twice";
            EXPECT_EQ(b->getChild(0)->getName(), "shared child");
            // The grid rebuilt from the read anchors on the read host.
            update(read.get(), 1, 0.0);
            EXPECT_GE(b->getRebuildCount(), 1u);
            const std::vector<osg::Vec3d> pa = a->getControlPoints(), pb = b->getControlPoints();
            ASSERT_EQ(pa.size(), pb.size());
            for (std::size_t n = 0; n < pa.size(); ++n)
                EXPECT_LE((pa[n] - pb[n]).length(), 1e-12) << path;
            std::remove(path.c_str());
        }
}

TEST(AttachmentSerializerTest, DefaultsAreNotWrittenAndReadBack)
{
    osg::ref_ptr<Attachment> a = new Attachment;
    ASSERT_TRUE(osgDB::writeNodeFile(*a, "attachment_default.osgt"));
    osg::ref_ptr<Attachment> b =
        dynamic_cast<Attachment*>(osgDB::readRefNodeFile("attachment_default.osgt").get());
    ASSERT_TRUE(b.valid());
    EXPECT_EQ(b->getHost(), nullptr);
    EXPECT_TRUE(b->getAnchors().empty());
    EXPECT_EQ(b->getThickness(), 1.0);
    EXPECT_EQ(b->getOffset(), 0.0);
    EXPECT_EQ(b->getWidth(), 1.0);
    EXPECT_TRUE(b->getFollowHostTransforms());
    std::remove("attachment_default.osgt");
}

namespace
{

// Replaces the first line of text that starts (after indentation) with key by replacement.
std::string withLine(const std::string& text, const std::string& key, const std::string& line)
{
    std::istringstream in(text);
    std::string out, l;
    bool done = false;
    while (std::getline(in, l))
    {
        const std::size_t first = l.find_first_not_of(' ');
        if (!done && first != std::string::npos && l.compare(first, key.size(), key) == 0)
        {
            l = l.substr(0, first) + line;
            done = true;
        }
        out += l + "\n";
    }
    EXPECT_TRUE(done) << "no line starting with " << key;
    return out;
}

} // namespace

TEST(AttachmentSerializerTest, CommittedSamplesOfBothAnchorFormsRead)
{
    // tests/data/plugins/v0/attachment-nested.* were written before the anchors went inline
    // (nested osgTrilinear::Anchor objects), attachment-inline.* after; both hold a 4 x 2 quad
    // plane host (15 vertices) in a Geode, then an Attachment "patch" of 3 x 2 anchors, anchor n
    // on vertices n, n + 1, n + 6 at (n / 8, 1 / 3, 1 / 2), tangent point (0, 2 / 7, 5 / 7 + n),
    // thickness -1/3, offset 0.0123456789012345, width 0.7, host transforms not followed, and a
    // Geode "shared child" below the attachment and the root.
    for (const char* form : {"nested", "inline"})
        for (const char* ext : {"osgt", "osgb", "osgx"})
        {
            const std::string path = std::string(OSGTRILINEAR_TEST_DATA_DIR) +
                                     "/plugins/v0/attachment-" + form + "." + ext;
            const std::string text = readWhole(path);
            ASSERT_FALSE(text.empty()) << path;
            // The sample is of the form its name says (.osgx spells "::" as "--").
            const std::string anchorClass =
                std::string("osgTrilinear") + (std::string(ext) == "osgx" ? "--" : "::") + "Anchor";
            EXPECT_EQ(text.find(anchorClass) != std::string::npos, std::string(form) == "nested")
                << path;
            osg::ref_ptr<osg::Node> read = osgDB::readRefNodeFile(path);
            ASSERT_TRUE(read.valid()) << path;
            Attachment* b = attachmentOf(read.get());
            ASSERT_NE(b, nullptr) << path;
            EXPECT_EQ(b->getName(), "patch");
            ASSERT_NE(b->getHost(), nullptr) << path;
            EXPECT_EQ(b->getHost(), geometryOf(read.get())) << path;
            ASSERT_EQ(b->getNumColumns(), 3u) << path;
            ASSERT_EQ(b->getNumRows(), 2u) << path;
            for (unsigned int n = 0; n < 6; ++n)
            {
                const Anchor& x = *b->getAnchors()[n];
                EXPECT_EQ(x.getVertex(0), n) << path;
                EXPECT_EQ(x.getVertex(1), n + 1) << path;
                EXPECT_EQ(x.getVertex(2), n + 6) << path;
                EXPECT_EQ(x.getPosition(), osg::Vec3d(0.125 * n, 1.0 / 3.0, 0.5)) << path;
                EXPECT_EQ(x.getTangentPoint(), osg::Vec3d(0.0, 2.0 / 7.0, 5.0 / 7.0 + n)) << path;
            }
            EXPECT_EQ(b->getThickness(), -0.3333333333333333) << path;
            EXPECT_EQ(b->getOffset(), 0.0123456789012345) << path;
            EXPECT_EQ(b->getWidth(), 0.7) << path;
            EXPECT_FALSE(b->getFollowHostTransforms()) << path;
            ASSERT_EQ(b->getNumChildren(), 1u) << path;
            EXPECT_EQ(b->getChild(0)->getName(), "shared child") << path;
            EXPECT_EQ(b->getChild(0), read->asGroup()->getChild(2)) << path;
            // The grid is built from the read anchors on the read host.
            update(read.get(), 1, 0.0);
            EXPECT_GE(b->getRebuildCount(), 1u) << path;
            for (const osgTrilinear::AnchorFrame& f : b->getFrames())
                EXPECT_TRUE(f.valid()) << path;
        }
}

TEST(AttachmentSerializerTest, BadAttachmentAndAnchorFilesFailWithAMessage)
{
    // A valid attachment, written alone (its host inline): each mutation of it must be a failed
    // read with a message naming the problem. (The nested-object form of older files has its
    // samples in tests/data/plugins/bad/.)
    osg::ref_ptr<osg::Group> scene = makeScene(true);
    Attachment* a = attachmentOf(scene.get());
    ASSERT_TRUE(osgDB::writeNodeFile(*a, "attachment_alone.osgt"));
    const std::string valid = readWhole("attachment_alone.osgt");
    std::remove("attachment_alone.osgt");
    // The anchors are plain numbers (no nested osgTrilinear::Anchor objects, which the fuzzer
    // could not mutate: their class names and osg::Object fields are OpenSceneGraph's).
    ASSERT_NE(valid.find("Anchors INLINE 3 2 {"), std::string::npos);
    EXPECT_EQ(valid.find("osgTrilinear::Anchor"), std::string::npos);
    // The unmutated file reads (so that a failure below is the mutation's).
    writeWhole("attachment_valid.osgt", valid);
    ASSERT_TRUE(osgDB::readRefNodeFile("attachment_valid.osgt").valid());
    std::remove("attachment_valid.osgt");

    expectReadsFail(
        "attachment_bad_",
        {
            {"thickness-zero", withLine(valid, "Thickness ", "Thickness 0"), "zero thickness"},
            {"width-negative", withLine(valid, "Width ", "Width -1"), "width must be positive"},
            {"offset-nan", withLine(valid, "Offset ", "Offset nan"), "not finite"},
            {"anchors-zero-columns", withLine(valid, "Anchors ", "Anchors INLINE 0 2 {"),
             "each side must be in"},
            {"anchors-huge", withLine(valid, "Anchors ", "Anchors INLINE 4000000000 4000000000 {"),
             "each side must be in"},
            {"anchors-more-than-written", withLine(valid, "Anchors ", "Anchors INLINE 3 3 {"),
             "anchor 6: '}' is not a vertex index"},
            {"anchors-row-word", withLine(valid, "Anchors ", "Anchors INLINE 3 two {"),
             "'two' is not a row count"},
            {"anchors-negative-columns", withLine(valid, "Anchors ", "Anchors INLINE -3 2 {"),
             "'-3' is not a column count"},
            {"anchors-marker-unknown", withLine(valid, "Anchors ", "Anchors INLIN 3 2 {"),
             "'INLIN' is neither INLINE nor a column count"},
            {"anchor-vertex-word",
             withLine(valid, "10 11 20 ", "10 eleven 20 0.2 0.3 0.5 0 0.5 0.5"),
             "'eleven' is not a vertex index"},
            {"anchor-position-zero-sum", withLine(valid, "10 11 20 ", "10 11 20 0 0 0 0 0.5 0.5"),
             "barycentric coordinates sum to zero"},
            {"anchor-position-relative-zero-sum",
             withLine(valid, "10 11 20 ", "10 11 20 1e20 -1e20 1 0 0.5 0.5"),
             "barycentric coordinates sum to zero"},
            {"anchor-tangent-inf", withLine(valid, "10 11 20 ", "10 11 20 0.2 0.3 0.5 inf 0 1"),
             "anchor 0 (tangent point): a value is not finite"},
            {"anchor-position-huge",
             withLine(valid, "10 11 20 ", "10 11 20 1e31 0.3 0.5 0 0.5 0.5"), "beyond +-1e30"},
            {"truncated", valid.substr(0, valid.find("12 13 22 ")), "Failed"},
        });
}
