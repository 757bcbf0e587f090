// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// UpdateAttachment, the driver of a plain DeformationGrid: the grid follows a waving, a skinned
// and a morphed host as an Attachment does (oracle: the anchor frames written out from the host's
// vertices, AttachmentTestUtil.h, and OSG's own software skinning), edits of the grid from
// elsewhere are overwritten at the next refresh, and a driver drives one grid only.
#include "AttachmentTestUtil.h"

#include "FigureScene.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>

#include <osg/Geode>
#include <osgAnimation/MorphGeometry>

using osgTrilinear::Anchor;
using osgTrilinear::AnchorFrame;
using osgTrilinear::Attachment;
using osgTrilinear::DeformationGrid;
using osgTrilinear::LateHostCheck;
using osgTrilinear::UpdateAttachment;
using namespace attachtest;

namespace
{

// The waving plane and a strip of 5 anchors on it (as AttachmentTest's), then a plain grid driven
// by an UpdateAttachment and an Attachment of the same settings, both after the host.
struct DrivenScene
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Geometry> host = makePlane();
    osg::ref_ptr<WaveCallback> wave = new WaveCallback;
    std::vector<osg::ref_ptr<Anchor>> anchors;
    osg::ref_ptr<UpdateAttachment> driver = new UpdateAttachment;
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    osg::ref_ptr<Attachment> attachment = new Attachment;

    DrivenScene()
    {
        host->setUpdateCallback(wave.get());
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(host.get());
        root->addChild(geode.get());
        const unsigned int n = 16;
        for (unsigned int q = 0; q < 5; ++q)
        {
            const unsigned int a = 4 * (n + 1) + 2 + 3 * q;
            anchors.push_back(new Anchor(a, a + 1, a + n + 2, osg::Vec3d(0.5, 0.3, 0.2),
                                         osg::Vec3d(0.2, 0.6, 0.2)));
        }
        driver->setHost(host.get());
        driver->setAnchors(anchors);
        driver->setThickness(0.25);
        driver->setOffset(0.05);
        driver->setWidth(0.5);
        grid->setName("driven");
        grid->setUpdateCallback(driver.get());
        root->addChild(grid.get());
        attachment->setHost(host.get());
        attachment->setAnchors(anchors);
        attachment->setThickness(0.25);
        attachment->setOffset(0.05);
        attachment->setWidth(0.5);
        root->addChild(attachment.get());
    }

    std::vector<osg::Vec3d> expected() const
    {
        return stripPoints(*host, anchors, 0.5, 0.05, 0.25);
    }
};

unsigned int lateHostChecks(const osg::Node& node)
{
    unsigned int count = 0;
    for (const osg::Callback* cb = node.getCullCallback(); cb; cb = cb->getNestedCallback())
        count += dynamic_cast<const LateHostCheck*>(cb) != nullptr;
    return count;
}

} // namespace

TEST(UpdateAttachmentTest, APlainGridFollowsAWavingHostExactlyAsAnAttachmentDoes)
{
    DrivenScene s;
    EXPECT_EQ(s.driver->getLatticeResolution(), osg::Vec3i(4, 1, 1));
    EXPECT_EQ(s.grid->getResolution(), osg::Vec3i(1, 1, 1)); // written at the first refresh
    double worst = 0.0;
    for (unsigned int frame = 1; frame <= 10; ++frame)
    {
        update(s.root.get(), frame, 0.37 * frame);
        ASSERT_EQ(s.grid->getResolution(), osg::Vec3i(4, 1, 1));
        worst = std::max(worst, maxDistance(s.grid->getControlPoints(), s.expected()));
        // The same grid as the Attachment's, bit for bit.
        EXPECT_EQ(s.grid->getControlPoints(), s.attachment->getControlPoints()) << frame;
    }
    EXPECT_LE(worst, 1e-12);
    EXPECT_EQ(s.driver->getRebuildCount(), 10u);
    EXPECT_EQ(s.driver->getGrid(), s.grid.get());
    ASSERT_EQ(s.driver->getFrames().size(), 5u);
    for (const AnchorFrame& f : s.driver->getFrames())
        EXPECT_TRUE(f.valid());
    // The late-host check was added once, and the grid's own callbacks are the driver's.
    EXPECT_EQ(lateHostChecks(*s.grid), 1u);
    EXPECT_EQ(lateHostChecks(*s.attachment), 0u);
    EXPECT_EQ(s.attachment->getUpdateCallback(), nullptr);

    // A static host: no rebuild, no new revision.
    s.wave->frozen = true;
    update(s.root.get(), 11, 5.0);
    const unsigned int revision = s.grid->getRevision(), rebuilds = s.driver->getRebuildCount();
    for (unsigned int frame = 12; frame < 20; ++frame)
        update(s.root.get(), frame, 0.1 * frame);
    EXPECT_EQ(s.grid->getRevision(), revision);
    EXPECT_EQ(s.driver->getRebuildCount(), rebuilds);
}

