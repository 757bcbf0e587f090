// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Cubic grids (docs/DESIGN.md section 3a) against reference formulas written out here: the
// Catmull-Rom and B-spline weights and their derivatives spelled out per tap, the ghost points
// built into an extended array, the 64-point sum evaluated directly.
#include <osgTrilinear/math/Bounds>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Grid>
#include <osgTrilinear/math/Inverse>

#include "MathTestUtil.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace osgTrilinear::math;
using testutil::Rng;

namespace
{

// Weight of tap m (offset m - 1 from the cell's first node) at t, derivative order d (0..2).
double referenceWeight(Interpolation kind, int m, double t, int d)
{
    const double t2 = t * t, t3 = t2 * t;
    if (kind == Interpolation::CatmullRom)
    {
        // 0.5 * [-t + 2t^2 - t^3, 2 - 5t^2 + 3t^3, t + 4t^2 - 3t^3, -t^2 + t^3]
        switch (m * 3 + d)
        {
        case 0:
            return 0.5 * (-t + 2 * t2 - t3);
        case 1:
            return 0.5 * (-1 + 4 * t - 3 * t2);
        case 2:
            return 0.5 * (4 - 6 * t);
        case 3:
            return 0.5 * (2 - 5 * t2 + 3 * t3);
        case 4:
            return 0.5 * (-10 * t + 9 * t2);
        case 5:
            return 0.5 * (-10 + 18 * t);
        case 6:
            return 0.5 * (t + 4 * t2 - 3 * t3);
        case 7:
            return 0.5 * (1 + 8 * t - 9 * t2);
        case 8:
            return 0.5 * (8 - 18 * t);
        case 9:
            return 0.5 * (-t2 + t3);
        case 10:
            return 0.5 * (-2 * t + 3 * t2);
        default:
            return 0.5 * (-2 + 6 * t);
        }
    }
    // (1-t)^3/6, (3t^3 - 6t^2 + 4)/6, (-3t^3 + 3t^2 + 3t + 1)/6, t^3/6
    const double s = 1.0 - t;
    switch (m * 3 + d)
    {
    case 0:
        return s * s * s / 6;
    case 1:
        return -s * s / 2;
    case 2:
        return s;
    case 3:
        return (3 * t3 - 6 * t2 + 4) / 6;
    case 4:
        return (9 * t2 - 12 * t) / 6;
    case 5:
        return (18 * t - 12) / 6;
    case 6:
        return (-3 * t3 + 3 * t2 + 3 * t + 1) / 6;
    case 7:
        return (-9 * t2 + 6 * t + 3) / 6;
    case 8:
        return (-18 * t + 6) / 6;
    case 9:
        return t3 / 6;
    case 10:
        return t2 / 2;
    default:
        return t;
    }
}

// The control points with one ghost layer: (n+3)^3, index i+1 for lattice i in -1..n+1.
struct Extended
{
    IVec3 n;
    std::vector<Vec3> p;
    Vec3& at(int i, int j, int k)
    {
        return p[std::size_t((i + 1) + (n.x + 3) * ((j + 1) + (n.y + 3) * (k + 1)))];
    }
};

Extended extend(const Grid& g)
{
    Extended e{g.resolution(), {}};
    const IVec3 n = e.n;
    e.p.assign(std::size_t((n.x + 3) * (n.y + 3) * (n.z + 3)), Vec3(0.0));
    for (int k = 0; k <= n.z; ++k)
        for (int j = 0; j <= n.y; ++j)
            for (int i = 0; i <= n.x; ++i)
                e.at(i, j, k) = g.point(i, j, k);
    // Ghosts along x on the lattice rows, then along y (ghost columns included), then z.
    for (int k = 0; k <= n.z; ++k)
        for (int j = 0; j <= n.y; ++j)
        {
            e.at(-1, j, k) = 2.0 * e.at(0, j, k) - e.at(1, j, k);
            e.at(n.x + 1, j, k) = 2.0 * e.at(n.x, j, k) - e.at(n.x - 1, j, k);
        }
    for (int k = 0; k <= n.z; ++k)
        for (int i = -1; i <= n.x + 1; ++i)
        {
            e.at(i, -1, k) = 2.0 * e.at(i, 0, k) - e.at(i, 1, k);
            e.at(i, n.y + 1, k) = 2.0 * e.at(i, n.y, k) - e.at(i, n.y - 1, k);
        }
    for (int j = -1; j <= n.y + 1; ++j)
        for (int i = -1; i <= n.x + 1; ++i)
        {
            e.at(i, j, -1) = 2.0 * e.at(i, j, 0) - e.at(i, j, 1);
            e.at(i, j, n.z + 1) = 2.0 * e.at(i, j, n.z) - e.at(i, j, n.z - 1);
        }
    return e;
}

// The derivative of order d = (dx, dy, dz) w.r.t. cell coordinates of cell c at t: 64 terms.
Vec3 referenceCell(Extended& e, Interpolation kind, const IVec3& c, const Vec3& t,
                   const IVec3& d = IVec3(0))
{
    Vec3 r(0.0);
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x)
                r += referenceWeight(kind, x, t.x, d.x) * referenceWeight(kind, y, t.y, d.y) *
                     referenceWeight(kind, z, t.z, d.z) *
                     e.at(c.x - 1 + x, c.y - 1 + y, c.z - 1 + z);
    return r;
}

