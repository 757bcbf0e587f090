// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Inverse>

#include "MathTestUtil.h"

#include <gtest/gtest.h>

#include <limits>

using namespace osgTrilinear::math;
using testutil::Inf;
using testutil::NaN;
using testutil::Pi;
using testutil::Rng;

namespace
{

struct Case
{
    const char* name;
    Grid grid;
};

// Fold-free grids: a twist, a taper, a bend and a randomly perturbed lattice.
std::vector<Case> foldFreeGrids()
{
    std::vector<Case> cases;
    const Box box(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0));
    Grid g;
    EXPECT_TRUE(Grid::sample(IVec3(5, 5, 6), box, twist(box, Axis::Z, Pi / 3), g).ok());
    cases.push_back({"twist", g});
    EXPECT_TRUE(Grid::sample(IVec3(3, 4, 5), box, taper(box, Axis::Z, 0.5), g).ok());
    cases.push_back({"taper", g});
    const Box slab(Vec3(0.0, -0.25, -0.5), Vec3(4.0, 0.25, 0.5));
    EXPECT_TRUE(Grid::sample(IVec3(8, 2, 2), slab, bend(slab, Axis::X, Pi / 2), g).ok());
    cases.push_back({"bend", g});
    Rng rng(51);
    cases.push_back(
        {"perturbed",
         testutil::perturbedGrid(rng, IVec3(4, 3, 5), Box(Vec3(1.0), Vec3(3.0, 4.0, 2.0)), 0.15)});
    for (const Case& c : cases)
        EXPECT_TRUE(c.grid.foldedCells().empty()) << c.name;
    return cases;
}

} // namespace

TEST(InverseTest, InverseOfForwardIsTheIdentityInsideTheDomain)
{
    Rng rng(52);
    for (const Case& c : foldFreeGrids())
    {
        const Box& domain = c.grid.domain();
        for (int n = 0; n < 200; ++n)
        {
            const Vec3 x = rng.inBox(domain);
            const Vec3 p = c.grid.evaluate(x);
            const InverseResult r = inverse(c.grid, p);
            ASSERT_TRUE(r.converged()) << c.name << " point " << n;
            EXPECT_EQ(r.status, InverseStatus::Converged);
            EXPECT_NEAR(glm::length(r.local - x), 0.0, 1e-8 * domain.diagonal()) << c.name;
            EXPECT_NEAR(glm::length(c.grid.evaluate(r.local) - p), 0.0, 1e-9 * c.grid.size());
            EXPECT_LE(r.residual, InverseOptions().relativeTolerance * c.grid.size());
            EXPECT_GE(r.iterations, 0);
            EXPECT_LE(r.iterations, InverseOptions().maxIterations);
            IVec3 cell;
            Vec3 t;
            c.grid.locate(domain.toUnit(x), cell, t);
            if (glm::all(glm::greaterThan(t, Vec3(1e-6))) &&
                glm::all(glm::lessThan(t, Vec3(1.0 - 1e-6))))
            {
                EXPECT_EQ(r.cell, cell) << c.name;
            }
        }
    }
}

TEST(InverseTest, InverseOfForwardIsTheIdentityOutsideTheDomainByExtrapolation)
{
    Rng rng(53);
    for (const Case& c : foldFreeGrids())
    {
        const Box& domain = c.grid.domain();
        for (int n = 0; n < 200; ++n)
        {
            const Vec3 x = testutil::outside(rng, domain, 0.1);
            const Vec3 p = c.grid.evaluate(x);
            const InverseResult r = inverse(c.grid, p);
            ASSERT_TRUE(r.converged()) << c.name << " point " << n;
            EXPECT_NEAR(glm::length(r.local - x), 0.0, 1e-8 * domain.diagonal())
                << c.name << " point " << n;
        }
    }
}

TEST(InverseTest, IdentityGridInvertsFarPointsByExtrapolation)
{
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(3, 2, 4), Box(Vec3(-1.0), Vec3(1.0)), g).ok());
    for (const Vec3& p : {Vec3(50.0, -30.0, 20.0), Vec3(-1e3, 0.0, 0.0), Vec3(0.0, 1.5, 0.0)})
    {
        const InverseResult r = inverse(g, p);
        ASSERT_TRUE(r.converged());
        EXPECT_NEAR(glm::length(r.local - p), 0.0, 1e-9 * glm::length(p));
    }
}

