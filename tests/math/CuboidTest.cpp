// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/math/Cuboid>

#include "MathTestUtil.h"

#include <gtest/gtest.h>

#include <limits>

using namespace osgTrilinear::math;
using testutil::Inf;
using testutil::NaN;
using testutil::Rng;

namespace
{

Cuboid randomCuboid(Rng& rng)
{
    Cuboid::Corners c;
    for (int i = 0; i < 8; ++i)
        c[i] = rng.vec(-5.0, 5.0);
    return Cuboid(c);
}

Cuboid affineCuboid(const Mat4& m)
{
    Cuboid::Corners c;
    for (int i = 0; i < 8; ++i)
        c[i] = transformPoint(m, Cuboid::unitCorner(i));
    return Cuboid(c);
}

// The monomials (xyz, yz, xz, xy, z, y, x, 1) of docs/DESIGN.md section 1.
Vec3 polynomial(const Vec3 col[8], const Vec3& u)
{
    const double v[8] = {u.x * u.y * u.z, u.y * u.z, u.x * u.z, u.x * u.y, u.z, u.y, u.x, 1.0};
    Vec3 r(0.0);
    for (int m = 0; m < 8; ++m)
        r += v[m] * col[m];
    return r;
}

} // namespace

TEST(CuboidTest, IdentityMapsUnitCubeToItself)
{
    const Cuboid c;
    Rng rng(1);
    for (int n = 0; n < 50; ++n)
    {
        const Vec3 u = rng.vec(-2.0, 3.0); // inside and outside the unit cube
        EXPECT_NEAR(glm::length(c.evaluate(u) - u), 0.0, 1e-14);
        EXPECT_NEAR(glm::length(c.evaluateDirect(u) - u), 0.0, 1e-14);
    }
    EXPECT_TRUE(c.isLinear());
    EXPECT_DOUBLE_EQ(c.determinant(Vec3(0.3, 0.7, 0.1)), 1.0);
}

TEST(CuboidTest, UnitCornerBitsAreXYZ)
{
    EXPECT_EQ(Cuboid::unitCorner(0), Vec3(0, 0, 0));
    EXPECT_EQ(Cuboid::unitCorner(1), Vec3(1, 0, 0));
    EXPECT_EQ(Cuboid::unitCorner(2), Vec3(0, 1, 0));
    EXPECT_EQ(Cuboid::unitCorner(3), Vec3(1, 1, 0));
    EXPECT_EQ(Cuboid::unitCorner(4), Vec3(0, 0, 1));
    EXPECT_EQ(Cuboid::unitCorner(5), Vec3(1, 0, 1));
    EXPECT_EQ(Cuboid::unitCorner(6), Vec3(0, 1, 1));
    EXPECT_EQ(Cuboid::unitCorner(7), Vec3(1, 1, 1));
}

TEST(CuboidTest, WeightsMatchTheDirectFormula)
{
    Rng rng(2);
    for (int n = 0; n < 50; ++n)
    {
        const Vec3 u = rng.vec(-1.0, 2.0);
        const std::array<double, 8> w = Cuboid::weights(u);
        double sum = 0.0;
        for (int i = 0; i < 8; ++i)
        {
            const Vec3 c = Cuboid::unitCorner(i);
            // w_i is the product over axes of u (corner bit set) or 1 - u (bit clear).
            const double expected =
                (c.x > 0 ? u.x : 1 - u.x) * (c.y > 0 ? u.y : 1 - u.y) * (c.z > 0 ? u.z : 1 - u.z);
            EXPECT_NEAR(w[i], expected, 1e-14);
            sum += w[i];
        }
        EXPECT_NEAR(sum, 1.0, 1e-13);
    }
    // At corner i only w_i is non-zero.
    for (int i = 0; i < 8; ++i)
    {
        const std::array<double, 8> w = Cuboid::weights(Cuboid::unitCorner(i));
        for (int j = 0; j < 8; ++j)
            EXPECT_EQ(w[j], i == j ? 1.0 : 0.0);
    }
}

TEST(CuboidTest, BothFormsReproduceTheCorners)
{
    Rng rng(3);
    for (int n = 0; n < 20; ++n)
    {
        const Cuboid c = randomCuboid(rng);
        for (int i = 0; i < 8; ++i)
        {
            EXPECT_NEAR(glm::length(c.evaluateDirect(Cuboid::unitCorner(i)) - c.corner(i)), 0.0,
                        1e-13);
            EXPECT_NEAR(glm::length(c.evaluate(Cuboid::unitCorner(i)) - c.corner(i)), 0.0, 1e-13);
        }
    }
}

