// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// A plain DeformationGrid driven by an UpdateAttachment through the serializer plugin (.osgt,
// .osgb, .osgx): the driver read back as the grid's update callback with every property, the host
// shared with the scene, the late-host check taken over rather than doubled, and the grid rebuilt
// equal to the original; the committed Attachment files written before the driver and the
// committed driven-grid files refresh to the grid the anchors define (frames written out from the
// read host's vertices); bad driver files fail with a message.
#include "AttachmentSerializerTestUtil.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>

#include <osg/Geode>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <osgDB/WriteFile>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using osgTrilinear::Anchor;
using osgTrilinear::AnchorFrame;
using osgTrilinear::Attachment;
using osgTrilinear::DeformationGrid;
using osgTrilinear::LateHostCheck;
using osgTrilinear::UpdateAttachment;
using namespace attachtest;

namespace
{

// A 3 x 2 patch on a plane host, driven; the host after the grid or before it.
osg::ref_ptr<osg::Group> makeDrivenScene(bool hostFirst)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Geometry> host = makePlane(8, 4);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(host.get());
    osg::ref_ptr<UpdateAttachment> driver = new UpdateAttachment;
    driver->setName("driver");
    driver->setHost(host.get());
    driver->setAnchors(3, 2, patchAnchors());
    driver->setThickness(-0.3333333333333333);
    driver->setOffset(0.0123456789012345);
    driver->setWidth(0.7);
    driver->setFollowHostTransforms(false);
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setName("driven");
    grid->setDomain(osg::BoundingBoxd(-1.0, -2.0, -3.0, 1.0, 2.0, 3.0));
    grid->setUpdateCallback(driver.get());
    if (hostFirst)
        root->addChild(geode.get());
    root->addChild(grid.get());
    if (!hostFirst)
        root->addChild(geode.get());
    return root;
}

std::vector<const LateHostCheck*> lateHostChecks(const osg::Node& node)
{
    std::vector<const LateHostCheck*> checks;
    for (const osg::Callback* cb = node.getCullCallback(); cb; cb = cb->getNestedCallback())
        if (auto* c = dynamic_cast<const LateHostCheck*>(cb))
            checks.push_back(c);
    return checks;
}

} // namespace

TEST(UpdateAttachmentSerializerTest, ADrivenGridRoundTripsWithItsDriverAndItsCheck)
{
    for (const char* ext : {"osgt", "osgb", "osgx"})
        for (bool hostFirst : {true, false})
        {
            osg::ref_ptr<osg::Group> scene = makeDrivenScene(hostFirst);
            DeformationGrid* grid = childOf<DeformationGrid>(scene.get());
            auto* driver = dynamic_cast<UpdateAttachment*>(grid->getUpdateCallback());
            update(scene.get(), 1, 0.0); // the first refresh adds the late-host check
            ASSERT_EQ(lateHostChecks(*grid).size(), 1u);
            const std::string path =
                std::string("driven_roundtrip_") + (hostFirst ? "hostfirst." : "hostlast.") + ext;
            ASSERT_TRUE(osgDB::writeNodeFile(*scene, path)) << path;
            osg::ref_ptr<osg::Node> read = osgDB::readRefNodeFile(path);
            std::remove(path.c_str());
            ASSERT_TRUE(read.valid()) << path;
            DeformationGrid* g = childOf<DeformationGrid>(read.get());
            ASSERT_NE(g, nullptr) << path;
            EXPECT_EQ(dynamic_cast<Attachment*>(g), nullptr) << path;
            EXPECT_EQ(g->getName(), "driven");
            EXPECT_EQ(g->getDomain(), grid->getDomain()) << path;
            auto* d = dynamic_cast<UpdateAttachment*>(g->getUpdateCallback());
            ASSERT_NE(d, nullptr) << path << ": no UpdateAttachment read (wrapper missing?)";
            EXPECT_EQ(d->getName(), "driver");
            EXPECT_EQ(d->getHost(), geometryOf(read.get())) << path << ": the host is not shared";
            ASSERT_NE(d->getHost(), nullptr) << path;
            EXPECT_EQ(d->getNumColumns(), 3u);
            EXPECT_EQ(d->getNumRows(), 2u);
            ASSERT_EQ(d->getAnchors().size(), driver->getAnchors().size());
            for (std::size_t n = 0; n < d->getAnchors().size(); ++n)
            {
                const Anchor &x = *driver->getAnchors()[n], &y = *d->getAnchors()[n];
                for (unsigned int v = 0; v < 3; ++v)
                    EXPECT_EQ(x.getVertex(v), y.getVertex(v)) << path;
                EXPECT_EQ(x.getPosition(), y.getPosition()) << path;
                EXPECT_EQ(x.getTangentPoint(), y.getTangentPoint()) << path;
            }
            EXPECT_EQ(d->getThickness(), driver->getThickness()) << path;
            EXPECT_EQ(d->getOffset(), driver->getOffset()) << path;
            EXPECT_EQ(d->getWidth(), driver->getWidth()) << path;
            EXPECT_EQ(d->getFollowHostTransforms(), driver->getFollowHostTransforms()) << path;
            // The check was read (it has no driver yet) and is taken over at the first update.
            ASSERT_EQ(lateHostChecks(*g).size(), 1u) << path;
            EXPECT_EQ(lateHostChecks(*g)[0]->getDriver(), nullptr) << path;
            update(read.get(), 1, 0.0);
            ASSERT_EQ(lateHostChecks(*g).size(), 1u) << path;
            EXPECT_EQ(lateHostChecks(*g)[0]->getDriver(), d) << path;
            EXPECT_EQ(d->getGrid(), g) << path;
            EXPECT_EQ(d->getRebuildCount(), 1u) << path;
            const std::vector<osg::Vec3d> pa = grid->getControlPoints(), pb = g->getControlPoints();
            ASSERT_EQ(pa.size(), pb.size()) << path;
            EXPECT_LE(maxDistance(pa, pb), 1e-12) << path;
        }
}

