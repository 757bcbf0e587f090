// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Placing anchors: nearest point, ray hit, evenly along a polyline, a texture-coordinate grid.
#include "AttachmentTestUtil.h"

#include <osgTrilinear/attachment/AnchorPlacement>

using osgTrilinear::Anchor;
using osgTrilinear::AnchorFrame;
namespace placement = osgTrilinear::placement;
using namespace attachtest;

namespace
{

AnchorFrame frameOn(const osg::Geometry& g, const Anchor& a)
{
    return a.computeFrame(*static_cast<const osg::Vec3Array*>(g.getVertexArray()));
}

// The plane bent into a ridge z = 0.5 - |x - 2| / 4 (a curved host with exact facets).
osg::ref_ptr<osg::Geometry> ridge()
{
    osg::ref_ptr<osg::Geometry> g = makePlane();
    for (osg::Vec3& p : *static_cast<osg::Vec3Array*>(g->getVertexArray()))
        p.z() = 0.5f - std::fabs(p.x() - 2.0f) / 4.0f;
    return g;
}

} // namespace

TEST(PlacementTest, TrianglesOfThePrimitiveSets)
{
    osg::ref_ptr<osg::Geometry> g = makePlane(4, 2);
    EXPECT_EQ(placement::triangles(*g).size(), 4u * 2u * 2u * 3u);
}

TEST(PlacementTest, NearestPointProjectsOntoTheSurface)
{
    osg::ref_ptr<osg::Geometry> g = makePlane();
    osg::ref_ptr<Anchor> a =
        placement::nearestPoint(*g, osg::Vec3d(1.3, 0.7, 2.0), osg::Vec3d(0, 1, 1));
    ASSERT_TRUE(a.valid());
    const AnchorFrame f = frameOn(*g, *a);
    ASSERT_TRUE(f.valid());
    EXPECT_LE((f.origin - osg::Vec3d(1.3, 0.7, 0.0)).length(), 1e-6);
    EXPECT_LE((f.tangent - osg::Vec3d(0, 1, 0)).length(), 1e-9); // (0,1,1) projected
    // Outside the plane: the nearest boundary point.
    a = placement::nearestPoint(*g, osg::Vec3d(5.0, 1.0, 0.0), osg::Vec3d(1, 0, 0));
    ASSERT_TRUE(a.valid());
    EXPECT_LE((frameOn(*g, *a).origin - osg::Vec3d(4.0, 1.0, 0.0)).length(), 1e-6);
}

TEST(PlacementTest, RayHitFindsTheFirstHitAlongTheRay)
{
    osg::ref_ptr<osg::Geometry> g = ridge();
    osg::ref_ptr<Anchor> a = placement::rayHit(*g, osg::Vec3d(1.0, 1.0, 5.0),
                                               osg::Vec3d(1.0, 1.0, -5.0), osg::Vec3d(1, 0, 0));
    ASSERT_TRUE(a.valid());
    const AnchorFrame f = frameOn(*g, *a);
    EXPECT_LE((f.origin - osg::Vec3d(1.0, 1.0, 0.25)).length(), 1e-6);
    // The slope of the ridge at x < 2 is +1/4: normal (-1/4, 0, 1) normalised, tangent up-slope.
    EXPECT_LE((f.normal - osg::Vec3d(-0.25, 0, 1) / std::sqrt(1.0625)).length(), 1e-6);
    EXPECT_LE((f.tangent - osg::Vec3d(1, 0, 0.25) / std::sqrt(1.0625)).length(), 1e-6);
    EXPECT_FALSE(
        placement::rayHit(*g, osg::Vec3d(9, 9, 5), osg::Vec3d(9, 9, -5), osg::Vec3d(1, 0, 0))
            .valid());
}

TEST(PlacementTest, AlongAPolylineAnchorsAreEvenlySpacedOnTheSurface)
{
    // Across the ridge: the surface path from x = 0.5 to 3.5 has length 3 * sqrt(1 + 1/16).
    osg::ref_ptr<osg::Geometry> g = ridge();
    // Drawn on the surface, over the crest (a line above a slope would project along its normal).
    const std::vector<osg::Vec3d> line = {osg::Vec3d(0.5, 1.0, 0.125), osg::Vec3d(2.0, 1.0, 0.5),
                                          osg::Vec3d(3.5, 1.0, 0.125)};
    const unsigned int count = 7;
    std::vector<osg::ref_ptr<Anchor>> anchors = placement::alongPolyline(*g, line, count);
    ASSERT_EQ(anchors.size(), count);
    std::vector<osg::Vec3d> o;
    for (const auto& a : anchors)
    {
        const AnchorFrame f = frameOn(*g, *a);
        ASSERT_TRUE(f.valid());
        EXPECT_GT(f.tangent.x(), 0.9); // along the line
        o.push_back(f.origin);
    }
    EXPECT_LE((o.front() - osg::Vec3d(0.5, 1.0, 0.125)).length(), 1e-3);
    EXPECT_LE((o.back() - osg::Vec3d(3.5, 1.0, 0.125)).length(), 1e-3);
    const double step = 3.0 * std::sqrt(1.0625) / (count - 1);
    double worst = 0.0;
    for (unsigned int i = 1; i < count; ++i)
    {
        // Surface distance between neighbours (the ridge's crest at x = 2 is between 3 and 4).
        const double a = o[i - 1].x(), b = o[i].x();
        const double flat = (a < 2.0 && b > 2.0) ? (2.0 - a) + (b - 2.0) : b - a;
        worst = std::max(worst, std::fabs(flat * std::sqrt(1.0625) - step));
    }
    EXPECT_LE(worst, 0.01 * step);
}

TEST(PlacementTest, TexCoordGridCoversTheRectangle)
{
    osg::ref_ptr<osg::Geometry> g = ridge();
    std::vector<osg::ref_ptr<Anchor>> anchors =
        placement::texCoordGrid(*g, osg::Vec2d(0.1, 0.2), osg::Vec2d(0.4, 0.8), 4, 3);
    ASSERT_EQ(anchors.size(), 12u);
    for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int i = 0; i < 4; ++i)
        {
            const AnchorFrame f = frameOn(*g, *anchors[i + 4 * j]);
            const double x = 4.0 * (0.1 + 0.1 * i), y = 2.0 * (0.2 + 0.3 * j);
            EXPECT_LE((f.origin - osg::Vec3d(x, y, 0.5 - std::fabs(x - 2.0) / 4.0)).length(), 1e-5);
            EXPECT_GT(f.tangent.x(), 0.9); // +u is +x
        }
    // Outside the texture space: nothing.
    EXPECT_TRUE(
        placement::texCoordGrid(*g, osg::Vec2d(0.5, 0.5), osg::Vec2d(1.5, 0.6), 2, 1).empty());
}
