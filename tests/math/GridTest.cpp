// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The grid: identity, indexing, evaluation, sampling, refinement, Jacobians, folds, bounds and
// the affine test. Refused input and its messages are in GridInputTest.cpp.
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

TEST(GridTest, DefaultIsTheIdentityOnTheUnitCube)
{
    const Grid g;
    EXPECT_EQ(g.resolution(), IVec3(1));
    EXPECT_EQ(g.domain().min, Vec3(0.0));
    EXPECT_EQ(g.domain().max, Vec3(1.0));
    ASSERT_EQ(g.pointCount(), 8u);
    for (int i = 0; i < 8; ++i)
        EXPECT_EQ(g.points()[i], Cuboid::unitCorner(i));
}

TEST(GridTest, IdentityGridMapsPointsToThemselvesInsideAndOutside)
{
    Rng rng(21);
    for (int n = 0; n < 10; ++n)
    {
        const IVec3 res(rng.integer(1, 7), rng.integer(1, 7), rng.integer(1, 7));
        const Box domain = rng.box();
        Grid g;
        ASSERT_TRUE(Grid::create(res, domain, g).ok());
        std::vector<Vec3> in, out(200);
        for (int m = 0; m < 100; ++m)
            in.push_back(rng.inBox(domain));
        for (int m = 0; m < 100; ++m)
            in.push_back(testutil::outside(rng, domain, 2.0));
        g.evaluate(in.data(), out.data(), in.size());
        for (std::size_t m = 0; m < in.size(); ++m)
        {
            EXPECT_NEAR(glm::length(g.evaluate(in[m]) - in[m]), 0.0, 1e-12) << m;
            EXPECT_NEAR(glm::length(out[m] - in[m]), 0.0, 1e-12) << m;
        }
    }
}

TEST(GridTest, IndexIsXFastest)
{
    Grid g;
    const IVec3 res(3, 4, 2);
    ASSERT_TRUE(Grid::create(res, Box(Vec3(-1, 0, 2), Vec3(2, 8, 3)), g).ok());
    ASSERT_EQ(g.pointCount(), std::size_t(4 * 5 * 3));
    std::vector<bool> seen(g.pointCount(), false);
    for (int k = 0; k <= res.z; ++k)
        for (int j = 0; j <= res.y; ++j)
            for (int i = 0; i <= res.x; ++i)
            {
                const std::size_t expected = std::size_t(i + 4 * (j + 5 * k));
                EXPECT_EQ(g.index(i, j, k), expected);
                seen[expected] = true;
                // The identity's node (i,j,k) sits at min + (i/nx, j/ny, k/nz) * size.
                const Vec3 lattice(-1.0 + i * 1.0, 0.0 + j * 2.0, 2.0 + k * 0.5);
                EXPECT_NEAR(glm::length(g.points()[expected] - lattice), 0.0, 1e-14);
                EXPECT_NEAR(glm::length(g.latticePoint(i, j, k) - lattice), 0.0, 1e-14);
            }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](bool b) { return b; }));
    // setPoint writes where the formula says.
    ASSERT_TRUE(g.setPoint(2, 3, 1, Vec3(42.0)).ok());
    EXPECT_EQ(g.points()[2 + 4 * (3 + 5 * 1)], Vec3(42.0));
    EXPECT_EQ(g.point(2, 3, 1), Vec3(42.0));
    EXPECT_TRUE(g.isValidIndex(3, 4, 2));
    EXPECT_FALSE(g.isValidIndex(4, 0, 0));
    EXPECT_FALSE(g.isValidIndex(0, 5, 0));
    EXPECT_FALSE(g.isValidIndex(0, 0, 3));
    EXPECT_FALSE(g.isValidIndex(-1, 0, 0));
}

TEST(GridTest, OneCellGridEqualsTheCuboid)
{
    Rng rng(22);
    for (int n = 0; n < 20; ++n)
    {
        Cuboid::Corners c;
        for (Vec3& p : c)
            p = rng.vec(-4.0, 4.0);
        const Cuboid cuboid(c);
        const Box domain = rng.box();
        Grid g;
        ASSERT_TRUE(Grid::fromCuboid(cuboid, domain, g).ok());
        EXPECT_EQ(g.resolution(), IVec3(1));
        for (int i = 0; i < 8; ++i)
            EXPECT_EQ(g.points()[i], c[i]) << "point index = corner index";
        for (int m = 0; m < 50; ++m)
        {
            const Vec3 q = m % 2 ? rng.inBox(domain) : testutil::outside(rng, domain, 1.0);
            EXPECT_NEAR(glm::length(g.evaluate(q) - cuboid.evaluate(domain.toUnit(q))), 0.0, 1e-11);
        }
        // The same grid made by setPoints on a 1x1x1 grid.
        Grid h;
        ASSERT_TRUE(Grid::create(IVec3(1), domain, h).ok());
        ASSERT_TRUE(h.setPoints(std::vector<Vec3>(c.begin(), c.end())).ok());
        EXPECT_EQ(h.cell(0, 0, 0).corners(), c);
    }
}

