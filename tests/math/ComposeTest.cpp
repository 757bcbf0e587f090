// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/math/Compose>
#include <osgTrilinear/math/Deformations>

#include "MathTestUtil.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>

using namespace osgTrilinear::math;
using testutil::Inf;
using testutil::NaN;
using testutil::Pi;
using testutil::Rng;

namespace
{

// max |C(q) - G(L(q))| at random points of L's domain: our own measurement, independent of
// compositionError() (which looks at cell centres only).
double measuredError(const Grid& g, const Grid& l, const Grid& c, int count, std::uint64_t seed)
{
    Rng rng(seed);
    double worst = 0.0;
    for (int n = 0; n < count; ++n)
    {
        const Vec3 q = rng.inBox(l.domain());
        worst = std::max(worst, glm::length(c.evaluate(q) - g.evaluate(l.evaluate(q))));
    }
    return worst;
}

// A torus grid G (the paper's Figures 1 and 9) and a mildly non-linear L inside its domain.
const Box TorusBox(Vec3(0.0), Vec3(1.0, 1.0, 0.2));

Grid torusGrid(int res)
{
    Grid g;
    EXPECT_TRUE(
        Grid::sample(IVec3(res, res, 1), TorusBox, torus(TorusBox, 3.0, 1.0, 2 * Pi, 2 * Pi), g)
            .ok());
    return g;
}

Grid curvedLocal()
{
    Grid l;
    EXPECT_TRUE(Grid::sample(
                    IVec3(2, 2, 1), Box(),
                    [](const Vec3& q)
                    {
                        return Vec3(0.1 + 0.4 * q.x + 0.05 * q.y * q.y,
                                    0.2 + 0.5 * q.y + 0.03 * q.x * q.z, 0.05 + 0.1 * q.z);
                    },
                    l)
                    .ok());
    return l;
}

Grid randomGrid(Rng& rng, const IVec3& res, const Box& domain, const Box& range)
{
    Grid g;
    EXPECT_TRUE(Grid::create(res, domain, g).ok());
    std::vector<Vec3> pts(g.pointCount());
    for (Vec3& p : pts)
        p = rng.inBox(range);
    EXPECT_TRUE(g.setPoints(pts).ok());
    return g;
}

bool sameGrid(const Grid& a, const Grid& b)
{
    return a.resolution() == b.resolution() && a.domain().min == b.domain().min &&
           a.domain().max == b.domain().max && a.points() == b.points();
}

} // namespace

TEST(ComposeTest, MatrixCompositionIsExact)
{
    Rng rng(41);
    for (int n = 0; n < 10; ++n)
    {
        const Box domain = rng.box();
        const Grid l =
            randomGrid(rng, IVec3(rng.integer(1, 4), rng.integer(1, 4), rng.integer(1, 4)), domain,
                       Box(Vec3(-2.0), Vec3(2.0)));
        const Mat4 m = testutil::randomAffine(rng);
        Grid c;
        ASSERT_TRUE(compose(m, l, c).ok());
        EXPECT_EQ(c.resolution(), l.resolution());
        EXPECT_EQ(c.domain().min, l.domain().min);
        EXPECT_EQ(c.domain().max, l.domain().max);
        for (int t = 0; t < 100; ++t)
        {
            const Vec3 q = t % 2 ? rng.inBox(domain) : testutil::outside(rng, domain, 1.0);
            const Vec3 exact = transformPoint(m, l.evaluate(q));
            EXPECT_NEAR(glm::length(c.evaluate(q) - exact), 0.0,
                        1e-11 * (1.0 + glm::length(exact)));
        }
    }
}

TEST(ComposeTest, MatrixCompositionRejectsNonFiniteMatricesWithoutChange)
{
    Rng rng(42);
    const Grid l = randomGrid(rng, IVec3(2), Box(), Box(Vec3(-1.0), Vec3(1.0)));
    Grid out = randomGrid(rng, IVec3(1, 3, 1), Box(), Box(Vec3(-1.0), Vec3(1.0)));
    const Grid before = out;
    for (double bad : {NaN, Inf, -Inf})
    {
        Mat4 m(1.0);
        m[1][2] = bad;
        EXPECT_FALSE(compose(m, l, out).ok());
        m = Mat4(1.0);
        m[3][0] = bad; // translation
        EXPECT_FALSE(compose(m, l, out).ok());
        EXPECT_TRUE(sameGrid(out, before));
    }
    // Finite, but overflowing the points to infinity; then finite points beyond MaxCoordinate.
    const Mat4 huge(Mat3(1e300));
    ASSERT_TRUE(isFinite(huge));
    Grid far;
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(1e10), Vec3(2e10)), far).ok());
    EXPECT_FALSE(compose(huge, far, out).ok());
    EXPECT_TRUE(sameGrid(out, before));
    Grid near;
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(1.0), Vec3(2.0)), near).ok());
    EXPECT_FALSE(compose(huge, near, out).ok()); // 2e300 is finite, but beyond 1e30
    EXPECT_TRUE(sameGrid(out, before));
    const Mat4 large(Mat3(0.4e30));
    EXPECT_TRUE(compose(large, near, out).ok()); // 0.8e30
    EXPECT_FALSE(compose(large, far, out).ok()); // 0.8e40
}