TEST(UpdateAttachmentSerializerTest, CommittedAttachmentSamplesRefreshToTheAnchorsGrid)
{
    // The samples of AttachmentSerializerTest.CommittedSamplesOfBothAnchorFormsRead (written
    // before the driver, with the identity grid in them; that test checks the anchors read):
    // read and updated, the grid is the one their anchors define on the read host, offset
    // 0.0123456789012345 and thickness -1/3 (the sample's values).
    for (const char* form : {"nested", "inline"})
        for (const char* ext : {"osgt", "osgb", "osgx"})
        {
            const std::string path = std::string(OSGTRILINEAR_TEST_DATA_DIR) +
                                     "/plugins/v0/attachment-" + form + "." + ext;
            osg::ref_ptr<osg::Node> read = osgDB::readRefNodeFile(path);
            ASSERT_TRUE(read.valid()) << path;
            Attachment* a = childOf<Attachment>(read.get());
            ASSERT_NE(a, nullptr) << path;
            ASSERT_NE(a->getHost(), nullptr) << path;
            ASSERT_EQ(a->getAnchors().size(), 6u) << path;
            EXPECT_EQ(a->getUpdateCallback(), nullptr) << path; // the driver is the node's own
            update(read.get(), 1, 0.0);
            ASSERT_EQ(a->getRebuildCount(), 1u) << path;
            EXPECT_EQ(a->getResolution(), osg::Vec3i(2, 1, 1)) << path;
            EXPECT_LE(
                maxDistance(a->getControlPoints(), patchPoints(*a->getHost(), a->getAnchors(),
                                                               0.0123456789012345, -1.0 / 3.0)),
                1e-12)
                << path;
        }
}

