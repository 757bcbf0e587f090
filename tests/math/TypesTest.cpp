// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/math/Types>

#include <gtest/gtest.h>

#include <limits>

using namespace osgTrilinear::math;

namespace
{
const double NaN = std::numeric_limits<double>::quiet_NaN();
const double Inf = std::numeric_limits<double>::infinity();
} // namespace

TEST(TypesTest, IsFiniteRejectsNaNAndInfinityInEveryComponent)
{
    EXPECT_TRUE(isFinite(Vec3(1.0, -2.0, 1e300)));
    for (int a = 0; a < 3; ++a)
    {
        for (double bad : {NaN, Inf, -Inf})
        {
            Vec3 v(0.0);
            v[a] = bad;
            EXPECT_FALSE(isFinite(v)) << "axis " << a;
        }
    }
    EXPECT_TRUE(isFinite(Mat4(1.0)));
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
        {
            Mat4 m(1.0);
            m[c][r] = (c + r) % 2 ? NaN : Inf;
            EXPECT_FALSE(isFinite(m)) << c << "," << r;
        }
}

TEST(TypesTest, TransformPointUsesColumnVectorsWithTranslationInTheLastColumn)
{
    Mat4 m(1.0);
    m[3] = glm::dvec4(1.0, 2.0, 3.0, 1.0); // translation
    m[0][0] = 2.0;                         // scales x
    m[1][0] = 1.0;                         // x += y
    const Vec3 p = transformPoint(m, Vec3(1.0, 1.0, 1.0));
    EXPECT_DOUBLE_EQ(p.x, 2.0 * 1.0 + 1.0 * 1.0 + 1.0);
    EXPECT_DOUBLE_EQ(p.y, 1.0 + 2.0);
    EXPECT_DOUBLE_EQ(p.z, 1.0 + 3.0);
}

TEST(TypesTest, StatusCarriesSuccessOrAMessage)
{
    const Status ok;
    EXPECT_TRUE(ok.ok());
    EXPECT_TRUE(bool(ok));
    EXPECT_TRUE(ok.message().empty());
    const Status bad = Status::error("broken input");
    EXPECT_FALSE(bad.ok());
    EXPECT_FALSE(bool(bad));
    EXPECT_EQ(bad.message(), "broken input");
}

TEST(TypesTest, DefaultBoxIsTheUnitCube)
{
    const Box b;
    EXPECT_EQ(b.min, Vec3(0.0));
    EXPECT_EQ(b.max, Vec3(1.0));
    EXPECT_TRUE(b.isValidDomain());
}

TEST(TypesTest, BoxUnitMappingRoundTripsAndHitsTheCorners)
{
    const Box b(Vec3(-1.0, 2.0, 10.0), Vec3(3.0, 2.5, 20.0));
    EXPECT_EQ(b.size(), Vec3(4.0, 0.5, 10.0));
    EXPECT_EQ(b.center(), Vec3(1.0, 2.25, 15.0));
    EXPECT_DOUBLE_EQ(b.diagonal(), std::sqrt(16.0 + 0.25 + 100.0));
    EXPECT_EQ(b.toUnit(b.min), Vec3(0.0));
    EXPECT_EQ(b.toUnit(b.max), Vec3(1.0));
    EXPECT_EQ(b.toUnit(Vec3(0.0, 2.125, 12.5)), Vec3(0.25, 0.25, 0.25));
    EXPECT_EQ(b.fromUnit(Vec3(0.5, 2.0, -1.0)), Vec3(1.0, 3.0, 0.0));
    const Vec3 q(7.0, -3.0, 0.1);
    EXPECT_NEAR(glm::length(b.fromUnit(b.toUnit(q)) - q), 0.0, 1e-13);
}

TEST(TypesTest, CheckDomainRejectsEmptyZeroInvertedAndNonFiniteBoxes)
{
    const Box bad[] = {
        Box::empty(),
        Box(Vec3(0.0), Vec3(0.0)),
        Box(Vec3(0.0), Vec3(1.0, 0.0, 1.0)),             // zero extent in y
        Box(Vec3(0.0), Vec3(1.0, 1.0, -1.0)),            // inverted in z
        Box(Vec3(1.0), Vec3(0.0)),                       // inverted everywhere
        Box(Vec3(0.0, NaN, 0.0), Vec3(1.0)),             // NaN min
        Box(Vec3(0.0), Vec3(1.0, 1.0, NaN)),             // NaN max
        Box(Vec3(-Inf), Vec3(Inf)),                      // infinite
        Box(Vec3(0.0), Vec3(1.0, Inf, 1.0)),             // infinite max
        Box(Vec3(1e9), Vec3(1e9) + Vec3(1.0, 1e-7, 1.0)) // extent lost against the position
    };
    for (const Box& b : bad)
    {
        const Status s = b.checkDomain();
        EXPECT_FALSE(s.ok()) << b.min.x << " " << b.max.x;
        EXPECT_FALSE(s.message().empty());
        EXPECT_FALSE(b.isValidDomain());
    }
    EXPECT_TRUE(Box(Vec3(-5.0), Vec3(5.0)).checkDomain().ok());
    EXPECT_TRUE(Box(Vec3(0.0), Vec3(1e-6)).checkDomain().ok()); // small is fine near the origin
    EXPECT_TRUE(Box(Vec3(1e6), Vec3(1e6 + 1.0)).checkDomain().ok());
}

TEST(TypesTest, EmptyBoxGrowsToContainExpandedPoints)
{
    Box b = Box::empty();
    EXPECT_TRUE(b.isEmpty());
    b.expand(Vec3(1.0, -2.0, 3.0));
    EXPECT_FALSE(b.isEmpty());
    b.expand(Vec3(-1.0, 4.0, 3.5));
    EXPECT_EQ(b.min, Vec3(-1.0, -2.0, 3.0));
    EXPECT_EQ(b.max, Vec3(1.0, 4.0, 3.5));
    EXPECT_TRUE(b.contains(Vec3(0.0, 0.0, 3.2)));
    EXPECT_FALSE(b.contains(Vec3(0.0, 0.0, 3.6)));
    EXPECT_TRUE(b.contains(Vec3(0.0, 0.0, 3.6), 0.2));
    EXPECT_FALSE(b.contains(Vec3(1.1, 0.0, 3.2)));
    EXPECT_FALSE(b.contains(Vec3(NaN, 0.0, 3.2)));
}