TEST(ComposeTest, AffineGridOrCuboidParentComposesExactly)
{
    Rng rng(43);
    for (int n = 0; n < 6; ++n)
    {
        const Mat4 m = testutil::randomAffine(rng);
        const Box gDomain = rng.box();
        Grid g;
        if (n % 2)
        {
            ASSERT_TRUE(
                Grid::sample(
                    IVec3(3, 2, 4), gDomain, [&](const Vec3& q) { return transformPoint(m, q); }, g)
                    .ok());
        }
        else // an affine cuboid: the parallelepiped of m over the domain
        {
            Cuboid::Corners corners;
            for (int i = 0; i < 8; ++i)
                corners[i] = transformPoint(m, gDomain.fromUnit(Cuboid::unitCorner(i)));
            ASSERT_TRUE(Grid::fromCuboid(Cuboid(corners), gDomain, g).ok());
        }
        // L's image covers G's domain and beyond (G extrapolates there, still affinely).
        const Grid l = randomGrid(rng, IVec3(2, 3, 2), rng.box(), testutil::grown(gDomain, 0.5));
        ComposeResult r;
        ASSERT_TRUE(compose(g, l, ComposeOptions(), r).ok());
        EXPECT_FALSE(r.capped);
        EXPECT_EQ(r.grid.resolution(), l.resolution()) << "an affine parent needs no refinement";
        EXPECT_LT(r.error, 1e-9);
        for (int t = 0; t < 200; ++t)
        {
            const Vec3 q = t % 2 ? rng.inBox(l.domain()) : testutil::outside(rng, l.domain(), 1.0);
            const Vec3 exact = transformPoint(m, l.evaluate(q));
            EXPECT_NEAR(glm::length(r.grid.evaluate(q) - exact), 0.0,
                        1e-10 * (1.0 + glm::length(exact)));
            EXPECT_NEAR(glm::length(r.grid.evaluate(q) - g.evaluate(l.evaluate(q))), 0.0,
                        1e-10 * (1.0 + glm::length(exact)));
        }
    }
}

// Measured (seed 5, 4000 random points): the torus G (128 x 128 x 1) o curved L, refined by
// f = 1, 2, 4, 8, 16 along every axis, gave max errors 6.29e-1, 1.64e-1, 4.61e-2, 1.27e-2,
// 3.52e-3: ratios 3.83, 3.56, 3.64, 3.60 per doubling, order ~1.9. Once C's cells shrink to
// G's own cell size the rate drops towards first order (G is only piecewise trilinear).
TEST(ComposeTest, NonLinearTorusCompositionConvergesAtSecondOrder)
{
    const Grid g = torusGrid(128);
    const Grid l = curvedLocal();
    ASSERT_FALSE(g.isAffine());
    std::vector<double> errors;
    for (int f : {1, 2, 4, 8, 16})
    {
        Grid c;
        ASSERT_TRUE(composeRefined(g, l, IVec3(f), c).ok());
        EXPECT_EQ(c.resolution(), l.resolution() * f);
        errors.push_back(measuredError(g, l, c, 4000, 5));
    }
    for (std::size_t n = 1; n < errors.size(); ++n)
    {
        const double ratio = errors[n - 1] / errors[n];
        EXPECT_GT(ratio, 3.0) << "doubling " << n << ": " << errors[n - 1] << " -> " << errors[n];
        EXPECT_LT(ratio, 4.8) << "doubling " << n;
    }
    const double order = std::log2(errors.front() / errors.back()) / double(errors.size() - 1);
    EXPECT_GT(order, 1.7);
    EXPECT_LT(order, 2.2);
}