TEST(UpdateAttachmentTest, APlainGridFollowsASkinnedFigureAndAMorph)
{
    // The example's figure (software skinning): a plain grid with the Attachment's anchors and
    // settings, placed after it. Oracle: frames from OSG's own skinned vertex array.
    figure::Options o;
    o.segments = o.rings = 12;
    figure::Figure f = figure::makeFigure(o);
    osg::ref_ptr<UpdateAttachment> driver = new UpdateAttachment;
    driver->setHost(f.rig.get());
    driver->setAnchors(f.attachment->getAnchors());
    driver->setThickness(f.attachment->getThickness());
    driver->setWidth(f.attachment->getWidth());
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setDomain(f.attachment->getDomain());
    grid->setUpdateCallback(driver.get());
    f.root->addChild(grid.get());
    double worst = 0.0, moved = 0.0;
    osg::Vec3d first;
    for (unsigned int frame = 1; frame <= 6; ++frame)
    {
        f.pose(0.4 * frame);
        update(f.root.get(), frame, 0.4 * frame);
        const auto* v = static_cast<const osg::Vec3Array*>(f.rig->getVertexArray());
        for (std::size_t n = 0; n < driver->getAnchors().size(); ++n)
        {
            const Anchor& a = *driver->getAnchors()[n];
            const AnchorFrame ref = referenceFrame(
                osg::Vec3d((*v)[a.getVertex(0)]), osg::Vec3d((*v)[a.getVertex(1)]),
                osg::Vec3d((*v)[a.getVertex(2)]), a.getPosition(), a.getTangentPoint());
            worst = std::max(worst, (ref.origin - driver->getFrames()[n].origin).length());
            worst = std::max(worst, (ref.normal - driver->getFrames()[n].normal).length());
        }
        EXPECT_EQ(grid->getControlPoints(), f.attachment->getControlPoints()) << frame;
        if (frame == 1)
            first = grid->getControlPoint(1, 0, 1);
        moved = std::max(moved, (grid->getControlPoint(1, 0, 1) - first).length());
    }
    EXPECT_LE(worst, 1e-5);
    EXPECT_GT(moved, 0.05); // the pose moves the grid

    // A morph towards a raised plane (z = x / 4), refreshed by hand after the weight changes.
    osg::ref_ptr<osg::Geometry> plane = makePlane();
    osg::ref_ptr<osgAnimation::MorphGeometry> morph = new osgAnimation::MorphGeometry(*plane);
    osg::ref_ptr<osg::Geometry> target = makePlane();
    for (osg::Vec3& p : *static_cast<osg::Vec3Array*>(target->getVertexArray()))
        p.z() = p.x() / 4.0f;
    morph->addMorphTarget(target.get(), 0.0f);
    osg::ref_ptr<UpdateAttachment> morphDriver = new UpdateAttachment;
    morphDriver->setFollowHostTransforms(false);
    morphDriver->setHost(morph.get());
    const unsigned int base = 4 * 17 + 8;
    morphDriver->setAnchors(
        {new Anchor(base, base + 1, base + 18, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0))});
    morphDriver->setThickness(0.1);
    osg::ref_ptr<DeformationGrid> morphGrid = new DeformationGrid;
    for (float w : {0.0f, 0.5f, 1.0f})
    {
        morph->setWeight(0, w);
        ASSERT_TRUE(morphDriver->refresh(*morphGrid)) << w;
        EXPECT_FALSE(morphDriver->refresh(*morphGrid)) << w;
        const AnchorFrame& fr = morphDriver->getFrames()[0];
        EXPECT_NEAR(fr.origin.z(), w * fr.origin.x() / 4.0, 1e-6);
        const osg::Vec3d normal = osg::Vec3d(-w / 4.0, 0.0, 1.0) / std::sqrt(1.0 + w * w / 16.0);
        EXPECT_LE((fr.normal - normal).length(), 1e-6);
        // The grid's lower layer is on the morphed surface, the upper one 0.1 along its normal.
        const osg::Vec3d below = morphGrid->getControlPoint(0, 0, 0),
                         above = morphGrid->getControlPoint(0, 0, 1);
        EXPECT_LE((above - below - normal * 0.1).length(), 1e-6);
    }
    EXPECT_EQ(lateHostChecks(*morphGrid), 0u); // refresh() alone adds no cull callback
}