Vec3 referenceEvaluate(Extended& e, const Grid& g, Interpolation kind, const Vec3& q)
{
    IVec3 c;
    Vec3 t;
    const Vec3 s = g.domain().toUnit(q) * Vec3(g.resolution());
    for (int a = 0; a < 3; ++a)
    {
        c[a] = std::clamp(int(std::floor(s[a])), 0, g.resolution()[a] - 1);
        t[a] = s[a] - c[a];
    }
    return referenceCell(e, kind, c, t);
}

Grid randomCubic(Rng& rng, const IVec3& res, Interpolation kind, double amount = 0.3)
{
    Grid g = testutil::perturbedGrid(rng, res, rng.box(), amount);
    g.setInterpolation(kind);
    return g;
}

const Interpolation Cubics[2] = {Interpolation::CatmullRom, Interpolation::CubicBSpline};

} // namespace

TEST(CubicGrid, MatchesTheReferenceSumInsideAndBeyondTheDomain)
{
    Rng rng(1201);
    const IVec3 sizes[4] = {IVec3(3, 4, 2), IVec3(1, 1, 1), IVec3(2, 1, 5), IVec3(6, 3, 3)};
    for (Interpolation kind : Cubics)
        for (const IVec3& res : sizes)
        {
            const Grid g = randomCubic(rng, res, kind);
            Extended e = extend(g);
            for (int n = 0; n < 200; ++n)
            {
                const Vec3 q =
                    n < 150 ? rng.inBox(g.domain()) : testutil::outside(rng, g.domain(), 0.3);
                const Vec3 ref = referenceEvaluate(e, g, kind, q);
                EXPECT_LT(glm::length(g.evaluate(q) - ref), 1e-12 * g.size());
                Vec3 batch;
                g.evaluate(&q, &batch, 1);
                EXPECT_LT(glm::length(batch - ref), 1e-12 * g.size());
            }
        }
}

TEST(CubicGrid, IdentityAndAffineReproductionEverywhere)
{
    Rng rng(1202);
    for (Interpolation kind : Cubics)
        for (int trial = 0; trial < 4; ++trial)
        {
            const IVec3 res(rng.integer(1, 5), rng.integer(1, 5), rng.integer(1, 5));
            Grid g;
            ASSERT_TRUE(Grid::create(res, rng.box(), g).ok());
            g.setInterpolation(kind);
            const Mat4 m = testutil::randomAffine(rng);
            Grid a = g;
            a.transform(m);
            for (int n = 0; n < 100; ++n)
            {
                const Vec3 q =
                    n < 70 ? rng.inBox(g.domain()) : testutil::outside(rng, g.domain(), 0.5);
                EXPECT_LT(glm::length(g.evaluate(q) - q), 1e-12 * g.size());
                EXPECT_LT(glm::length(a.evaluate(q) - transformPoint(m, q)), 1e-11 * a.size());
                EXPECT_LT(testutil::maxDiff(a.jacobian(q), Mat3(m)), 1e-10);
            }
            EXPECT_TRUE(a.isAffine());
        }
}