TEST(CuboidTest, DirectAndPolynomialFormsAgreeOnRandomCuboids)
{
    Rng rng(4);
    for (int n = 0; n < 200; ++n)
    {
        const Cuboid c = randomCuboid(rng);
        for (int m = 0; m < 20; ++m)
        {
            const Vec3 u = rng.vec(-1.5, 2.5); // extrapolation included
            const Vec3 ref = testutil::referenceTrilinear(c.corners().data(), u);
            EXPECT_NEAR(glm::length(c.evaluateDirect(u) - ref), 0.0, 1e-11);
            EXPECT_NEAR(glm::length(c.evaluate(u) - ref), 0.0, 1e-11);
            EXPECT_NEAR(glm::length(c.coefficients().evaluate(u) - ref), 0.0, 1e-11);
        }
    }
}

TEST(CuboidTest, CoefficientsRecoverAKnownPolynomial)
{
    // Start from random coefficients, build the corners by evaluating that polynomial, and
    // ask the cuboid for its coefficients: they must come back column by column.
    Rng rng(5);
    for (int n = 0; n < 50; ++n)
    {
        Vec3 col[8];
        for (Vec3& v : col)
            v = rng.vec(-3.0, 3.0);
        Cuboid::Corners corners;
        for (int i = 0; i < 8; ++i)
            corners[i] = polynomial(col, Cuboid::unitCorner(i));
        const Coefficients k = Cuboid(corners).coefficients();
        const Vec3 got[8] = {k.xyz, k.yz, k.xz, k.xy, k.z, k.y, k.x, k.one};
        for (int m = 0; m < 8; ++m)
            EXPECT_NEAR(glm::length(got[m] - col[m]), 0.0, 1e-12) << "column " << m;
    }
}

TEST(CuboidTest, CoefficientsOfHandBuiltCuboids)
{
    // Identity with p7 pushed by d: only c_xyz changes, by d.
    Cuboid c;
    const Vec3 d(0.1, -0.2, 0.3);
    ASSERT_TRUE(c.setCorner(7, Vec3(1.0) + d).ok());
    Coefficients k = c.coefficients();
    EXPECT_NEAR(glm::length(k.xyz - d), 0.0, 1e-15);
    EXPECT_EQ(k.yz, Vec3(0.0));
    EXPECT_EQ(k.xz, Vec3(0.0));
    EXPECT_EQ(k.xy, Vec3(0.0));
    EXPECT_EQ(k.x, Vec3(1, 0, 0));
    EXPECT_EQ(k.y, Vec3(0, 1, 0));
    EXPECT_EQ(k.z, Vec3(0, 0, 1));
    EXPECT_EQ(k.one, Vec3(0.0));

    // Identity with p3 pushed by d: c_xy = d and c_xyz = -d (p3 enters c_xyz with a minus).
    Cuboid e;
    ASSERT_TRUE(e.setCorner(3, Vec3(1, 1, 0) + d).ok());
    k = e.coefficients();
    EXPECT_NEAR(glm::length(k.xy - d), 0.0, 1e-15);
    EXPECT_NEAR(glm::length(k.xyz + d), 0.0, 1e-15);
    EXPECT_EQ(k.xz, Vec3(0.0));
    EXPECT_EQ(k.yz, Vec3(0.0));

    // A box: the identity of [1,3]x[2,5]x[-1,0].
    const Box box(Vec3(1, 2, -1), Vec3(3, 5, 0));
    k = Cuboid::fromBox(box).coefficients();
    EXPECT_EQ(k.one, box.min);
    EXPECT_EQ(k.x, Vec3(2, 0, 0));
    EXPECT_EQ(k.y, Vec3(0, 3, 0));
    EXPECT_EQ(k.z, Vec3(0, 0, 1));
    EXPECT_EQ(k.xyz + k.xy + k.xz + k.yz, Vec3(0.0));
}

TEST(CuboidTest, FromBoxIsTheIdentityOfThatBox)
{
    const Box box(Vec3(-1, 0.5, 2), Vec3(3, 1.5, 7));
    const Cuboid c = Cuboid::fromBox(box);
    Rng rng(6);
    for (int n = 0; n < 50; ++n)
    {
        const Vec3 q = rng.inBox(testutil::grown(box, 1.0));
        EXPECT_NEAR(glm::length(c.evaluate(box.toUnit(q)) - q), 0.0, 1e-12);
    }
    EXPECT_TRUE(c.isLinear());
    EXPECT_DOUBLE_EQ(c.largestEdge(), 5.0);
}

