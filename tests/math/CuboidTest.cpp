#include <osgTrilinear/math/Cuboid>

#include <gtest/gtest.h>

using namespace osgTrilinear::math;

TEST(CuboidTest, IdentityMapsUnitCubeToItself)
{
    const Cuboid c;
    const Vec3 u(0.25, 0.5, 0.75);
    EXPECT_NEAR(glm::length(c.evaluate(u) - u), 0.0, 1e-15);
    EXPECT_TRUE(c.isLinear());
}