// Measured (seed 5, 4000 points): a bend grid (pi over [0,4], 256 x 8 x 1) o an affine L,
// refined along the bent axis by 1..32: ratios 3.67, 3.91, 3.98, 4.02, 3.99 per doubling.
TEST(ComposeTest, NonLinearBendCompositionConvergesAtSecondOrder)
{
    const Box box(Vec3(0.0, -0.25, -0.25), Vec3(4.0, 0.25, 0.25));
    Grid g;
    ASSERT_TRUE(Grid::sample(IVec3(256, 8, 1), box, bend(box, Axis::X, Pi), g).ok());
    Grid l;
    ASSERT_TRUE(Grid::sample(
                    IVec3(1), Box(),
                    [](const Vec3& q)
                    { return Vec3(0.5 + 3.0 * q.x, -0.2 + 0.4 * q.y, -0.2 + 0.4 * q.z); },
                    l)
                    .ok());
    double previous = 0.0;
    for (int f : {1, 2, 4, 8, 16, 32})
    {
        Grid c;
        ASSERT_TRUE(composeRefined(g, l, IVec3(f, 1, 1), c).ok());
        const double e = measuredError(g, l, c, 4000, 5);
        if (f > 1)
        {
            EXPECT_GT(previous / e, 3.3) << "f " << f;
            EXPECT_LT(previous / e, 4.6) << "f " << f;
        }
        previous = e;
    }
    EXPECT_LT(previous, 2e-3); // about 1e-3 at 32 cells
}

TEST(ComposeTest, ComposeMeetsItsToleranceAndStaysWithinTheCap)
{
    const Grid g = torusGrid(32);
    const Grid l = curvedLocal();
    for (double tol : {1e-2, 1e-3})
    {
        ComposeOptions options;
        options.relativeTolerance = tol;
        options.maxResolution = 128;
        ComposeResult r;
        ASSERT_TRUE(compose(g, l, options, r).ok());
        EXPECT_FALSE(r.capped) << tol;
        EXPECT_NEAR(r.tolerance, tol * r.grid.bounds().diagonal(), 1e-15);
        EXPECT_LE(r.error, r.tolerance);
        EXPECT_DOUBLE_EQ(r.error, compositionError(g, l, r.grid));
        // Our own measurement at random points stays near the centre-based one.
        EXPECT_LE(measuredError(g, l, r.grid, 3000, 7), 1.25 * r.tolerance) << tol;
        EXPECT_EQ(r.grid.domain().min, l.domain().min);
        EXPECT_EQ(r.grid.domain().max, l.domain().max);
        const IVec3 res = r.grid.resolution();
        for (int a = 0; a < 3; ++a)
        {
            EXPECT_LE(res[a], options.maxResolution);
            EXPECT_EQ(res[a] % l.resolution()[a], 0) << "C refines L by integer factors";
            // At least as fine as the part of G that L covers.
            EXPECT_GE(res[a], requiredResolution(g, l)[a]);
        }
        // C's control points are G at the nodes of L refined to C's resolution.
        Grid refined;
        ASSERT_TRUE(l.refine(res / l.resolution(), refined).ok());
        for (std::size_t n = 0; n < refined.pointCount(); n += 7)
            EXPECT_NEAR(glm::length(r.grid.points()[n] - g.evaluate(refined.points()[n])), 0.0,
                        1e-12);
    }
}

TEST(ComposeTest, TighterToleranceGivesAFinerGrid)
{
    const Grid g = torusGrid(32);
    const Grid l = curvedLocal();
    ComposeResult loose, tight;
    ComposeOptions options;
    options.maxResolution = 128;
    options.relativeTolerance = 1e-2;
    ASSERT_TRUE(compose(g, l, options, loose).ok());
    options.relativeTolerance = 1e-3;
    ASSERT_TRUE(compose(g, l, options, tight).ok());
    EXPECT_GT(tight.grid.pointCount(), loose.grid.pointCount());
    EXPECT_LT(tight.error, loose.error);
}

TEST(ComposeTest, ComposeReportsTheCapWhenTheToleranceIsOutOfReach)
{
    const Grid g = torusGrid(32);
    const Grid l = curvedLocal();
    ComposeOptions options;
    options.relativeTolerance = 1e-9;
    options.maxResolution = 8;
    ComposeResult r;
    ASSERT_TRUE(compose(g, l, options, r).ok());
    EXPECT_TRUE(r.capped);
    EXPECT_GT(r.error, r.tolerance);
    for (int a = 0; a < 3; ++a)
        EXPECT_LE(r.grid.resolution()[a], 8);
    EXPECT_DOUBLE_EQ(r.error, compositionError(g, l, r.grid));
}