TEST(CuboidTest, JacobianMatchesCentralFiniteDifferences)
{
    Rng rng(7);
    for (int n = 0; n < 100; ++n)
    {
        const Cuboid c = randomCuboid(rng);
        const Vec3 u = rng.vec(-0.5, 1.5);
        const Mat3 fd = testutil::finiteDifferenceJacobian(
            [&](const Vec3& x) { return c.evaluateDirect(x); }, u, 1e-5);
        EXPECT_LT(testutil::maxDiff(c.jacobian(u), fd), 1e-8);
        EXPECT_NEAR(c.determinant(u), glm::determinant(fd),
                    1e-7 * (1.0 + std::abs(c.determinant(u))));
    }
}

TEST(CuboidTest, JacobianOfHandBuiltCuboids)
{
    // A box scaled by (2, 3, 4): J = diag(2, 3, 4) everywhere, det 24.
    const Cuboid box = Cuboid::fromBox(Box(Vec3(0.0), Vec3(2, 3, 4)));
    EXPECT_LT(testutil::maxDiff(box.jacobian(Vec3(0.2, 0.9, -3.0)),
                                Mat3(Vec3(2, 0, 0), Vec3(0, 3, 0), Vec3(0, 0, 4))),
              1e-15);
    EXPECT_DOUBLE_EQ(box.determinant(Vec3(0.5)), 24.0);

    // Identity with p7 moved by (0, 0, 1): z(x,y,z) = z + xyz, so dz/dz = 1 + xy and
    // dz/dx = yz: at (0.5, 0.5, 0.5) det = 1.25.
    Cuboid c;
    ASSERT_TRUE(c.setCorner(7, Vec3(1, 1, 2)).ok());
    const Mat3 j = c.jacobian(Vec3(0.5));
    EXPECT_DOUBLE_EQ(j[2][2], 1.25);
    EXPECT_DOUBLE_EQ(j[0][2], 0.25);
    EXPECT_DOUBLE_EQ(j[1][2], 0.25);
    EXPECT_DOUBLE_EQ(c.determinant(Vec3(0.5)), 1.25);
}

TEST(CuboidTest, DeterminantSignFollowsOrientation)
{
    Rng rng(8);
    const Mat4 m = testutil::randomAffine(rng); // det(A) >= 0.5
    const Cuboid c = affineCuboid(m);
    const double detA = glm::determinant(Mat3(m));
    EXPECT_NEAR(c.determinant(Vec3(0.3, 0.2, 0.9)), detA, 1e-12 * detA);
    // Mirror x: swap the corners that differ in bit 0.
    Cuboid::Corners mirrored = c.corners();
    for (int i = 0; i < 8; i += 2)
        std::swap(mirrored[i], mirrored[i + 1]);
    EXPECT_NEAR(Cuboid(mirrored).determinant(Vec3(0.3, 0.2, 0.9)), -detA, 1e-12 * detA);
    // A flattened cuboid (all z = 0) has a zero determinant.
    Cuboid flat;
    for (int i = 4; i < 8; ++i)
        ASSERT_TRUE(flat.setCorner(i, Cuboid::unitCorner(i - 4)).ok());
    EXPECT_EQ(flat.determinant(Vec3(0.5)), 0.0);
}

TEST(CuboidTest, RandomAffineMapsAreLinearAndTheirMatrixReproducesThem)
{
    Rng rng(9);
    for (int n = 0; n < 100; ++n)
    {
        const Mat4 m = testutil::randomAffine(rng);
        const Cuboid c = affineCuboid(m);
        EXPECT_TRUE(c.isLinear()) << n;
        const Mat4 a = c.affineMatrix();
        for (int r = 0; r < 4; ++r)
            EXPECT_EQ(a[r][3], r == 3 ? 1.0 : 0.0) << "affine bottom row";
        for (int t = 0; t < 10; ++t)
        {
            const Vec3 u = rng.vec(-2.0, 3.0);
            const Vec3 expected = transformPoint(m, u);
            EXPECT_NEAR(glm::length(transformPoint(a, u) - expected), 0.0, 1e-11);
            EXPECT_NEAR(glm::length(c.evaluate(u) - expected), 0.0, 1e-11);
        }
    }
}

TEST(CuboidTest, ACornerMovedByATenThousandthOfTheSizeIsNotLinear)
{
    Rng rng(10);
    for (int n = 0; n < 100; ++n)
    {
        const Mat4 m = testutil::randomAffine(rng);
        const Cuboid c = affineCuboid(m);
        const int i = n % 8;
        Cuboid moved = c;
        ASSERT_TRUE(
            moved.setCorner(i, c.corner(i) + 1e-4 * c.largestEdge() * rng.direction()).ok());
        EXPECT_FALSE(moved.isLinear()) << "corner " << i;
        // With a looser tolerance the same cuboid counts as linear again.
        EXPECT_TRUE(moved.isLinear(1e-3)) << "corner " << i;
    }
}

