// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// DeformationGrid's interpolation (docs/DESIGN.md section 3a) at the node level: the edit
// protocol (revision, bound, linearity), the matrix path of affine cubic grids, deform() and the
// bound of cubic content, refused values.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/math/Deformations>

#include "NodeTestUtil.h"

#include <osg/Geode>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include <gtest/gtest.h>

using namespace nodetest;
using osgTrilinear::DeformationGrid;
namespace m = osgTrilinear::math;

namespace
{

// A spike in a 4x2x2 grid over the unit cube: Catmull-Rom overshoots it (negative weights).
osg::ref_ptr<DeformationGrid> spikedGrid()
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setResolution(4, 2, 2);
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            g->setControlPoint(2, j, k, g->getControlPoint(2, j, k) + osg::Vec3d(0.0, 0.0, 0.6));
    return g;
}

// The unit square at height z as n x n quads of triangles (something a ray can hit).
osg::ref_ptr<osg::Geometry> triangleSheet(double z, unsigned int n)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::DrawElementsUInt> tris = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (unsigned int j = 0; j <= n; ++j)
        for (unsigned int i = 0; i <= n; ++i)
            v->push_back(osg::Vec3(float(i) / n, float(j) / n, float(z)));
    for (unsigned int j = 0; j < n; ++j)
        for (unsigned int i = 0; i < n; ++i)
        {
            const unsigned int a = i + (n + 1) * j, b = a + 1, c = a + n + 1, d = c + 1;
            for (unsigned int index : {a, b, d, a, d, c})
                tris->push_back(index);
        }
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setVertexArray(v.get());
    g->addPrimitiveSet(tris.get());
    return g;
}

} // namespace

TEST(CubicNodeTest, SetInterpolationIsAnEditThatDirtiesTheBound)
{
    osg::ref_ptr<DeformationGrid> g = spikedGrid();
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(makeBlock(osg::BoundingBoxd(0.02, 0.02, 0.02, 0.98, 0.98, 0.98), 24).get());
    const std::vector<osg::Vec3d> verts = verticesOf(*geode->getDrawable(0)->asGeometry());
    g->addChild(geode.get());
    EXPECT_EQ(g->getInterpolation(), DeformationGrid::TRILINEAR);
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE, DeformationGrid::TRILINEAR})
    {
        const unsigned int revision = g->getRevision();
        const osg::BoundingSphere before = g->getBound();
        g->setInterpolation(kind);
        EXPECT_EQ(g->getInterpolation(), kind);
        EXPECT_GT(g->getRevision(), revision);
        const osg::BoundingSphere now = g->getBound();
        EXPECT_FALSE(now.center() == before.center() && now.radius() == before.radius());
        for (const osg::Vec3d& v : verts)
        {
            ASSERT_TRUE(sphereContains(now, g->deform(v)));
            const m::Vec3 exact = g->getGrid().evaluate(m::Vec3(v.x(), v.y(), v.z()));
            EXPECT_EQ(g->deform(v), osg::Vec3d(exact.x, exact.y, exact.z));
        }
        // Setting the same value again is no edit.
        const unsigned int same = g->getRevision();
        g->setInterpolation(kind);
        EXPECT_EQ(g->getRevision(), same);
    }
    // Catmull-Rom really goes past the spike's control points (the bound had to follow).
    g->setInterpolation(DeformationGrid::CATMULL_ROM);
    EXPECT_LT(g->deform(osg::Vec3d(0.125, 0.5, 0.5)).z(), 0.5 - 1e-2);
}

TEST(CubicNodeTest, AffineCubicGridsTakeTheMatrixPath)
{
    Rng rng(1210);
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
    {
        osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
        g->setResolution(3, 4, 2);
        g->setInterpolation(kind);
        const osg::Matrixd a = randomAffine(rng);
        std::vector<osg::Vec3d> pts = g->getControlPoints();
        for (osg::Vec3d& p : pts)
            p = p * a;
        g->setControlPoints(pts);
        EXPECT_TRUE(g->isLinear());
        EXPECT_LT(maxDiff(g->getLinearMatrix(), a), 1e-9);
        // deform() is the same affine map (linear precision of both cubic bases).
        for (int n = 0; n < 20; ++n)
        {
            const osg::Vec3d q = rng.vec(-0.5, 1.5);
            EXPECT_LT((g->deform(q) - q * a).length(), 1e-10);
        }
        g->setControlPoint(1, 1, 1, g->getControlPoint(1, 1, 1) + osg::Vec3d(0.2, 0.0, 0.0));
        EXPECT_FALSE(g->isLinear());
    }
}

TEST(CubicNodeTest, UnknownInterpolationIsRefused)
{
    osg::ref_ptr<DeformationGrid> g = spikedGrid();
    g->setInterpolation(DeformationGrid::CUBIC_BSPLINE);
    const unsigned int revision = g->getRevision();
    g->setInterpolation(DeformationGrid::Interpolation(7));
    g->setInterpolation(DeformationGrid::Interpolation(-1));
    EXPECT_EQ(g->getInterpolation(), DeformationGrid::CUBIC_BSPLINE);
    EXPECT_EQ(g->getRevision(), revision);
}

TEST(CubicNodeTest, CopyKeepsTheInterpolation)
{
    osg::ref_ptr<DeformationGrid> g = spikedGrid();
    g->setInterpolation(DeformationGrid::CATMULL_ROM);
    osg::ref_ptr<DeformationGrid> copy = new DeformationGrid(*g);
    EXPECT_EQ(copy->getInterpolation(), DeformationGrid::CATMULL_ROM);
    EXPECT_EQ(copy->deform(osg::Vec3d(0.3, 0.5, 0.5)), g->deform(osg::Vec3d(0.3, 0.5, 0.5)));
}

TEST(CubicNodeTest, PickingHitsTheCubicSurface)
{
    // A sheet at z = 0.5 under the spiked grid: the spike lifts z by 0.6 times the interpolation's
    // profile in x. A vertical ray at x = 0.125 hits where the CPU's cubic evaluation puts the
    // sheet: below 0.5 for Catmull-Rom (its overshoot), at 0.5 for trilinear.
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::TRILINEAR, DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
    {
        osg::ref_ptr<DeformationGrid> g = spikedGrid();
        g->setInterpolation(kind);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(triangleSheet(0.5, 64).get());
        g->addChild(geode.get());
        const osg::Vec3d q(0.125, 0.4, 0.5);
        const osg::Vec3d expected = g->deform(q);
        osg::ref_ptr<osgUtil::LineSegmentIntersector> picker =
            new osgUtil::LineSegmentIntersector(osg::Vec3d(expected.x(), expected.y(), 5.0),
                                                osg::Vec3d(expected.x(), expected.y(), -5.0));
        osgUtil::IntersectionVisitor iv(picker.get());
        g->accept(iv);
        ASSERT_TRUE(picker->containsIntersections());
        const osg::Vec3d hit = picker->getFirstIntersection().getWorldIntersectPoint();
        // The bake is piecewise linear between the 64x64 sheet's vertices.
        EXPECT_NEAR(hit.z(), expected.z(), 2e-3);
        if (kind == DeformationGrid::CATMULL_ROM)
            EXPECT_LT(hit.z(), 0.5 - 1e-2);
        if (kind == DeformationGrid::TRILINEAR)
            EXPECT_NEAR(hit.z(), 0.5, 1e-6);
    }
}
