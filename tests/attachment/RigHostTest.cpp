// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// RigGeometry hosts: the anchor triangles skinned on the CPU from the bone matrices and weights
// (hardware skinning: no mesh on the CPU) equal OSG's own software skinning over an animation.
#include "AttachmentTestUtil.h"

#include "FigureScene.h"

#include <osgTrilinear/attachment/AnchorPlacement>

#include <osg/MatrixTransform>

#include <cstdio>

using osgTrilinear::Anchor;
using osgTrilinear::AttachmentHost;
using namespace attachtest;

namespace
{

figure::Options small(bool hardware)
{
    figure::Options o;
    o.segments = 12;
    o.rings = 12;
    o.hardware = hardware;
    return o;
}

} // namespace

TEST(RigHostTest, HardwareSkinningAnchorsEqualSoftwareSkinningOverAnAnimation)
{
    // Two identical figures, one skinned by RigTransformSoftware (its vertex array is OSG's
    // result), one by RigTransformHardware (its vertex array stays the bind pose).
    figure::Figure sw = figure::makeFigure(small(false));
    figure::Figure hw = figure::makeFigure(small(true));
    ASSERT_EQ(sw.attachment->getAttachmentHost()->getKind(), AttachmentHost::RIG_SOFTWARE);
    ASSERT_EQ(hw.attachment->getAttachmentHost()->getKind(), AttachmentHost::RIG_HARDWARE);

    osg::ref_ptr<AttachmentHost> hwHost = new AttachmentHost(hw.rig.get());
    std::vector<unsigned int> all(sw.source->getVertexArray()->getNumElements());
    for (unsigned int i = 0; i < all.size(); ++i)
        all[i] = i;
    hwHost->setVertices(all);

    double worstVertex = 0.0, worstAnchor = 0.0, moved = 0.0;
    for (unsigned int frame = 1; frame <= 16; ++frame)
    {
        const double t = 0.25 * frame;
        sw.pose(t);
        hw.pose(t);
        update(sw.root.get(), frame, t);
        update(hw.root.get(), frame, t);
        std::vector<osg::Vec3d> cpu;
        ASSERT_TRUE(hwHost->positions(cpu));
        const auto* skinned = static_cast<const osg::Vec3Array*>(sw.rig->getVertexArray());
        const auto* rest = static_cast<const osg::Vec3Array*>(sw.source->getVertexArray());
        for (unsigned int i = 0; i < all.size(); ++i)
        {
            worstVertex = std::max(worstVertex, (cpu[i] - osg::Vec3d((*skinned)[i])).length());
            moved = std::max(moved, (osg::Vec3d((*skinned)[i]) - osg::Vec3d((*rest)[i])).length());
        }
        const auto& fs = sw.attachment->getFrames();
        const auto& fh = hw.attachment->getFrames();
        ASSERT_EQ(fs.size(), fh.size());
        for (std::size_t n = 0; n < fs.size(); ++n)
        {
            ASSERT_TRUE(fs[n].valid() && fh[n].valid());
            worstAnchor = std::max(worstAnchor, (fs[n].origin - fh[n].origin).length());
            worstAnchor = std::max(worstAnchor, (fs[n].normal - fh[n].normal).length());
        }
    }
    std::printf("rig: max vertex difference hardware (CPU) vs software (OSG) %.3g, anchor "
                "frames %.3g; the animation moves vertices up to %.3g\n",
                worstVertex, worstAnchor, moved);
    EXPECT_GT(moved, 0.5); // the animation really bends the figure
    // OSG skins in float: a few float ulps of the figure's size (4).
    EXPECT_LE(worstVertex, 2e-6);
    EXPECT_LE(worstAnchor, 1e-6);
}

TEST(RigHostTest, StaticPoseCausesNoRebuildAndABoneChangeDoes)
{
    for (bool hardware : {false, true})
    {
        figure::Figure f = figure::makeFigure(small(hardware));
        f.pose(0.5);
        update(f.root.get(), 1, 0.5);
        update(f.root.get(), 2, 0.5);
        const unsigned int rebuilds = f.attachment->getRebuildCount();
        const unsigned int revision = f.attachment->getRevision();
        EXPECT_GE(rebuilds, 1u) << hardware;
        for (unsigned int frame = 3; frame < 20; ++frame)
            update(f.root.get(), frame, 0.5);
        EXPECT_EQ(f.attachment->getRebuildCount(), rebuilds) << hardware;
        EXPECT_EQ(f.attachment->getRevision(), revision) << hardware;
        f.pose(0.9);
        update(f.root.get(), 20, 0.9);
        EXPECT_EQ(f.attachment->getRebuildCount(), rebuilds + 1) << hardware;
    }
}

