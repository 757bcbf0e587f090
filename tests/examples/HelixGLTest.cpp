// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The scene of examples/osgtrilinear_helix, with fewer spheres: every sphere under its own
// non-linear TrilinearTransform below the global bend, placed where the bend puts its centre;
// the bent helix renders and differs from the straight one.
#include "HelixScene.h"

#include "support/ImageCompare.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace
{

const int Width = 200;
const int Height = 150;

osg::ref_ptr<osg::Image> render(osg::Node* node, const helix::Layout& layout)
{
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(helix::renderOptions(layout, Width, Height));
    if (!viewer->valid())
        return nullptr;
    viewer->setSceneData(node);
    return viewer->renderFrame().color;
}

helix::Layout smallLayout()
{
    helix::Layout layout;
    layout.count = 800; // and fewer turns, so that the spheres still touch
    layout.turns = 2.0;
    return layout;
}

} // namespace

TEST(HelixGLTest, EverySphereIsDeformedTwice)
{
    const helix::Layout layout = smallLayout();
    const helix::Scene scene = helix::createScene(layout);
    ASSERT_EQ(scene.spheres.size(), std::size_t(layout.count));
    ASSERT_NE(scene.global, nullptr);
    EXPECT_FALSE(scene.global->isLinear());
    EXPECT_EQ(scene.global->getNumChildren(), unsigned(layout.count));
    EXPECT_EQ(scene.spheres.front()->getNumParents(), 2u); // below the grid and in straight
    const osgTrilinear::math::Function bend = helix::bendOf(layout);
    double off = 0.0;
    for (int i = 0; i < layout.count; ++i)
    {
        const osgTrilinear::TrilinearTransform* sphere = scene.spheres[std::size_t(i)];
        EXPECT_FALSE(sphere->isLinear()) << i;
        // The sphere's centre: its cuboid's image of the unit sphere's centre, close to the
        // helix point (the cuboid is tapered), then bent by the global grid as by the bend.
        const osg::Vec3d local = sphere->deform(osg::Vec3d(0.0, 0.0, 0.0));
        EXPECT_LT((local - layout.centre(i)).length(), layout.sphere) << i;
        const osgTrilinear::math::Vec3 exact = bend({local.x(), local.y(), local.z()});
        off = std::max(
            off, (scene.global->deform(local) - osg::Vec3d(exact.x, exact.y, exact.z)).length());
    }
    EXPECT_LT(off, 0.2 * layout.sphere); // the 8x8x16 grid samples the bend
}

TEST(HelixGLTest, TheBentHelixRendersAndDiffersFromTheStraightOne)
{
    const helix::Layout layout = smallLayout();
    const helix::Scene scene = helix::createScene(layout);
    const osg::ref_ptr<osg::Image> bent = render(scene.root.get(), layout);
    const osg::ref_ptr<osg::Image> straight = render(scene.straight.get(), layout);
    ASSERT_TRUE(bent.valid());
    ASSERT_TRUE(straight.valid());
    const osg::Vec4ub background = testsupport::toUByte(helix::Background);
    const unsigned int pixels = Width * Height;
    EXPECT_GT(testsupport::countNonBackground(*bent, background, 8), pixels / 30);
    EXPECT_GT(testsupport::countNonBackground(*straight, background, 8), pixels / 30);
    const testsupport::ImageDifference diff =
        testsupport::compareImages(*straight, *bent, 32, false);
    ASSERT_TRUE(diff.comparable);
    EXPECT_GT(diff.fractionOverThreshold, 0.05) << "mean difference " << diff.meanAbsDifference;
    if (::testing::Test::HasFailure())
    {
        testsupport::writeTestImage(*bent, "bent");
        testsupport::writeTestImage(*straight, "straight");
    }
}