TEST(ComposeTest, ComposeReportsTheCapWhenThePointCountRunsOut)
{
    // L spans 1500 or more of G's cells per axis: the rule asks for 1024^3, which the
    // per-axis cap allows but MaxControlPoints does not. That is the cap reached, no error.
    const Grid g = torusGrid(8);
    Grid l;
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(0.0), Vec3(300.0)), l).ok());
    ASSERT_EQ(requiredResolution(g, l), IVec3(Grid::MaxResolutionPerAxis));
    ComposeOptions options;
    options.relativeTolerance = 1e-7;
    options.maxResolution = Grid::MaxResolutionPerAxis;
    ComposeResult r;
    const Status s = compose(g, l, options, r);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_TRUE(r.capped);
    EXPECT_LE(r.grid.pointCount(), Grid::MaxControlPoints);
    EXPECT_GT(r.error, r.tolerance);
}

TEST(ComposeTest, ComposeKeepsLsOwnResolutionAboveTheCap)
{
    Rng rng(44);
    const Grid g = torusGrid(16);
    const Grid l =
        testutil::perturbedGrid(rng, IVec3(10, 10, 3), Box(Vec3(0.2), Vec3(0.8, 0.8, 0.3)), 0.1);
    ComposeOptions options;
    options.maxResolution = 4;
    ComposeResult r;
    ASSERT_TRUE(compose(g, l, options, r).ok());
    EXPECT_EQ(r.grid.resolution(), l.resolution());
}

TEST(ComposeTest, ComposeRejectsBadOptionsWithoutChange)
{
    const Grid g = torusGrid(8);
    const Grid l = curvedLocal();
    ComposeResult out;
    out.grid = torusGrid(4);
    out.error = 123.0;
    out.tolerance = 456.0;
    out.capped = true;
    const Grid before = out.grid;
    const double badTolerances[] = {0.0, -1e-3, NaN, Inf, -Inf};
    for (double t : badTolerances)
    {
        ComposeOptions options;
        options.relativeTolerance = t;
        const Status s = compose(g, l, options, out);
        EXPECT_FALSE(s.ok()) << t;
        EXPECT_FALSE(s.message().empty());
    }
    for (int m : {0, -1, INT_MIN, Grid::MaxResolutionPerAxis + 1, INT_MAX})
    {
        ComposeOptions options;
        options.maxResolution = m;
        EXPECT_FALSE(compose(g, l, options, out).ok()) << m;
    }
    EXPECT_TRUE(sameGrid(out.grid, before));
    EXPECT_EQ(out.error, 123.0);
    EXPECT_EQ(out.tolerance, 456.0);
    EXPECT_TRUE(out.capped);
}

TEST(ComposeTest, ComposeRefinedRejectsBadFactorsAndNonFiniteResults)
{
    const Grid g = torusGrid(8);
    const Grid l = curvedLocal();
    Grid out = torusGrid(4);
    const Grid before = out;
    for (const IVec3& f :
         {IVec3(0, 1, 1), IVec3(1, -2, 1), IVec3(INT_MAX, 1, 1), IVec3(1, 1, 2000)})
        EXPECT_FALSE(composeRefined(g, l, f, out).ok());
    EXPECT_TRUE(sameGrid(out, before));

    // A non-linear G with huge points, evaluated far outside its domain, leaves the range of
    // math::MaxCoordinate (4e48 here).
    Grid huge;
    ASSERT_TRUE(Grid::sample(
                    IVec3(2), Box(),
                    [](const Vec3& q) { return 1e28 * Vec3(q.x * q.y, q.y * q.z, q.z); }, huge)
                    .ok());
    Grid far;
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(1e10), Vec3(2e10)), far).ok());
    EXPECT_FALSE(composeRefined(huge, far, IVec3(1), out).ok());
    ComposeResult r;
    EXPECT_FALSE(compose(huge, far, ComposeOptions(), r).ok());
    EXPECT_TRUE(sameGrid(out, before));
}