TEST(CuboidTest, EachNonLinearTermAloneBreaksLinearity)
{
    // An affine map plus one of c_xyz, c_yz, c_xz, c_xy of 1e-4: not linear; plus 1e-9: linear.
    Rng rng(13);
    const Mat4 m = testutil::randomAffine(rng);
    for (int term = 0; term < 4; ++term)
    {
        for (double amount : {1e-4, 1e-9})
        {
            Vec3 col[8] = {Vec3(0.0),  Vec3(0.0),  Vec3(0.0),  Vec3(0.0),
                           Vec3(m[2]), Vec3(m[1]), Vec3(m[0]), Vec3(m[3])};
            col[term] = amount * rng.direction();
            Cuboid::Corners corners;
            for (int i = 0; i < 8; ++i)
                corners[i] = polynomial(col, Cuboid::unitCorner(i));
            const Cuboid c(corners);
            const double edge = c.largestEdge();
            ASSERT_GT(edge, 0.5);
            EXPECT_EQ(c.isLinear(), amount < 1e-6 * edge)
                << "term " << term << " amount " << amount;
        }
    }
}

TEST(CuboidTest, LinearityToleranceIsRelativeToTheSize)
{
    Rng rng(11);
    for (double scale : {1e-6, 1.0, 1e6})
    {
        Mat4 m = testutil::randomAffine(rng);
        m = Mat4(Mat3(m) * scale);
        const Cuboid c = affineCuboid(m);
        // Noise far below the relative tolerance: still linear, whatever the scale (an exact
        // zero test would fail here).
        Cuboid noisy = c;
        ASSERT_TRUE(noisy.setCorner(5, c.corner(5) + 1e-9 * c.largestEdge() * Vec3(1, 0, 0)).ok());
        EXPECT_TRUE(noisy.isLinear()) << scale;
        // A non-linearity of 1e-4 of the size: not linear, whatever the scale.
        Cuboid bent = c;
        ASSERT_TRUE(bent.setCorner(6, c.corner(6) + 1e-4 * c.largestEdge() * Vec3(0, 1, 0)).ok());
        EXPECT_FALSE(bent.isLinear()) << scale;
    }
}

TEST(CuboidTest, LargestEdgeIsTheLongestOfTheTwelve)
{
    Cuboid c;
    // Stretch the edge p5 - p7 (both have x = 1, z = 1; they differ in y).
    ASSERT_TRUE(c.setCorner(7, Vec3(1, 4, 1)).ok());
    EXPECT_DOUBLE_EQ(c.largestEdge(), std::sqrt(0.0 + 16.0 + 0.0)); // p5=(1,0,1) to p7
    // The diagonal p0 - p7 is not an edge.
    ASSERT_TRUE(c.setCorner(7, Vec3(1, 1, 1)).ok());
    EXPECT_DOUBLE_EQ(c.largestEdge(), 1.0);
}

TEST(CuboidTest, SetCornerRejectsBadIndexAndNonFinitePointsWithoutChange)
{
    Rng rng(12);
    Cuboid c = randomCuboid(rng);
    const Cuboid::Corners before = c.corners();
    for (int i : {-1, 8, 100, std::numeric_limits<int>::max(), std::numeric_limits<int>::min()})
    {
        const Status s = c.setCorner(i, Vec3(1.0));
        EXPECT_FALSE(s.ok()) << i;
        EXPECT_FALSE(s.message().empty());
    }
    for (const Vec3& bad : {Vec3(NaN, 0, 0), Vec3(0, Inf, 0), Vec3(0, 0, -Inf), Vec3(NaN)})
        for (int i = 0; i < 8; ++i)
            EXPECT_FALSE(c.setCorner(i, bad).ok());
    EXPECT_EQ(c.corners(), before);
    EXPECT_TRUE(c.setCorner(3, Vec3(9.0)).ok());
    EXPECT_EQ(c.corner(3), Vec3(9.0));
}

TEST(CuboidTest, CheckReportsNonFiniteCorners)
{
    Cuboid::Corners corners = Cuboid().corners();
    EXPECT_TRUE(Cuboid(corners).check().ok());
    corners[6].y = NaN;
    EXPECT_FALSE(Cuboid(corners).check().ok());
    corners[6].y = 0.0;
    corners[2].z = -Inf;
    EXPECT_FALSE(Cuboid(corners).check().ok());
}
