// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The scene of examples/osgtrilinear_tiles: the tiles join seamlessly under their deformation
// grids (shared boundary points of neighbouring tiles map to the same world points, checked on
// the CPU), not under linear transforms; both variants render and differ.
#include "TilesScene.h"

#include "support/ImageCompare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

namespace
{

const int Width = 200;
const int Height = 150;

osg::ref_ptr<osg::Image> render(osg::Node* node, const tiles::Layout& layout)
{
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(tiles::renderOptions(layout, Width, Height));
    if (!viewer->valid())
        return nullptr;
    viewer->setSceneData(node);
    return viewer->renderFrame().color;
}

const osg::Vec3Array& tileVertices(const tiles::Scene& scene)
{
    return *static_cast<const osg::Vec3Array*>(
        scene.tile->getDrawable(0)->asGeometry()->getVertexArray());
}

/** Points of the tile's face at coordinate axis = 1: its vertices there, and random points. */
std::vector<osg::Vec3d> facePoints(const tiles::Scene& scene, const tiles::Layout& layout, int axis)
{
    std::vector<osg::Vec3d> points;
    for (const osg::Vec3& v : tileVertices(scene))
        if (std::abs(v[axis] - 1.0f) < 1e-6f)
            points.push_back(osg::Vec3d(v));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int n = 0; n < 50; ++n)
    {
        osg::Vec3d p(unit(rng), unit(rng), unit(rng) * layout.height);
        p[axis] = 1.0;
        points.push_back(p);
    }
    return points;
}

} // namespace

TEST(TilesGLTest, OppositeEdgesOfTheTileMatch)
{
    const tiles::Layout layout;
    const tiles::Scene scene = tiles::createScene(layout);
    const osg::Vec3Array& v = tileVertices(scene);
    for (int axis = 0; axis < 2; ++axis)
    {
        int onEdge = 0;
        for (const osg::Vec3& p : v)
        {
            if (std::abs(p[axis] - 1.0f) > 1e-6f)
                continue;
            ++onEdge;
            osg::Vec3 q = p;
            q[axis] = 0.0f;
            const bool matched = std::any_of(
                v.begin(), v.end(), [&](const osg::Vec3& w) { return (w - q).length() < 1e-5f; });
            EXPECT_TRUE(matched) << "axis " << axis << ": " << p.x() << " " << p.y() << " "
                                 << p.z();
        }
        EXPECT_GT(onEdge, 20) << "axis " << axis; // floor and arch ends
    }
}

TEST(TilesGLTest, NeighbouringTilesJoinSeamlessly)
{
    const tiles::Layout layout;
    const tiles::Scene scene = tiles::createScene(layout);
    ASSERT_EQ(scene.grids.size(), std::size_t(layout.columns * layout.rows));
    ASSERT_EQ(scene.transforms.size(), scene.grids.size());
    const osgTrilinear::math::Function wrap = tiles::torusOf(layout);

    double seam = 0.0, linearGap = 1e30, offTorus = 0.0;
    int pairs = 0;
    for (int axis = 0; axis < 2; ++axis)
    {
        const std::vector<osg::Vec3d> points = facePoints(scene, layout, axis);
        osg::Vec3d step;
        step[axis] = 1.0;
        for (int j = 0; j < layout.rows; ++j)
            for (int i = 0; i < layout.columns; ++i)
            {
                // The neighbour across the face, around the torus where the layout ends.
                const int ni = axis == 0 ? (i + 1) % layout.columns : i;
                const int nj = axis == 1 ? (j + 1) % layout.rows : j;
                const int a = i + layout.columns * j, b = ni + layout.columns * nj;
                EXPECT_FALSE(scene.grids[a]->isLinear());
                double pairGap = 0.0;
                for (const osg::Vec3d& p : points)
                {
                    const osg::Vec3d wa = scene.grids[a]->deform(p);
                    const osg::Vec3d wb = scene.grids[b]->deform(p - step);
                    seam = std::max(seam, (wa - wb).length());
                    pairGap = std::max(pairGap, (p * scene.transforms[a]->getMatrix() -
                                                 (p - step) * scene.transforms[b]->getMatrix())
                                                    .length());
                    const osg::Vec3d o = layout.offset(i, j) + p;
                    const osgTrilinear::math::Vec3 exact = wrap({o.x(), o.y(), o.z()});
                    offTorus =
                        std::max(offTorus, (wa - osg::Vec3d(exact.x, exact.y, exact.z)).length());
                }
                linearGap = std::min(linearGap, pairGap);
                ++pairs;
            }
    }
    std::printf("%d neighbouring pairs: seam %.3g under the grids (off the torus by %.3g), "
                "smallest largest gap %.3g under linear transforms\n",
                pairs, seam, offTorus, linearGap);
    EXPECT_EQ(pairs, 2 * layout.columns * layout.rows);
    EXPECT_LT(seam, 1e-9);
    EXPECT_LT(offTorus, 0.02);
    // Under one linear transform per tile, every pair leaves a visible gap somewhere.
    EXPECT_GT(linearGap, 0.02);
}

TEST(TilesGLTest, BothVariantsRenderAndDiffer)
{
    const tiles::Layout layout;
    const tiles::Scene scene = tiles::createScene(layout);
    const osg::ref_ptr<osg::Image> trilinear = render(scene.trilinear.get(), layout);
    const osg::ref_ptr<osg::Image> linear = render(scene.linear.get(), layout);
    ASSERT_TRUE(trilinear.valid());
    ASSERT_TRUE(linear.valid());
    const osg::Vec4ub background = testsupport::toUByte(tiles::Background);
    EXPECT_GT(testsupport::countNonBackground(*trilinear, background, 8), Width * Height / 4);
    EXPECT_GT(testsupport::countNonBackground(*linear, background, 8), Width * Height / 5);
    const testsupport::ImageDifference diff =
        testsupport::compareImages(*linear, *trilinear, 32, false);
    ASSERT_TRUE(diff.comparable);
    EXPECT_GT(diff.fractionOverThreshold, 0.1) << "mean difference " << diff.meanAbsDifference;
    if (::testing::Test::HasFailure())
    {
        testsupport::writeTestImage(*trilinear, "trilinear");
        testsupport::writeTestImage(*linear, "linear");
    }
}