TEST(ComposeTest, RequiredResolutionFollowsTheRule)
{
    // G: 8 x 16 x 4 cells over the unit cube. L: the identity over G's whole domain crosses
    // every cell of G along each axis.
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(8, 16, 4), Box(), g).ok());
    Grid l;
    ASSERT_TRUE(Grid::create(IVec3(1), Box(), l).ok());
    EXPECT_EQ(requiredResolution(g, l), IVec3(8, 16, 4));
    ASSERT_TRUE(Grid::create(IVec3(3, 5, 1), Box(), l).ok()); // L's own cells do not matter
    EXPECT_EQ(requiredResolution(g, l), IVec3(8, 16, 4));

    // L covering half of G along x and a quarter along y: 4 and 4 cells.
    ASSERT_TRUE(Grid::create(IVec3(2, 1, 1), Box(Vec3(0.0), Vec3(0.5, 0.25, 1.0)), l).ok());
    EXPECT_EQ(requiredResolution(g, l), IVec3(4, 4, 4));

    // G's domain scales the cell size: the same G lattice over [0,2]^3 has half the cells
    // per unit.
    Grid g2;
    ASSERT_TRUE(Grid::create(IVec3(8, 16, 4), Box(Vec3(0.0), Vec3(2.0)), g2).ok());
    EXPECT_EQ(requiredResolution(g2, l), IVec3(2, 2, 2));

    // Fractions round up: 0.33 of 10 cells is 3.3 -> 4; exactly 0.3 of 10 is 3.
    Grid g10;
    ASSERT_TRUE(Grid::create(IVec3(10), Box(), g10).ok());
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(0.0), Vec3(0.33, 0.3, 0.01)), l).ok());
    EXPECT_EQ(requiredResolution(g10, l), IVec3(4, 3, 1));

    // A slanted lattice line counts the axis of G it crosses most cells of: an x edge of
    // (0.25, 0.75, 0) through G's 8 x 8 x 4 cells crosses 2 along x and 6 along y -> 6 (not
    // the 8 of a sum, nor the 7 of a rounded-up length).
    Grid g8;
    ASSERT_TRUE(Grid::create(IVec3(8, 8, 4), Box(), g8).ok());
    Grid slanted;
    ASSERT_TRUE(Grid::sample(
                    IVec3(1), Box(),
                    [](const Vec3& q)
                    { return Vec3(0.25 * q.x, 0.75 * q.x + 0.125 * q.y, 0.25 * q.z); },
                    slanted)
                    .ok());
    EXPECT_EQ(requiredResolution(g8, slanted), IVec3(6, 1, 1));

    // The longest line along an axis decides: two x lines of lengths 0.25 and 0.75 -> 6.
    Grid uneven;
    ASSERT_TRUE(Grid::create(IVec3(1), Box(), uneven).ok());
    ASSERT_TRUE(uneven.setPoint(1, 0, 0, Vec3(0.25, 0.0, 0.0)).ok());
    ASSERT_TRUE(uneven.setPoint(1, 1, 0, Vec3(0.25, 1.0, 0.0)).ok());
    ASSERT_TRUE(uneven.setPoint(1, 0, 1, Vec3(0.25, 0.0, 1.0)).ok());
    ASSERT_TRUE(uneven.setPoint(1, 1, 1, Vec3(0.75, 1.0, 1.0)).ok());
    EXPECT_EQ(requiredResolution(g8, uneven).x, 6);

    // Lines summed over L's cells: a zigzag x line of 2 cells, each 0.5 long, reaches back.
    Grid zigzag;
    ASSERT_TRUE(Grid::create(IVec3(2, 1, 1), Box(), zigzag).ok());
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 1; ++j)
            ASSERT_TRUE(zigzag.setPoint(2, j, k, Vec3(0.0, j, k)).ok()); // back to x = 0
    EXPECT_EQ(requiredResolution(g8, zigzag).x, 8);

    // Small L: at least 1. Huge L: at most the per-axis cap.
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(0.5), Vec3(0.51)), l).ok());
    EXPECT_EQ(requiredResolution(g8, l), IVec3(1));
    ASSERT_TRUE(Grid::create(IVec3(1), Box(Vec3(0.0), Vec3(1000.0)), l).ok());
    EXPECT_EQ(requiredResolution(g8, l), IVec3(Grid::MaxResolutionPerAxis));
}

TEST(ComposeTest, CompositionErrorIsTheWorstCellCentreDeviation)
{
    const Grid g = torusGrid(8);
    const Grid l = curvedLocal();
    // An uncomposed L as "C": the error is |L(q) - G(L(q))| at C's (= L's) cell centres.
    double expected = 0.0;
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
        {
            const Vec3 q((i + 0.5) / 2.0, (j + 0.5) / 2.0, 0.5);
            expected = std::max(expected, glm::length(l.evaluate(q) - g.evaluate(l.evaluate(q))));
        }
    EXPECT_NEAR(compositionError(g, l, l), expected, 1e-12);
    EXPECT_GT(expected, 1.0);
    // An exact composition has no error.
    Grid id;
    ASSERT_TRUE(Grid::create(IVec3(3), TorusBox, id).ok());
    EXPECT_LT(compositionError(id, l, l), 1e-14);
}