// The jump of the derivatives across random interior cell borders, from the reference formula at
// the border itself (t = 1 in one cell, t = 0 in the next), relative to the Jacobian's size.
TEST(CubicGrid, ContinuityAcrossCellBorders)
{
    Rng rng(1203);
    double worst1[2] = {0.0, 0.0}, worst2 = 0.0;
    for (int kindIndex = 0; kindIndex < 2; ++kindIndex)
    {
        const Interpolation kind = Cubics[kindIndex];
        const Grid g = randomCubic(rng, IVec3(4, 3, 5), kind, 0.4);
        Extended e = extend(g);
        for (int n = 0; n < 300; ++n)
        {
            const int axis = rng.integer(0, 2);
            IVec3 c(rng.integer(0, 3), rng.integer(0, 2), rng.integer(0, 4));
            c[axis] = rng.integer(0, g.resolution()[axis] - 2);
            IVec3 next = c;
            next[axis] += 1;
            Vec3 t = rng.vec(0.0, 1.0), u = t;
            t[axis] = 1.0;
            u[axis] = 0.0;
            const double scale = glm::length(referenceCell(e, kind, c, t, IVec3(1, 0, 0))) +
                                 glm::length(referenceCell(e, kind, c, t, IVec3(0, 1, 0))) +
                                 glm::length(referenceCell(e, kind, c, t, IVec3(0, 0, 1)));
            EXPECT_LT(glm::length(referenceCell(e, kind, c, t) - referenceCell(e, kind, next, u)),
                      1e-13 * g.size());
            for (int a = 0; a < 3; ++a)
            {
                IVec3 d(0);
                d[a] = 1;
                const double j1 = glm::length(referenceCell(e, kind, c, t, d) -
                                              referenceCell(e, kind, next, u, d)) /
                                  scale;
                worst1[kindIndex] = std::max(worst1[kindIndex], j1);
                if (kind != Interpolation::CubicBSpline)
                    continue;
                for (int b = 0; b < 3; ++b)
                {
                    IVec3 d2 = d;
                    d2[b] += 1;
                    const double j2 = glm::length(referenceCell(e, kind, c, t, d2) -
                                                  referenceCell(e, kind, next, u, d2)) /
                                      scale;
                    worst2 = std::max(worst2, j2);
                }
            }
            // The library's Jacobian just either side of the border (1e-9 of a cell apart).
            const Vec3 h = g.domain().size() / Vec3(g.resolution());
            const Vec3 border = g.domain().min + (Vec3(c) + t) * h;
            Vec3 step(0.0);
            step[axis] = 1e-9 * h[axis];
            const Mat3 left = g.jacobian(border - step), right = g.jacobian(border + step);
            EXPECT_LT(testutil::maxDiff(left, right), 1e-6 * (scale / h[axis]));
        }
    }
    std::printf("C1 jump (relative): catmull-rom %.3g, b-spline %.3g; C2 jump b-spline %.3g\n",
                worst1[0], worst1[1], worst2);
    EXPECT_LT(worst1[0], 1e-12);
    EXPECT_LT(worst1[1], 1e-12);
    EXPECT_LT(worst2, 1e-12);
}

TEST(CubicGrid, TrilinearJacobianJumpsWhereTheCubicOnesDoNot)
{
    // The contrast that makes the border check above meaningful: the same grid, trilinear.
    Rng rng(1204);
    Grid g = randomCubic(rng, IVec3(4, 3, 5), Interpolation::Trilinear, 0.4);
    const Vec3 h = g.domain().size() / Vec3(g.resolution());
    const Vec3 border = g.domain().min + Vec3(2.0, 1.3, 2.6) * h;
    const Vec3 step(1e-9 * h.x, 0.0, 0.0);
    EXPECT_GT(testutil::maxDiff(g.jacobian(border - step), g.jacobian(border + step)), 1e-2);
}