TEST(InverseTest, PointsOutsideTheImageAreOutOfReachWithoutExtrapolation)
{
    InverseOptions noExtrapolation;
    noExtrapolation.allowExtrapolation = false;
    Grid id;
    ASSERT_TRUE(Grid::create(IVec3(2), Box(), id).ok());
    // Just outside, far outside: no cell reaches them.
    for (const Vec3& p : {Vec3(1.5, 0.5, 0.5), Vec3(0.5, -0.01, 0.5), Vec3(1e6, 0.0, 0.0)})
    {
        const InverseResult r = inverse(id, p, noExtrapolation);
        EXPECT_FALSE(r.converged());
        EXPECT_EQ(r.status, InverseStatus::OutOfReach);
    }
    // Inside still works.
    EXPECT_TRUE(inverse(id, Vec3(0.3, 0.6, 0.9), noExtrapolation).converged());

    // A curved grid: points outside the image of the domain are refused, points inside found.
    Rng rng(54);
    for (const Case& c : foldFreeGrids())
    {
        for (int n = 0; n < 50; ++n)
        {
            const Vec3 x = testutil::outside(rng, c.grid.domain(), 0.1);
            const InverseResult r = inverse(c.grid, c.grid.evaluate(x), noExtrapolation);
            EXPECT_FALSE(r.converged()) << c.name << " point " << n;
            const Vec3 y = rng.inBox(c.grid.domain());
            EXPECT_TRUE(inverse(c.grid, c.grid.evaluate(y), noExtrapolation).converged()) << c.name;
        }
        const InverseResult far = inverse(c.grid, Vec3(1e7, -1e7, 1e7), noExtrapolation);
        EXPECT_EQ(far.status, InverseStatus::OutOfReach) << c.name;
    }
}

TEST(InverseTest, NonFiniteInputIsOutOfReach)
{
    const std::vector<Case> cases = foldFreeGrids();
    for (const Vec3& p :
         {Vec3(NaN, 0.0, 0.0), Vec3(0.0, Inf, 0.0), Vec3(0.0, 0.0, -Inf), Vec3(NaN)})
    {
        for (bool extrapolate : {true, false})
        {
            InverseOptions options;
            options.allowExtrapolation = extrapolate;
            const InverseResult r = inverse(cases[0].grid, p, options);
            EXPECT_FALSE(r.converged());
            EXPECT_EQ(r.status, InverseStatus::OutOfReach);
        }
    }
}

TEST(InverseTest, NewtonThatRunsOutOfIterationsIsNotConverged)
{
    const std::vector<Case> cases = foldFreeGrids();
    const Grid& g = cases[0].grid; // twist: non-linear
    InverseOptions options;
    options.maxIterations = 0;
    Rng rng(55);
    const Vec3 x = rng.inBox(g.domain());
    const InverseResult r = inverse(g, g.evaluate(x), options);
    EXPECT_FALSE(r.converged());
    EXPECT_EQ(r.status, InverseStatus::NotConverged);
    // With iterations it converges.
    options.maxIterations = 40;
    EXPECT_TRUE(inverse(g, g.evaluate(x), options).converged());
}

TEST(InverseTest, ToleranceControlsTheResidual)
{
    const std::vector<Case> cases = foldFreeGrids();
    const Grid& g = cases[3].grid;
    Rng rng(56);
    for (double tol : {1e-4, 1e-8, 1e-12})
    {
        InverseOptions options;
        options.relativeTolerance = tol;
        const Vec3 x = rng.inBox(g.domain());
        const InverseResult r = inverse(g, g.evaluate(x), options);
        ASSERT_TRUE(r.converged());
        EXPECT_LE(r.residual, tol * g.size());
        EXPECT_LE(glm::length(g.evaluate(r.local) - g.evaluate(x)), 2.0 * tol * g.size() + 1e-14);
    }
}

TEST(InverseTest, FoldedGridReturnsAPreimage)
{
    Grid g;
    ASSERT_TRUE(Grid::create(IVec3(3), Box(Vec3(0.0), Vec3(3.0)), g).ok());
    ASSERT_TRUE(g.setPoint(1, 1, 1, Vec3(2.5)).ok());
    ASSERT_FALSE(g.foldedCells().empty());
    Rng rng(57);
    int converged = 0;
    for (int n = 0; n < 50; ++n)
    {
        const Vec3 x = rng.inBox(g.domain());
        const Vec3 p = g.evaluate(x);
        const InverseResult r = inverse(g, p);
        if (r.converged())
        {
            ++converged;
            // Not necessarily x, but a point that the grid maps to p.
            EXPECT_NEAR(glm::length(g.evaluate(r.local) - p), 0.0, 1e-8);
        }
    }
    EXPECT_GT(converged, 40);
}
