// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The grid's setters and factories: what they keep, and bad input refused without change.
#include <osgTrilinear/math/Grid>

#include "GridTestUtil.h"
#include "MathTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <limits>

using namespace osgTrilinear::math;
using namespace gridtest;
using testutil::Inf;
using testutil::NaN;
using testutil::Rng;

TEST(GridTest, SetDomainKeepsPointsAndRejectsBadBoxes)
{
    Rng rng(32);
    Grid g = randomGrid(rng, IVec3(2, 1, 3), Box());
    const std::vector<Vec3> pts = g.points();
    const Box next(Vec3(-2.0), Vec3(5.0));
    ASSERT_TRUE(g.setDomain(next).ok());
    EXPECT_EQ(g.points(), pts);
    EXPECT_EQ(g.domain().max, next.max);
    const Snapshot before(g);
    const Box bad[] = {Box::empty(),
                       Box(Vec3(1.0), Vec3(1.0)),
                       Box(Vec3(0.0), Vec3(1.0, 1.0, 0.0)),
                       Box(Vec3(0.0), Vec3(-1.0, 1.0, 1.0)),
                       Box(Vec3(NaN), Vec3(1.0)),
                       Box(Vec3(0.0), Vec3(1.0, Inf, 1.0)),
                       Box(Vec3(-Inf, 0.0, 0.0), Vec3(1.0))};
    for (const Box& b : bad)
    {
        EXPECT_FALSE(g.setDomain(b).ok());
        EXPECT_TRUE(before.same(g));
    }
}

TEST(GridTest, SetResolutionResetsToTheIdentity)
{
    Rng rng(33);
    const Box domain(Vec3(1, 2, 3), Vec3(2, 4, 6));
    Grid g = randomGrid(rng, IVec3(2, 2, 2), domain);
    ASSERT_TRUE(g.setResolution(IVec3(3, 1, 2)).ok());
    EXPECT_EQ(g.resolution(), IVec3(3, 1, 2));
    EXPECT_EQ(g.pointCount(), 4u * 2u * 3u);
    for (int m = 0; m < 50; ++m)
    {
        const Vec3 q = rng.inBox(testutil::grown(domain, 1.0));
        EXPECT_NEAR(glm::length(g.evaluate(q) - q), 0.0, 1e-12);
    }
    // resetToIdentity after edits.
    ASSERT_TRUE(g.setPoint(1, 1, 1, Vec3(100.0)).ok());
    g.resetToIdentity();
    EXPECT_NEAR(glm::length(g.point(1, 1, 1) - Vec3(1.0 + 1.0 / 3.0, 4.0, 4.5)), 0.0, 1e-14);
}

TEST(GridTest, BadResolutionsAreRejectedWithoutChange)
{
    Rng rng(34);
    const IVec3 bad[] = {
        IVec3(0, 1, 1),
        IVec3(1, 0, 1),
        IVec3(1, 1, 0),
        IVec3(-1, 2, 2),
        IVec3(2, 2, -5),
        IVec3(INT_MIN, 1, 1),
        IVec3(1025, 1, 1), // per-axis cap
        IVec3(1, 1, 1025),
        IVec3(INT_MAX, 1, 1), // overflow attempts
        IVec3(INT_MAX, INT_MAX, INT_MAX),
        IVec3(1, INT_MAX, 1),
        IVec3(1024, 1024, 8),    // 1025 * 1025 * 9 points: over MaxControlPoints
        IVec3(1024, 1024, 1024), // 1025^3 points
        IVec3(161, 161, 161),    // 162^3 = 4251528 > 2^22
    };
    Grid g = randomGrid(rng, IVec3(2, 3, 1), rng.box());
    const Snapshot before(g);
    for (const IVec3& r : bad)
    {
        const Status s = Grid::checkResolution(r);
        EXPECT_FALSE(s.ok()) << r.x << "x" << r.y << "x" << r.z;
        EXPECT_FALSE(s.message().empty());
        EXPECT_FALSE(g.setResolution(r).ok());
        EXPECT_FALSE(Grid::create(r, Box(), g).ok());
        EXPECT_FALSE(Grid::sample(
                         r, Box(), [](const Vec3& q) { return q; }, g)
                         .ok());
        EXPECT_TRUE(before.same(g)) << r.x << "x" << r.y << "x" << r.z;
    }
    // Just within the caps.
    EXPECT_TRUE(Grid::checkResolution(IVec3(1024, 1, 1)).ok());
    EXPECT_TRUE(Grid::checkResolution(IVec3(1, 1024, 1024)).ok()); // 2 * 1025^2 points
    EXPECT_TRUE(Grid::checkResolution(IVec3(160, 160, 160)).ok()); // 161^3 = 4173281 <= 2^22
    EXPECT_EQ(Grid::MaxControlPoints, std::size_t(1) << 22);
}