TEST(CubicGrid, JacobianMatchesFiniteDifferences)
{
    Rng rng(1205);
    for (Interpolation kind : Cubics)
    {
        const Grid g = randomCubic(rng, IVec3(3, 2, 4), kind);
        Extended e = extend(g);
        auto f = [&](const Vec3& q) { return referenceEvaluate(e, g, kind, q); };
        const Vec3 h = g.domain().size() / Vec3(g.resolution());
        for (int n = 0; n < 100; ++n)
        {
            // Away from borders, so the difference stays inside one cell (or beyond the domain).
            Vec3 cellT = rng.vec(0.1, 0.9);
            const IVec3 c(rng.integer(-1, 3), rng.integer(0, 1), rng.integer(0, 4));
            const Vec3 q = g.domain().min + (Vec3(c) + cellT) * h;
            const Mat3 fd = testutil::finiteDifferenceJacobian(f, q, 1e-5 * h.x);
            EXPECT_LT(testutil::maxDiff(g.jacobian(q), fd), 1e-6 * g.size() / h.x);
        }
    }
}

TEST(CubicGrid, BoundsHoldOnRandomSamples)
{
    Rng rng(1206);
    for (Interpolation kind : Cubics)
        for (int trial = 0; trial < 6; ++trial)
        {
            const Grid g =
                randomCubic(rng, IVec3(rng.integer(1, 4), rng.integer(1, 4), 3), kind, 0.8);
            const Box whole = g.bounds();
            const double tol = 1e-12 * g.size();
            // A local box partly beyond the domain.
            const Box local(rng.inBox(testutil::grown(g.domain(), 0.2)),
                            rng.inBox(testutil::grown(g.domain(), 0.2)));
            Box ordered(glm::min(local.min, local.max), glm::max(local.min, local.max));
            const Box image = imageBounds(g, ordered);
            for (int n = 0; n < 500; ++n)
            {
                EXPECT_TRUE(whole.contains(g.evaluate(rng.inBox(g.domain())), tol));
                EXPECT_TRUE(image.contains(g.evaluate(rng.inBox(ordered)), tol));
            }
        }
}

TEST(CubicGrid, CatmullRomOvershootsItsPointsButNotItsBounds)
{
    // A spike: Catmull-Rom's negative weights carry the curve outside the control points' box,
    // the B-spline stays inside. bounds() holds both.
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(4, 1, 1), Box(), g).ok());
    std::vector<Vec3> pts = g.points();
    for (Vec3& p : pts)
        p.y = 0.0;
    pts[g.index(2, 0, 0)].y = 1.0;
    pts[g.index(2, 1, 0)].y = 1.0;
    pts[g.index(2, 0, 1)].y = 1.0;
    pts[g.index(2, 1, 1)].y = 1.0;
    ASSERT_TRUE(g.setPoints(pts).ok());
    for (Interpolation kind : Cubics)
    {
        g.setInterpolation(kind);
        double lowest = 0.0;
        for (int n = 0; n <= 1000; ++n)
        {
            const Vec3 v = g.evaluate(Vec3(n / 1000.0, 0.5, 0.5));
            lowest = std::min(lowest, v.y);
            EXPECT_GE(v.y, g.bounds().min.y - 1e-12);
        }
        if (kind == Interpolation::CatmullRom)
            EXPECT_LT(lowest, g.pointBounds().min.y - 0.01);
        else
            EXPECT_GE(lowest, g.pointBounds().min.y - 1e-12);
    }
}

TEST(CubicGrid, InverseRoundTrip)
{
    Rng rng(1207);
    for (Interpolation kind : Cubics)
    {
        const Grid g = randomCubic(rng, IVec3(3, 4, 2), kind, 0.15);
        for (int n = 0; n < 60; ++n)
        {
            const Vec3 q = n < 50 ? rng.inBox(g.domain()) : testutil::outside(rng, g.domain(), 0.1);
            const InverseResult r = inverse(g, g.evaluate(q));
            ASSERT_TRUE(r.converged());
            EXPECT_LT(glm::length(g.evaluate(r.local) - g.evaluate(q)), 1e-9 * g.size());
            EXPECT_LT(glm::length(r.local - q), 1e-7 * g.domain().diagonal());
        }
    }
}