TEST(GridTest, EvaluationFollowsTheDesignRuleInsideAndOutside)
{
    Rng rng(23);
    for (int n = 0; n < 10; ++n)
    {
        const IVec3 res(rng.integer(1, 5), rng.integer(1, 5), rng.integer(1, 5));
        const Box domain = rng.box();
        const Grid g = randomGrid(rng, res, domain);
        std::vector<Vec3> in, out(300);
        for (int m = 0; m < 150; ++m)
            in.push_back(rng.inBox(domain));
        for (int m = 0; m < 150; ++m)
            in.push_back(testutil::outside(rng, domain, 1.5));
        g.evaluate(in.data(), out.data(), in.size());
        for (std::size_t m = 0; m < in.size(); ++m)
        {
            const Vec3 ref = testutil::referenceGrid(g.points(), res, domain, in[m]);
            const double scale = 1.0 + glm::length(ref);
            EXPECT_NEAR(glm::length(g.evaluate(in[m]) - ref), 0.0, 1e-11 * scale) << m;
            EXPECT_NEAR(glm::length(g.evaluateUnit(domain.toUnit(in[m])) - ref), 0.0,
                        1e-11 * scale);
            EXPECT_NEAR(glm::length(out[m] - ref), 0.0, 1e-11 * scale) << m;
        }
        // Cell (i,j,k)'s corner n is lattice node (i + bit0, j + bit1, k + bit2).
        const IVec3 c(res.x - 1, 0, res.z - 1);
        const Cuboid cell = g.cell(c.x, c.y, c.z);
        for (int m = 0; m < 8; ++m)
            EXPECT_EQ(cell.corner(m),
                      g.point(c.x + (m & 1), c.y + ((m >> 1) & 1), c.z + ((m >> 2) & 1)));
    }
}

TEST(GridTest, EvaluationIsContinuousAcrossCellFaces)
{
    Rng rng(24);
    const Box domain(Vec3(0.0), Vec3(4.0, 3.0, 2.0));
    const Grid g = randomGrid(rng, IVec3(4, 3, 2), domain);
    for (int m = 0; m < 50; ++m)
    {
        Vec3 q = rng.inBox(domain);
        q.x = double(rng.integer(1, 3)); // on an inner face x = 1, 2 or 3
        const Vec3 e(1e-9, 0.0, 0.0);
        EXPECT_NEAR(glm::length(g.evaluate(q - e) - g.evaluate(q + e)), 0.0, 1e-7);
    }
}

TEST(GridTest, LocateClampsToBoundaryCellsAndExtrapolates)
{
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(4, 2, 1), Box(), g).ok());
    IVec3 c;
    Vec3 t;
    g.locate(Vec3(0.6, 0.25, 0.5), c, t);
    EXPECT_EQ(c, IVec3(2, 0, 0));
    EXPECT_NEAR(t.x, 0.4, 1e-14);
    EXPECT_NEAR(t.y, 0.5, 1e-14);
    g.locate(Vec3(1.0, 1.0, 1.0), c, t); // the far corner belongs to the last cell
    EXPECT_EQ(c, IVec3(3, 1, 0));
    EXPECT_EQ(t, Vec3(1.0));
    g.locate(Vec3(-0.5, 1.5, 3.0), c, t);
    EXPECT_EQ(c, IVec3(0, 1, 0));
    EXPECT_NEAR(t.x, -2.0, 1e-14);
    EXPECT_NEAR(t.y, 2.0, 1e-14);
    EXPECT_NEAR(t.z, 3.0, 1e-14);
    // Non-finite input lands in a valid cell (no out-of-range access).
    g.locate(Vec3(NaN, Inf, -Inf), c, t);
    EXPECT_TRUE(g.isValidIndex(c.x, c.y, c.z) && c.x < 4 && c.y < 2 && c.z < 1);
    EXPECT_FALSE(isFinite(g.evaluate(Vec3(NaN, 0.5, 0.5))));
}

