// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The scenes of examples/osgtrilinear_figure1: both variants render, differ from each other and
// from the undeformed layout, and only the deformation grid keeps the tubes in contact.
#include "Figure1Scene.h"

#include "support/ImageCompare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace
{

const int Width = 200;
const int Height = 150;

osg::ref_ptr<osg::Image> render(osg::Node* node, const figure1::Layout& layout)
{
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(figure1::renderOptions(layout, Width, Height));
    if (!viewer->valid())
        return nullptr;
    viewer->setSceneData(node);
    return viewer->renderFrame().color;
}

/** The rim vertex of a tube (in its own space) at height z that faces direction (dx, dy). */
osg::Vec3d rimVertex(const osg::Node* tubeTransform, double z, double dx, double dy)
{
    const osg::Group* group = tubeTransform->asGroup();
    const osg::Geometry* tube = group->getChild(0)->asGeometry();
    const osg::Vec3Array* v = dynamic_cast<const osg::Vec3Array*>(tube->getVertexArray());
    osg::Vec3d best;
    double bestScore = -1e30;
    for (const osg::Vec3& p : *v)
    {
        const double score = p.x() * dx + p.y() * dy;
        if (std::abs(p.z() - z) < 1e-6 && score > bestScore)
        {
            bestScore = score;
            best = p;
        }
    }
    return best;
}

/** Gaps between the rim points where neighbouring tubes touch in the flat layout. */
struct Gaps
{
    double flat = 0.0;         ///< largest gap in the flat layout
    double trilinear = 0.0;    ///< largest |deformed gap - flat gap| under the grid
    double linearFoot = 0.0;   ///< mean gap at the feet under the per-tube MatrixTransforms
    double linearTip = 0.0;    ///< mean gap at the tips under the per-tube MatrixTransforms
    double linearTipMin = 1e9; ///< smallest tip gap under the MatrixTransforms
    double offTorus = 0.0;     ///< largest distance of a deformed rim point from the exact wrap
    int pairs = 0;
};

Gaps measureGaps(const figure1::Scene& scene, const figure1::Layout& layout)
{
    Gaps gaps;
    const osgTrilinear::math::Function wrap = figure1::torusOf(layout);
    const int neighbours[2][2] = {{1, 0}, {0, 1}};
    for (int j = 0; j < layout.rows; ++j)
        for (int i = 0; i < layout.columns; ++i)
            for (const auto& d : neighbours)
            {
                if (i + d[0] >= layout.columns || j + d[1] >= layout.rows)
                    continue;
                const int a = i + layout.columns * j, b = a + d[0] + layout.columns * d[1];
                double foot = 0.0, tip = 0.0;
                for (const double z : {0.0, layout.tubeHeight})
                {
                    const osg::Vec3d pa = rimVertex(scene.linearTubes[a], z, d[0], d[1]);
                    const osg::Vec3d pb = rimVertex(scene.linearTubes[b], z, -d[0], -d[1]);
                    const osg::Vec3d fa = pa * scene.flatTubes[a]->getMatrix();
                    const osg::Vec3d fb = pb * scene.flatTubes[b]->getMatrix();
                    const double flat = (fa - fb).length();
                    const double deformed =
                        (scene.grid->deform(fa) - scene.grid->deform(fb)).length();
                    const double linear = (pa * scene.linearTubes[a]->getMatrix() -
                                           pb * scene.linearTubes[b]->getMatrix())
                                              .length();
                    gaps.flat = std::max(gaps.flat, flat);
                    const osgTrilinear::math::Vec3 exact = wrap({fa.x(), fa.y(), fa.z()});
                    gaps.offTorus = std::max(
                        gaps.offTorus,
                        (scene.grid->deform(fa) - osg::Vec3d(exact.x, exact.y, exact.z)).length());
                    gaps.trilinear = std::max(gaps.trilinear, std::abs(deformed - flat));
                    (z == 0.0 ? foot : tip) = linear;
                }
                gaps.linearFoot += foot;
                gaps.linearTip += tip;
                gaps.linearTipMin = std::min(gaps.linearTipMin, tip);
                ++gaps.pairs;
            }
    gaps.linearFoot /= gaps.pairs;
    gaps.linearTip /= gaps.pairs;
    return gaps;
}

} // namespace