TEST(RigHostTest, AnchorsFollowTheSkinnedSurfaceInTheSameUpdate)
{
    // The attachment comes after the skeleton: its frames are built from this frame's pose,
    // i.e. from the software rig's vertices of the same update.
    figure::Figure f = figure::makeFigure(small(false));
    double worst = 0.0;
    for (unsigned int frame = 1; frame <= 6; ++frame)
    {
        f.pose(0.4 * frame);
        update(f.root.get(), frame, 0.4 * frame);
        const auto* v = static_cast<const osg::Vec3Array*>(f.rig->getVertexArray());
        for (std::size_t n = 0; n < f.attachment->getAnchors().size(); ++n)
        {
            const osgTrilinear::Anchor& a = *f.attachment->getAnchors()[n];
            const osgTrilinear::AnchorFrame ref = referenceFrame(
                osg::Vec3d((*v)[a.getVertex(0)]), osg::Vec3d((*v)[a.getVertex(1)]),
                osg::Vec3d((*v)[a.getVertex(2)]), a.getPosition(), a.getTangentPoint());
            worst = std::max(worst, (ref.origin - f.attachment->getFrames()[n].origin).length());
        }
    }
    EXPECT_LE(worst, 1e-5);
}

// An editor click: a ray in world space onto the posed, transformed character. The oracle is
// OSG's own software skinning (the RigGeometry's vertex array after the update) and OSG's world
// matrix of the rig.
TEST(RigHostTest, RayHitWorldPlacesOnThePosedMeshWhereTheUserClicks)
{
    figure::Figure sw = figure::makeFigure(small(false));
    osg::ref_ptr<osg::MatrixTransform> placed = new osg::MatrixTransform(
        osg::Matrixd::rotate(0.7, osg::Vec3d(0.3, 0.2, 1.0)) * osg::Matrixd::translate(4, -2, 1));
    placed->addChild(sw.root.get());
    sw.pose(1.7);
    update(placed.get(), 1, 1.7);
    const auto* skinned = static_cast<const osg::Vec3Array*>(sw.rig->getVertexArray());
    const osg::Matrixd world = osg::computeLocalToWorld(sw.rig->getParentalNodePaths().front());
    const std::vector<unsigned int> tris = osgTrilinear::placement::triangles(*sw.rig);
    ASSERT_GT(tris.size(), 3u * 60u);
    for (std::size_t t : {std::size_t(17), std::size_t(60), tris.size() / 3 - 5})
    {
        const osg::Vec3d a = osg::Vec3d((*skinned)[tris[3 * t]]) * world;
        const osg::Vec3d b = osg::Vec3d((*skinned)[tris[3 * t + 1]]) * world;
        const osg::Vec3d c = osg::Vec3d((*skinned)[tris[3 * t + 2]]) * world;
        const osg::Vec3d clicked = a * 0.2 + b * 0.5 + c * 0.3;
        osg::Vec3d n = (b - a) ^ (c - a);
        n.normalize();
        osg::ref_ptr<Anchor> anchor = osgTrilinear::placement::rayHitWorld(
            *sw.rig, clicked + n * 0.01, clicked - n * 0.01, b - a);
        ASSERT_TRUE(anchor) << "triangle " << t;
        // Where the anchor lies on OSG's skinned mesh, in world space.
        osg::Vec3d w = anchor->getBarycentric();
        w /= w.x() + w.y() + w.z();
        osg::Vec3d at;
        for (unsigned int i = 0; i < 3; ++i)
            at += osg::Vec3d((*skinned)[anchor->getVertexIndex(i)]) * w[i];
        EXPECT_LT((at * world - clicked).length(), 1e-5) << "triangle " << t;
    }
    // A ray that misses the character gives no anchor.
    EXPECT_FALSE(osgTrilinear::placement::rayHitWorld(
        *sw.rig, osg::Vec3d(100, 100, 100), osg::Vec3d(101, 100, 100), osg::Vec3d(1, 0, 0)));
}