TEST(GridTest, CreateAndFromCuboidRejectBadDomainsWithoutChange)
{
    Rng rng(35);
    Grid g = randomGrid(rng, IVec3(1, 2, 1), rng.box());
    const Snapshot before(g);
    const Box bad[] = {Box::empty(), Box(Vec3(0.0), Vec3(0.0, 1.0, 1.0)), Box(Vec3(2.0), Vec3(1.0)),
                       Box(Vec3(0.0), Vec3(NaN, 1.0, 1.0))};
    for (const Box& b : bad)
    {
        EXPECT_FALSE(Grid::create(IVec3(2), b, g).ok());
        EXPECT_FALSE(Grid::fromCuboid(Cuboid(), b, g).ok());
        EXPECT_FALSE(Grid::sample(
                         IVec3(2), b, [](const Vec3& q) { return q; }, g)
                         .ok());
        EXPECT_TRUE(before.same(g));
    }
    Cuboid::Corners corners = Cuboid().corners();
    corners[4] = Vec3(0.0, NaN, 1.0);
    EXPECT_FALSE(Grid::fromCuboid(Cuboid(corners), Box(), g).ok());
    EXPECT_TRUE(before.same(g));
}

TEST(GridTest, SampleRejectsNonFiniteValuesAndMissingFunctionsWithoutChange)
{
    Rng rng(36);
    Grid g = randomGrid(rng, IVec3(2, 2, 2), Box());
    const Snapshot before(g);
    const Function nanAtOneNode = [](const Vec3& q)
    {
        return q.x > 0.9 && q.y > 0.9 && q.z > 0.9 ? Vec3(NaN, 0, 0) : q; // the last node only
    };
    const Function infEverywhere = [](const Vec3&) { return Vec3(0.0, Inf, 0.0); };
    const Function overflow = [](const Vec3& q) { return q * 1e308 * 10.0; };
    for (const Function& f : {nanAtOneNode, infEverywhere, overflow, Function()})
    {
        const Status s = Grid::sample(IVec3(3, 2, 2), Box(), f, g);
        EXPECT_FALSE(s.ok());
        EXPECT_FALSE(s.message().empty());
        EXPECT_TRUE(before.same(g));
    }
}