TEST(GridTest, SampleStoresTheFunctionAtTheLatticeNodes)
{
    const Function f = [](const Vec3& q)
    { return Vec3(q.x * q.x, std::sin(q.y), q.x * q.z + 1.0); };
    const Box domain(Vec3(-1, 0, 1), Vec3(1, 3, 2));
    Grid g;
    ASSERT_TRUE(Grid::sample(IVec3(2, 3, 4), domain, f, g).ok());
    for (int k = 0; k <= 4; ++k)
        for (int j = 0; j <= 3; ++j)
            for (int i = 0; i <= 2; ++i)
            {
                const Vec3 q(-1.0 + i, double(j), 1.0 + 0.25 * k);
                EXPECT_NEAR(glm::length(g.point(i, j, k) - f(q)), 0.0, 1e-14);
            }
}

TEST(GridTest, RefinementChangesNoEvaluatedPoint)
{
    Rng rng(25);
    const IVec3 factorSets[] = {IVec3(1, 1, 1), IVec3(2, 1, 1), IVec3(3, 1, 2), IVec3(4, 4, 4),
                                IVec3(1, 5, 3)};
    for (const IVec3& f : factorSets)
    {
        const IVec3 res(rng.integer(1, 3), rng.integer(1, 3), rng.integer(1, 3));
        const Box domain = rng.box();
        const Grid g = randomGrid(rng, res, domain);
        Grid r;
        ASSERT_TRUE(g.refine(f, r).ok());
        EXPECT_EQ(r.resolution(), res * f);
        EXPECT_EQ(r.domain().min, domain.min);
        EXPECT_EQ(r.domain().max, domain.max);
        // The old nodes are kept.
        for (int k = 0; k <= res.z; ++k)
            for (int j = 0; j <= res.y; ++j)
                for (int i = 0; i <= res.x; ++i)
                    EXPECT_NEAR(glm::length(r.point(i * f.x, j * f.y, k * f.z) - g.point(i, j, k)),
                                0.0, 1e-12);
        for (int m = 0; m < 200; ++m)
        {
            const Vec3 q = m % 2 ? rng.inBox(domain) : testutil::outside(rng, domain, 1.0);
            const Vec3 ref = testutil::referenceGrid(g.points(), res, domain, q);
            EXPECT_NEAR(glm::length(r.evaluate(q) - ref), 0.0, 1e-10 * (1.0 + glm::length(ref)))
                << "factors " << f.x << f.y << f.z << " point " << m;
        }
    }
}

TEST(GridTest, RefineRejectsBadFactorsWithoutChange)
{
    Rng rng(26);
    const Grid g = randomGrid(rng, IVec3(2, 3, 4), Box());
    Grid out = randomGrid(rng, IVec3(1, 2, 1), Box(Vec3(1.0), Vec3(2.0)));
    const Snapshot before(out), self(g);
    const IVec3 bad[] = {IVec3(0, 1, 1),       IVec3(1, -1, 1),          IVec3(1, 1, INT_MIN),
                         IVec3(513, 1, 1),     IVec3(1, 342, 1),         IVec3(INT_MAX, 1, 1),
                         IVec3(1, INT_MAX, 1), IVec3(INT_MAX / 2, 1, 1), IVec3(300, 300, 300)};
    for (const IVec3& f : bad)
    {
        const Status s = g.refine(f, out);
        EXPECT_FALSE(s.ok()) << f.x << "," << f.y << "," << f.z;
        EXPECT_FALSE(s.message().empty());
        EXPECT_TRUE(before.same(out));
        EXPECT_TRUE(self.same(g));
    }
    // At the cap exactly is fine.
    EXPECT_TRUE(g.refine(IVec3(512, 1, 1), out).ok());
    EXPECT_EQ(out.resolution(), IVec3(1024, 3, 4));
}