TEST(CubicGrid, SampledBSplineInterpolatesTheFunctionAtTheLattice)
{
    Rng rng(1208);
    const Box box(Vec3(-1.0, 0.0, -0.5), Vec3(2.0, 1.5, 0.5));
    const Function f = twist(box, Axis::X, 2.0);
    for (const IVec3& res : {IVec3(5, 3, 2), IVec3(1, 4, 1), IVec3(7, 2, 6)})
    {
        Grid g;
        ASSERT_TRUE(Grid::sample(res, box, f, Interpolation::CubicBSpline, g).ok());
        EXPECT_EQ(g.interpolation(), Interpolation::CubicBSpline);
        Extended e = extend(g);
        for (int k = 0; k <= res.z; ++k)
            for (int j = 0; j <= res.y; ++j)
                for (int i = 0; i <= res.x; ++i)
                {
                    const Vec3 q = g.latticePoint(i, j, k);
                    EXPECT_LT(glm::length(referenceEvaluate(e, g, g.interpolation(), q) - f(q)),
                              1e-12 * g.size());
                }
    }
}

TEST(CubicGrid, RefinementSamplesTheCubicIntoTrilinearCells)
{
    Rng rng(1209);
    const Grid g = randomCubic(rng, IVec3(2, 3, 2), Interpolation::CatmullRom);
    Grid r;
    ASSERT_TRUE(g.refine(IVec3(3, 2, 2), r).ok());
    EXPECT_EQ(r.interpolation(), Interpolation::Trilinear);
    for (int k = 0; k <= 4; ++k)
        for (int j = 0; j <= 6; ++j)
            for (int i = 0; i <= 6; ++i)
                EXPECT_LT(glm::length(r.point(i, j, k) - g.evaluate(r.latticePoint(i, j, k))),
                          1e-12 * g.size());
}

// The accuracy figure: a closed torus sampled at 8x4x1 cells, the largest deviation from
// the analytic torus over the domain for each interpolation.
TEST(CubicGrid, TorusWrapAccuracyAtEightByFourCells)
{
    const Box box(Vec3(0.0), Vec3(1.0, 1.0, 0.2));
    const Function f = torus(box, 2.0, 0.6, 2.0 * testutil::Pi, 2.0 * testutil::Pi);
    const IVec3 res(8, 4, 1);
    double deviation[3], interior[3];
    const Interpolation kinds[3] = {Interpolation::Trilinear, Interpolation::CatmullRom,
                                    Interpolation::CubicBSpline};
    for (int m = 0; m < 3; ++m)
    {
        Grid g;
        ASSERT_TRUE(Grid::sample(res, box, f, kinds[m], g).ok());
        double worst = 0.0, inner = 0.0;
        for (int k = 0; k <= 4; ++k)
            for (int j = 0; j <= 64; ++j)
                for (int i = 0; i <= 128; ++i)
                {
                    const Vec3 q = box.fromUnit(Vec3(i / 128.0, j / 64.0, k / 4.0));
                    const double d = glm::length(g.evaluate(q) - f(q));
                    worst = std::max(worst, d);
                    // Away from the seam (the cells next to the lattice's ends in x and y).
                    if (i >= 16 && i <= 112 && j >= 16 && j <= 48)
                        inner = std::max(inner, d);
                }
        deviation[m] = worst;
        interior[m] = inner;
    }
    std::printf("torus 8x4x1 (R 2, r 0.6..0.8), max deviation over the domain: trilinear %.4g, "
                "catmull-rom %.4g, b-spline fit %.4g; away from the seam cells: %.4g, %.4g, %.4g\n",
                deviation[0], deviation[1], deviation[2], interior[0], interior[1], interior[2]);
    // The ghost rule extrapolates linearly at the seam of the closed torus, which the cubic
    // boundary cells feel most; inside, the cubic fits are several times closer.
    EXPECT_LT(deviation[1], 0.8 * deviation[0]);
    EXPECT_LT(deviation[2], 0.6 * deviation[0]);
    EXPECT_LT(interior[1], 0.5 * interior[0]);
    EXPECT_LT(interior[2], 0.25 * interior[0]);
}