TEST(UpdateAttachmentTest, EditsOfTheDrivenGridAreOverwrittenAtTheNextRefresh)
{
    DrivenScene s;
    s.wave->frozen = true;
    update(s.root.get(), 1, 0.0);
    const std::vector<osg::Vec3d> points = s.grid->getControlPoints();
    ASSERT_LE(maxDistance(points, s.expected()), 1e-12);
    s.grid->setControlPoint(2, 1, 0, osg::Vec3d(9, 9, 9));
    update(s.root.get(), 2, 0.0);
    EXPECT_EQ(s.grid->getControlPoints(), points);
    s.grid->setResolution(3, 3, 3);
    update(s.root.get(), 3, 0.0);
    EXPECT_EQ(s.grid->getResolution(), osg::Vec3i(4, 1, 1));
    EXPECT_EQ(s.grid->getControlPoints(), points);
    s.grid->resetToIdentity();
    EXPECT_TRUE(s.driver->refresh(*s.grid));
    EXPECT_EQ(s.grid->getControlPoints(), points);
    // Kept: the domain and the interpolation are the grid's.
    const osg::BoundingBoxd domain(0.0, -1.0, 0.0, 4.0, 1.0, 0.5);
    s.grid->setDomain(domain);
    s.grid->setInterpolation(DeformationGrid::CATMULL_ROM);
    update(s.root.get(), 4, 0.0);
    EXPECT_EQ(s.grid->getDomain(), domain);
    EXPECT_EQ(s.grid->getInterpolation(), DeformationGrid::CATMULL_ROM);
    EXPECT_EQ(s.grid->getControlPoints(), points);
    EXPECT_EQ(s.driver->getRebuildCount(), 5u);
}

TEST(UpdateAttachmentTest, OneDriverDrivesOneGridAndRefusesAnotherWithAWarning)
{
    DrivenScene s;
    s.wave->frozen = true;
    // A shallow copy of the grid shares its update callback, the driver.
    osg::ref_ptr<DeformationGrid> copy =
        static_cast<DeformationGrid*>(s.grid->clone(osg::CopyOp::SHALLOW_COPY));
    copy->setName("copy");
    ASSERT_EQ(copy->getUpdateCallback(), s.driver.get());
    s.root->addChild(copy.get());
    NotifyCapture capture;
    update(s.root.get(), 1, 0.0);
    update(s.root.get(), 2, 0.0);
    EXPECT_LE(maxDistance(s.grid->getControlPoints(), s.expected()), 1e-12);
    EXPECT_EQ(copy->getResolution(), osg::Vec3i(1, 1, 1)); // left as it is
    EXPECT_FALSE(s.driver->refresh(*copy));
    EXPECT_EQ(copy->getResolution(), osg::Vec3i(1, 1, 1));
    const std::string refused = "grid \"copy\" is not the grid \"driven\"";
    EXPECT_NE(capture.text.find(refused), std::string::npos) << capture.text;
    EXPECT_EQ(capture.text.find(refused), capture.text.rfind(refused)); // once
    EXPECT_EQ(lateHostChecks(*copy), 0u); // the refused grid gets no check

    // A deep copy of the callbacks gives the copy a driver of its own.
    osg::ref_ptr<DeformationGrid> own =
        static_cast<DeformationGrid*>(s.grid->clone(osg::CopyOp::DEEP_COPY_CALLBACKS));
    s.root->addChild(own.get());
    update(s.root.get(), 3, 0.0);
    ASSERT_NE(own->getUpdateCallback(), s.driver.get());
    EXPECT_EQ(own->getControlPoints(), s.grid->getControlPoints());
    EXPECT_EQ(lateHostChecks(*own), 1u); // the copied check, taken over

    // Not a grid: warned, nothing driven. Once the grid is gone, the driver takes the next one.
    osg::ref_ptr<osg::Group> group = new osg::Group;
    osg::ref_ptr<UpdateAttachment> driver = new UpdateAttachment(*s.driver);
    group->setUpdateCallback(driver.get());
    update(group.get(), 4, 0.0);
    EXPECT_NE(capture.text.find("which is not an osgTrilinear::DeformationGrid"),
              std::string::npos);
    s.root->removeChild(s.grid.get());
    s.grid = nullptr;
    EXPECT_EQ(s.driver->getGrid(), nullptr);
    EXPECT_TRUE(s.driver->refresh(*copy));
    EXPECT_EQ(copy->getResolution(), osg::Vec3i(4, 1, 1));
    EXPECT_LE(maxDistance(copy->getControlPoints(), s.expected()), 1e-12);
}