TEST(GridTest, JacobianIncludesTheDomainScaling)
{
    // The identity of any box has J = I: the unit-cube derivative times 1/extent.
    Grid id;
    ASSERT_TRUE(Grid::create(IVec3(3, 2, 5), Box(Vec3(-1, 2, 0), Vec3(1, 5, 10)), id).ok());
    EXPECT_LT(testutil::maxDiff(id.jacobian(Vec3(0.3, 4.0, 7.7)), Mat3(1.0)), 1e-13);
    EXPECT_LT(testutil::maxDiff(id.jacobian(Vec3(-9.0, 40.0, 70.0)), Mat3(1.0)), 1e-13);

    // A grid sampled from an affine map has J = A everywhere, inside and outside.
    Rng rng(27);
    const Mat4 m = testutil::randomAffine(rng);
    Grid a;
    const Box domain(Vec3(0, 0, 0), Vec3(0.5, 2.0, 8.0));
    ASSERT_TRUE(Grid::sample(
                    IVec3(2, 3, 4), domain, [&](const Vec3& q) { return transformPoint(m, q); }, a)
                    .ok());
    for (int n = 0; n < 20; ++n)
    {
        const Vec3 q = n % 2 ? rng.inBox(domain) : testutil::outside(rng, domain, 1.0);
        EXPECT_LT(testutil::maxDiff(a.jacobian(q), Mat3(m)), 1e-12);
    }
}

TEST(GridTest, JacobianMatchesCentralFiniteDifferences)
{
    Rng rng(28);
    for (int n = 0; n < 10; ++n)
    {
        const IVec3 res(rng.integer(1, 4), rng.integer(1, 4), rng.integer(1, 4));
        const Box domain = rng.box();
        const Grid g = randomGrid(rng, res, domain);
        const Vec3 h = domain.size() / Vec3(res);
        for (int m = 0; m < 40; ++m)
        {
            // Keep the stencil within one cell (the map is only piecewise smooth); cells of
            // index -1 and n are outside the domain, on the extrapolated polynomials.
            const IVec3 c(rng.integer(-1, res.x), rng.integer(-1, res.y), rng.integer(-1, res.z));
            const Vec3 q = domain.min + (Vec3(c) + rng.vec(0.2, 0.8)) * h;
            const double step = 1e-5 * std::min({h.x, h.y, h.z});
            const Mat3 fd = testutil::finiteDifferenceJacobian(
                [&](const Vec3& x) { return g.evaluate(x); }, q, step);
            const Mat3 j = g.jacobian(q);
            double scale = 1.0;
            for (int a = 0; a < 3; ++a)
                scale = std::max(scale, glm::length(j[a]));
            EXPECT_LT(testutil::maxDiff(j, fd), 1e-7 * scale) << n << " " << m;
        }
    }
}

TEST(GridTest, DeterminantSignAndFoldedCells)
{
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(3, 3, 3), Box(Vec3(0.0), Vec3(3.0)), g).ok());
    EXPECT_TRUE(g.foldedCells().empty());
    EXPECT_GT(glm::determinant(g.jacobian(Vec3(1.5))), 0.0);

    // A smooth deformation (a gentle twist, sampled) folds nothing either.
    Grid smooth;
    ASSERT_TRUE(Grid::sample(
                    IVec3(4, 4, 4), Box(Vec3(-1.0), Vec3(1.0)),
                    [](const Vec3& q)
                    {
                        const double a = 0.5 * q.z;
                        return Vec3(std::cos(a) * q.x - std::sin(a) * q.y,
                                    std::sin(a) * q.x + std::cos(a) * q.y, q.z);
                    },
                    smooth)
                    .ok());
    EXPECT_TRUE(smooth.foldedCells().empty());

    // Push node (1,1,1) through the opposite corner of cell (1,1,1) (from (1,1,1) to
    // (2.5,2.5,2.5)): that cell's corner Jacobian at node (1,1,1) is -1.5 ones + I, det < 0.
    Grid folded = g;
    ASSERT_TRUE(folded.setPoint(1, 1, 1, Vec3(2.5)).ok());
    const std::vector<IVec3> f = folded.foldedCells();
    EXPECT_NE(std::find(f.begin(), f.end(), IVec3(1, 1, 1)), f.end());
    for (const IVec3& c : f) // only cells touching the moved node can fold
        EXPECT_TRUE(c.x <= 1 && c.y <= 1 && c.z <= 1) << c.x << c.y << c.z;
    EXPECT_LT(folded.cell(1, 1, 1).determinant(Vec3(0.0)), 0.0);

    // A mirrored grid has a negative determinant everywhere: every cell counts as folded.
    Grid mirrored;
    ASSERT_TRUE(
        Grid::sample(
            IVec3(2, 2, 2), Box(), [](const Vec3& q) { return Vec3(-q.x, q.y, q.z); }, mirrored)
            .ok());
    EXPECT_LT(glm::determinant(mirrored.jacobian(Vec3(0.3))), 0.0);
    EXPECT_EQ(mirrored.foldedCells().size(), 8u);

    // A flattened cell (zero determinant) is not positive: folded.
    Grid flat;
    ASSERT_TRUE(Grid::sample(
                    IVec3(1), Box(), [](const Vec3& q) { return Vec3(q.x, q.y, 0.0); }, flat)
                    .ok());
    EXPECT_EQ(flat.foldedCells().size(), 1u);
}