TEST(Figure1GLTest, BothVariantsRenderAndDiffer)
{
    const figure1::Layout layout;
    const figure1::Scene scene = figure1::createScene(layout);
    const osg::ref_ptr<osg::Image> linear = render(scene.linear.get(), layout);
    const osg::ref_ptr<osg::Image> trilinear = render(scene.trilinear.get(), layout);
    ASSERT_TRUE(linear.valid());
    ASSERT_TRUE(trilinear.valid());
    // The torus fills about a third of the frame.
    const osg::Vec4ub background = testsupport::toUByte(figure1::Background);
    const unsigned int pixels = Width * Height;
    EXPECT_GT(testsupport::countNonBackground(*linear, background, 8), pixels / 5);
    EXPECT_GT(testsupport::countNonBackground(*trilinear, background, 8), pixels / 5);
    // Both are the torus, centred: their extents agree to a few pixels.
    const testsupport::PixelRect l = testsupport::nonBackgroundBounds(*linear, background, 8);
    const testsupport::PixelRect t = testsupport::nonBackgroundBounds(*trilinear, background, 8);
    EXPECT_NEAR(l.width(), t.width(), Width / 20);
    EXPECT_NEAR(l.height(), t.height(), Height / 20);
    EXPECT_GT(l.width(), Width / 2);

    // Straight tubes sticking out against bent tubes in contact: much of the image differs.
    const testsupport::ImageDifference diff =
        testsupport::compareImages(*linear, *trilinear, 32, false);
    ASSERT_TRUE(diff.comparable);
    EXPECT_GT(diff.fractionOverThreshold, 0.05) << "mean difference " << diff.meanAbsDifference;

    // The deformation has an effect: the same scene with an identity grid is the flat layout.
    scene.grid->resetToIdentity();
    const osg::ref_ptr<osg::Image> flat = render(scene.trilinear.get(), layout);
    ASSERT_TRUE(flat.valid());
    EXPECT_GT(testsupport::compareImages(*flat, *trilinear, 32, false).fractionOverThreshold, 0.05);

    if (::testing::Test::HasFailure())
    {
        testsupport::writeTestImage(*linear, "linear");
        testsupport::writeTestImage(*trilinear, "trilinear");
        testsupport::writeTestImage(*flat, "flat");
    }
}

TEST(Figure1GLTest, OnlyTheGridKeepsTheTubesInContact)
{
    const figure1::Layout layout;
    const figure1::Scene scene = figure1::createScene(layout);
    ASSERT_EQ(scene.linearTubes.size(), std::size_t(layout.columns * layout.rows));
    ASSERT_EQ(scene.flatTubes.size(), scene.linearTubes.size());
    ASSERT_NE(scene.grid, nullptr);
    EXPECT_FALSE(scene.grid->isLinear());

    const Gaps gaps = measureGaps(scene, layout);
    std::printf("flat gap %.3g, trilinear deviation %.3g, linear gap at the feet %.3g, at the "
                "tips %.3g (min %.3g), %d pairs, grid off the torus by %.3g\n",
                gaps.flat, gaps.trilinear, gaps.linearFoot, gaps.linearTip, gaps.linearTipMin,
                gaps.pairs, gaps.offTorus);
    EXPECT_EQ(gaps.pairs, (layout.columns - 1) * layout.rows + layout.columns * (layout.rows - 1));
    // Neighbours touch in the flat layout, and still do under the deformation grid.
    EXPECT_LT(gaps.flat, 1e-6 * layout.spacing);
    EXPECT_LT(gaps.trilinear, 1e-6 * layout.spacing);
    // ... on the torus itself (up to the grid's sampling of it), not merely somewhere.
    EXPECT_LT(gaps.offTorus, 0.02 * layout.spacing);
    // Under one rigid-ish transform per tube they stay close at the feet (where each transform
    // is tangent to the torus) and lose contact towards the tips: every pair's gap opens.
    EXPECT_LT(gaps.linearFoot, 0.05 * layout.spacing);
    EXPECT_GT(gaps.linearTip, 0.15 * layout.spacing);
    EXPECT_GT(gaps.linearTip, 5.0 * gaps.linearFoot);
    EXPECT_GT(gaps.linearTipMin, gaps.linearFoot);
}