// The range cap: a finite 1.2e308 control point made a Catmull-Rom grid evaluate to NaN at its
// domain's center (the ghost points and the weights overflow), which the serializer fuzzer found
// in a file. Up to MaxCoordinate every kind stays finite, inside and beyond the domain.
TEST(GridTest, CoordinatesAreCappedAtMaxCoordinateAndEveryKindStaysFiniteThere)
{
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(3, 2, 2), Box(Vec3(-MaxCoordinate), Vec3(MaxCoordinate)), g));
    const Snapshot before(g);
    const double over = std::nextafter(MaxCoordinate, Inf);
    EXPECT_FALSE(g.setPoint(1, 1, 1, Vec3(0.0, over, 0.0)).ok());
    EXPECT_FALSE(g.setPoint(1, 1, 1, Vec3(0.0, 0.0, -1.2e308)).ok());
    std::vector<Vec3> pts = g.points();
    pts[3].x = -over;
    EXPECT_FALSE(g.setPoints(pts).ok());
    EXPECT_TRUE(before.same(g));
    EXPECT_FALSE(g.setDomain(Box(Vec3(0.0), Vec3(1.0, 1.0, over))).ok());
    EXPECT_FALSE(Box(Vec3(-1.7e308), Vec3(1.7e308)).checkDomain().ok()); // extent overflows
    EXPECT_FALSE(Grid::sample(
                     IVec3(2), Box(), [](const Vec3& q) { return q * 1e31; }, g)
                     .ok());
    EXPECT_TRUE(before.same(g));

    // The worst finite case left: neighbours alternate between +MaxCoordinate and -MaxCoordinate.
    for (std::size_t n = 0; n < pts.size(); ++n)
        pts[n] = Vec3(n % 2 ? MaxCoordinate : -MaxCoordinate,
                      (n / 2) % 2 ? -MaxCoordinate : MaxCoordinate, n % 3 ? MaxCoordinate : 0.0);
    ASSERT_TRUE(g.setPoints(pts).ok());
    for (Interpolation kind :
         {Interpolation::Trilinear, Interpolation::CatmullRom, Interpolation::CubicBSpline})
    {
        g.setInterpolation(kind);
        for (double u : {-0.5, 0.0, 0.37, 0.5, 1.0, 1.5})
            for (double v : {-0.5, 0.5, 1.5})
            {
                const Vec3 q = g.domain().fromUnit(Vec3(u, v, 1.0 - u));
                EXPECT_TRUE(isFinite(g.evaluate(q))) << int(kind) << " at " << u << ", " << v;
                const Mat3 J = g.jacobian(q);
                EXPECT_TRUE(isFinite(J[0]) && isFinite(J[1]) && isFinite(J[2])) << int(kind);
            }
        EXPECT_TRUE(isFinite(g.bounds().min) && isFinite(g.bounds().max)) << int(kind);
    }
}

TEST(GridTest, SetPointAndSetPointsRejectBadInputWithoutChange)
{
    Rng rng(37);
    Grid g = randomGrid(rng, IVec3(2, 3, 1), rng.box());
    const Snapshot before(g);
    const IVec3 badIndex[] = {IVec3(-1, 0, 0), IVec3(3, 0, 0),       IVec3(0, 4, 0),
                              IVec3(0, 0, 2),  IVec3(INT_MAX, 0, 0), IVec3(0, INT_MIN, 0)};
    for (const IVec3& i : badIndex)
        EXPECT_FALSE(g.setPoint(i.x, i.y, i.z, Vec3(0.0)).ok());
    for (const Vec3& p : {Vec3(NaN, 0, 0), Vec3(0, -Inf, 0), Vec3(0, 0, Inf)})
        EXPECT_FALSE(g.setPoint(1, 1, 1, p).ok());
    EXPECT_TRUE(before.same(g));

    std::vector<Vec3> pts = g.points();
    std::vector<Vec3> fewer(pts.begin(), pts.end() - 1), more = pts;
    more.push_back(Vec3(0.0));
    EXPECT_FALSE(g.setPoints(fewer).ok());
    EXPECT_FALSE(g.setPoints(more).ok());
    EXPECT_FALSE(g.setPoints({}).ok());
    for (std::size_t n : {std::size_t(0), pts.size() / 2, pts.size() - 1})
    {
        std::vector<Vec3> bad = pts;
        for (Vec3& p : bad)
            p += Vec3(1.0); // would change everything if accepted
        bad[n].y = NaN;
        EXPECT_FALSE(g.setPoints(bad).ok());
        bad[n].y = Inf;
        EXPECT_FALSE(g.setPoints(bad).ok());
    }
    EXPECT_TRUE(before.same(g));
}