TEST(GridTest, FoldedCellsSeesAFoldAtASingleCorner)
{
    // Only the Jacobian at corner 0 turns negative: p1 pulled back past p0 along x.
    Grid g;
    ASSERT_TRUE(g.setPoint(1, 0, 0, Vec3(-0.2, 0.0, 0.0)).ok());
    const Cuboid c = g.cell(0, 0, 0);
    EXPECT_LT(c.determinant(Vec3(0, 0, 0)), 0.0);
    EXPECT_GT(c.determinant(Vec3(1, 1, 1)), 0.0);
    EXPECT_EQ(g.foldedCells().size(), 1u);
}

TEST(GridTest, BoundsContainTheImageOfTheDomain)
{
    Rng rng(29);
    const Box domain = rng.box();
    const Grid g = randomGrid(rng, IVec3(3, 2, 2), domain);
    const Box b = g.bounds();
    Box expected = Box::empty();
    for (const Vec3& p : g.points())
        expected.expand(p);
    EXPECT_EQ(b.min, expected.min);
    EXPECT_EQ(b.max, expected.max);
    const Vec3 e = b.size();
    EXPECT_EQ(g.size(), std::max({e.x, e.y, e.z}));
    for (int m = 0; m < 500; ++m)
        EXPECT_TRUE(b.contains(g.evaluate(rng.inBox(domain)), 1e-12));

    Grid id;
    ASSERT_TRUE(Grid::create(IVec3(2, 5, 3), domain, id).ok());
    EXPECT_NEAR(glm::length(id.bounds().min - domain.min), 0.0, 1e-14);
    EXPECT_NEAR(glm::length(id.bounds().max - domain.max), 0.0, 1e-13);
}

TEST(GridTest, AffineGridsAreDetectedAndTheirMatrixReproducesTheMap)
{
    Rng rng(30);
    for (int n = 0; n < 20; ++n)
    {
        const Mat4 m = testutil::randomAffine(rng);
        const Box domain = rng.box();
        Grid g;
        ASSERT_TRUE(Grid::sample(
                        IVec3(rng.integer(1, 4), rng.integer(1, 4), rng.integer(1, 4)), domain,
                        [&](const Vec3& q) { return transformPoint(m, q); }, g)
                        .ok());
        Mat4 found(0.0);
        ASSERT_TRUE(g.isAffine(Cuboid::DefaultLinearTolerance, &found));
        for (int t = 0; t < 20; ++t)
        {
            const Vec3 q = rng.inBox(testutil::grown(domain, 1.0));
            EXPECT_NEAR(glm::length(transformPoint(found, q) - transformPoint(m, q)), 0.0, 1e-10);
        }
        // One node moved by 1e-4 of the size breaks it (an interior node when there is one).
        const IVec3 r = g.resolution();
        const IVec3 node(r.x / 2, r.y / 2, r.z / 2);
        ASSERT_TRUE(g.setPoint(node.x, node.y, node.z,
                               g.point(node.x, node.y, node.z) + 1e-4 * g.size() * rng.direction())
                        .ok());
        Mat4 untouched(7.0);
        EXPECT_FALSE(g.isAffine(Cuboid::DefaultLinearTolerance, &untouched));
        EXPECT_EQ(untouched, Mat4(7.0)) << "no matrix for a non-affine grid";
    }
}

TEST(GridTest, TransformAppliesTheMatrixToEveryPoint)
{
    Rng rng(31);
    Grid g = randomGrid(rng, IVec3(2, 2, 3), rng.box());
    const Grid before = g;
    const Mat4 m = testutil::randomAffine(rng);
    g.transform(m);
    for (std::size_t n = 0; n < g.pointCount(); ++n)
        EXPECT_NEAR(glm::length(g.points()[n] - Vec3(m * glm::dvec4(before.points()[n], 1.0))), 0.0,
                    1e-12);
}