TEST(UpdateAttachmentSerializerTest, CommittedDrivenGridSamplesReadAndRefreshAsWritten)
{
    // tests/data/plugins/v1/driven-grid.* hold the host makePlane(8, 4) in a Geode, then a
    // DeformationGrid "driven" (domain -1 -2 -3 to 1 2 3) driven by an UpdateAttachment "driver"
    // of patchAnchors() (3 x 2), thickness -1/3, offset 0.0123456789012345, width 0.7, host
    // transforms not followed, written after one update: with its LateHostCheck and the grid of
    // that refresh.
    for (const char* ext : {"osgt", "osgb", "osgx"})
    {
        const std::string path =
            std::string(OSGTRILINEAR_TEST_DATA_DIR) + "/plugins/v1/driven-grid." + ext;
        osg::ref_ptr<osg::Node> read = osgDB::readRefNodeFile(path);
        ASSERT_TRUE(read.valid()) << path;
        DeformationGrid* g = childOf<DeformationGrid>(read.get());
        ASSERT_NE(g, nullptr) << path;
        EXPECT_EQ(g->getName(), "driven");
        EXPECT_EQ(g->getDomain(), osg::BoundingBoxd(-1.0, -2.0, -3.0, 1.0, 2.0, 3.0)) << path;
        auto* d = dynamic_cast<UpdateAttachment*>(g->getUpdateCallback());
        ASSERT_NE(d, nullptr) << path;
        EXPECT_EQ(d->getName(), "driver");
        ASSERT_NE(d->getHost(), nullptr) << path;
        EXPECT_EQ(d->getHost(), geometryOf(read.get())) << path;
        const std::vector<osg::ref_ptr<Anchor>> expected = patchAnchors();
        ASSERT_EQ(d->getNumColumns(), 3u) << path;
        ASSERT_EQ(d->getNumRows(), 2u) << path;
        for (std::size_t n = 0; n < expected.size(); ++n)
        {
            for (unsigned int v = 0; v < 3; ++v)
                EXPECT_EQ(d->getAnchors()[n]->getVertex(v), expected[n]->getVertex(v)) << path;
            EXPECT_EQ(d->getAnchors()[n]->getPosition(), expected[n]->getPosition()) << path;
            EXPECT_EQ(d->getAnchors()[n]->getTangentPoint(), expected[n]->getTangentPoint())
                << path;
        }
        EXPECT_EQ(d->getThickness(), -0.3333333333333333) << path;
        EXPECT_EQ(d->getOffset(), 0.0123456789012345) << path;
        EXPECT_EQ(d->getWidth(), 0.7) << path;
        EXPECT_FALSE(d->getFollowHostTransforms()) << path;
        ASSERT_EQ(lateHostChecks(*g).size(), 1u) << path;
        // The grid as written, and as refreshed now: both the anchors' grid.
        const std::vector<osg::Vec3d> written = g->getControlPoints();
        const std::vector<osg::Vec3d> oracle =
            patchPoints(*d->getHost(), expected, 0.0123456789012345, -1.0 / 3.0);
        EXPECT_LE(maxDistance(written, oracle), 1e-12) << path;
        update(read.get(), 1, 0.0);
        EXPECT_EQ(d->getRebuildCount(), 1u) << path;
        EXPECT_EQ(g->getResolution(), osg::Vec3i(2, 1, 1)) << path;
        EXPECT_EQ(g->getControlPoints(), written) << path;
        ASSERT_EQ(lateHostChecks(*g).size(), 1u) << path;
        EXPECT_EQ(lateHostChecks(*g)[0]->getDriver(), d) << path;
    }
}

TEST(UpdateAttachmentSerializerTest, BadDriverFilesFailWithAMessage)
{
    osg::ref_ptr<osg::Group> scene = makeDrivenScene(true);
    ASSERT_TRUE(osgDB::writeNodeFile(*scene, "driven_valid.osgt"));
    const std::string valid = readWhole("driven_valid.osgt");
    std::remove("driven_valid.osgt");
    ASSERT_NE(valid.find("osgTrilinear::UpdateAttachment"), std::string::npos);
    const auto replaced = [&](const std::string& from, const std::string& to)
    {
        const std::size_t at = valid.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? valid
                                       : valid.substr(0, at) + to + valid.substr(at + from.size());
    };
    expectReadsFail(
        "driven_bad_",
        {
            {"thickness-zero", replaced("Thickness -0.3", "Thickness 0 -0.3"),
             "UpdateAttachment::Thickness: zero thickness"},
            {"width-negative", replaced("Width 0.", "Width -0."),
             "UpdateAttachment::Width: the width must be positive"},
            {"offset-inf", replaced("Offset 0.0123", "Offset inf 0.0123"),
             "UpdateAttachment::Offset: a value is not finite"},
            {"anchors-huge", replaced("Anchors INLINE 3 2", "Anchors INLINE 3 4000000000"),
             "UpdateAttachment::Anchors: 3 x 4000000000 anchors: each side must be in"},
            {"anchors-more-than-written", replaced("Anchors INLINE 3 2", "Anchors INLINE 3 3"),
             "UpdateAttachment::Anchors: anchor 6: '}' is not a vertex index"},
            {"anchor-zero-sum", replaced("10 11 20 0.1", "10 11 20 0 0 0 0.1"),
             "barycentric coordinates sum to zero"},
        });
}
