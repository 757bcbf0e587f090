// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/math/Deformations>

#include "MathTestUtil.h"

#include <gtest/gtest.h>

using namespace osgTrilinear::math;
using testutil::Pi;
using testutil::Rng;

namespace
{

void expectNear(const Vec3& got, const Vec3& expected, double tol = 1e-12)
{
    EXPECT_NEAR(got.x, expected.x, tol);
    EXPECT_NEAR(got.y, expected.y, tol);
    EXPECT_NEAR(got.z, expected.z, tol);
}

// max |grid(q) - f(q)| at random points of the domain.
double samplingError(const Function& f, const Box& domain, const IVec3& res, std::uint64_t seed)
{
    Grid g;
    EXPECT_TRUE(Grid::sample(res, domain, f, g).ok());
    Rng rng(seed);
    double worst = 0.0;
    for (int n = 0; n < 3000; ++n)
    {
        const Vec3 q = rng.inBox(domain);
        worst = std::max(worst, glm::length(g.evaluate(q) - f(q)));
    }
    return worst;
}

} // namespace

TEST(DeformationsTest, TwistRotatesLinearlyAlongTheAxis)
{
    // Box centred on the z axis, z from 0 to 2, 90 degrees at the top.
    const Box box(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0));
    const Function f = twist(box, Axis::Z, Pi / 2);
    expectNear(f(Vec3(1.0, 0.0, 2.0)), Vec3(0.0, 1.0, 2.0)); // (1,0) -> (0,1) at box.max
    expectNear(f(Vec3(0.0, 1.0, 2.0)), Vec3(-1.0, 0.0, 2.0));
    expectNear(f(Vec3(1.0, 0.0, 0.0)), Vec3(1.0, 0.0, 0.0)); // no rotation at box.min
    const double h = std::sqrt(0.5);
    expectNear(f(Vec3(1.0, 0.0, 1.0)), Vec3(h, h, 1.0));     // 45 degrees halfway
    expectNear(f(Vec3(0.0, 0.0, 1.3)), Vec3(0.0, 0.0, 1.3)); // the axis stays
    // Beyond the box the angle keeps growing linearly: 135 degrees at z = 3.
    expectNear(f(Vec3(1.0, 0.0, 3.0)), Vec3(-h, h, 3.0));

    // The axis goes through the box centre, not the origin; other axes rotate the next two
    // coordinates: about x, y turns into z; about y, z turns into x.
    const Box off(Vec3(2.0, 3.0, 4.0), Vec3(4.0, 5.0, 8.0)); // centre (3, 4, 6)
    expectNear(twist(off, Axis::Z, Pi / 2)(Vec3(4.0, 4.0, 8.0)), Vec3(3.0, 5.0, 8.0));
    expectNear(twist(off, Axis::X, Pi / 2)(Vec3(4.0, 5.0, 6.0)), Vec3(4.0, 4.0, 7.0));
    expectNear(twist(off, Axis::Y, Pi / 2)(Vec3(3.0, 5.0, 7.0)), Vec3(4.0, 5.0, 6.0));
    // Distance to the axis is kept everywhere.
    Rng rng(61);
    const Function g = twist(off, Axis::X, 2.0);
    for (int n = 0; n < 50; ++n)
    {
        const Vec3 q = rng.inBox(off);
        const Vec3 r = g(q);
        EXPECT_NEAR(r.x, q.x, 1e-14);
        EXPECT_NEAR(std::hypot(r.y - 4.0, r.z - 6.0), std::hypot(q.y - 4.0, q.z - 6.0), 1e-12);
    }
}

TEST(DeformationsTest, TaperScalesLinearlyAlongTheAxis)
{
    const Box box(Vec3(0.0, 0.0, 0.0), Vec3(2.0, 2.0, 4.0)); // centre (1, 1, 2)
    const Function f = taper(box, Axis::Z, 0.5);
    expectNear(f(Vec3(2.0, 2.0, 0.0)), Vec3(2.0, 2.0, 0.0));   // scale 1 at box.min
    expectNear(f(Vec3(2.0, 2.0, 4.0)), Vec3(1.5, 1.5, 4.0));   // scale 0.5 at box.max
    expectNear(f(Vec3(0.0, 2.0, 2.0)), Vec3(0.25, 1.75, 2.0)); // scale 0.75 halfway
    expectNear(f(Vec3(1.0, 1.0, 3.0)), Vec3(1.0, 1.0, 3.0));   // the axis stays
    // Along x: y and z scale about the centre.
    expectNear(taper(box, Axis::X, 3.0)(Vec3(2.0, 2.0, 4.0)), Vec3(2.0, 4.0, 8.0));
    // Along y: z and x scale.
    expectNear(taper(box, Axis::Y, 2.0)(Vec3(0.0, 1.0, 0.0)), Vec3(-0.5, 1.0, -1.0));
}

TEST(DeformationsTest, BendKeepsTheCentreLineLengthOnACircle)
{
    // Length 2 along x, bent by 90 degrees towards +y: radius R = 2 / (pi / 2) = 4 / pi,
    // centre of curvature at (0, R) in the (x, y) plane (y centre line at 0).
    const Box box(Vec3(0.0, -0.5, -1.0), Vec3(2.0, 0.5, 1.0));
    const double angle = Pi / 2, R = 2.0 / angle;
    const Function f = bend(box, Axis::X, angle);
    expectNear(f(Vec3(0.0, 0.0, 0.3)), Vec3(0.0, 0.0, 0.3));
    expectNear(f(Vec3(2.0, 0.0, 0.3)), Vec3(R, R, 0.3)); // a quarter circle
    expectNear(f(Vec3(1.0, 0.0, 0.0)), Vec3(R * std::sin(Pi / 4), R - R * std::cos(Pi / 4), 0.0));
    // The outer side (y = -0.5) is on the circle of radius R + 0.5, the inner one on R - 0.5.
    expectNear(f(Vec3(2.0, -0.5, 0.0)), Vec3(R + 0.5, R, 0.0));
    expectNear(f(Vec3(2.0, 0.5, 0.0)), Vec3(R - 0.5, R, 0.0));
    // The centre line keeps its length: sum the image's segments.
    double length = 0.0;
    const int steps = 2000;
    for (int n = 0; n < steps; ++n)
        length += glm::length(f(Vec3(2.0 * (n + 1) / steps, 0.0, 0.0)) -
                              f(Vec3(2.0 * n / steps, 0.0, 0.0)));
    EXPECT_NEAR(length, 2.0, 1e-6);
    // Every point keeps its distance to the centre of curvature.
    Rng rng(62);
    for (int n = 0; n < 50; ++n)
    {
        const Vec3 q = rng.inBox(box);
        const Vec3 r = f(q);
        EXPECT_NEAR(glm::length(Vec3(r.x, r.y - R, 0.0)), R - q.y, 1e-12);
        EXPECT_NEAR(r.z, q.z, 1e-14);
    }
    // A negative angle bends towards -y; zero is the identity. Along z it curves into x.
    expectNear(bend(box, Axis::X, -angle)(Vec3(2.0, 0.0, 0.0)), Vec3(R, -R, 0.0));
    expectNear(bend(box, Axis::X, 0.0)(Vec3(1.7, 0.2, -0.3)), Vec3(1.7, 0.2, -0.3));
    const Box tall(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, Pi));
    expectNear(bend(tall, Axis::Z, Pi)(Vec3(0.0, 0.0, Pi)),
               Vec3(2.0, 0.0, 0.0)); // a half circle of radius 1
}

TEST(DeformationsTest, CylinderWrapsOntoTheRadius)
{
    const Box box(Vec3(0.0, -1.0, 0.0), Vec3(1.0, 1.0, 0.5));
    const Function f = cylinder(box, 3.0, 2 * Pi);
    expectNear(f(Vec3(0.0, 0.5, 0.0)), Vec3(0.0, 0.5, 3.0));    // x = min: on +z
    expectNear(f(Vec3(0.25, 0.5, 0.0)), Vec3(3.0, 0.5, 0.0));   // a quarter turn: +x
    expectNear(f(Vec3(0.5, -1.0, 0.5)), Vec3(0.0, -1.0, -3.5)); // half turn, radius 3 + 0.5
    Rng rng(63);
    for (int n = 0; n < 100; ++n)
    {
        const Vec3 q = rng.inBox(box);
        const Vec3 r = f(q);
        EXPECT_NEAR(std::hypot(r.x, r.z), 3.0 + q.z, 1e-12); // the radius
        EXPECT_NEAR(r.y, q.y, 1e-14);                        // the height
        double a = std::atan2(r.x, r.z);                     // angle from +z towards +x
        if (a < 0.0)
            a += 2 * Pi;
        EXPECT_NEAR(a, 2 * Pi * q.x, 1e-9);
    }
    // A partial wrap: x spans 90 degrees.
    expectNear(cylinder(box, 2.0, Pi / 2)(Vec3(1.0, 0.0, 0.0)), Vec3(2.0, 0.0, 0.0));
}

TEST(DeformationsTest, TorusPointsLieAtTheRightDistances)
{
    const Box box(Vec3(0.0), Vec3(1.0, 1.0, 0.2));
    const double R = 5.0, r = 1.0;
    const Function f = torus(box, R, r, 2 * Pi, 2 * Pi);
    expectNear(f(Vec3(0.0, 0.0, 0.0)), Vec3(R + r, 0.0, 0.0));
    expectNear(f(Vec3(0.0, 0.25, 0.0)), Vec3(R, 0.0, r));               // top of the tube
    expectNear(f(Vec3(0.25, 0.5, 0.0)), Vec3(0.0, R - r, 0.0));         // inner side, quarter turn
    expectNear(f(Vec3(0.5, 0.0, 0.2)), Vec3(-(R + r + 0.2), 0.0, 0.0)); // z adds to the tube radius
    Rng rng(64);
    for (int n = 0; n < 100; ++n)
    {
        const Vec3 q = rng.inBox(box);
        const Vec3 p = f(q);
        const double rho = std::hypot(p.x, p.y); // distance from the z axis
        // Distance from the core circle (radius R in the z = 0 plane) is the tube radius.
        EXPECT_NEAR(std::hypot(rho - R, p.z), r + q.z, 1e-12);
        double a = std::atan2(p.y, p.x);
        if (a < 0.0)
            a += 2 * Pi;
        EXPECT_NEAR(a, 2 * Pi * q.x, 1e-9);
    }
    // Partial angles: a quarter of the major circle and half of the minor one.
    const Function part = torus(box, R, r, Pi / 2, Pi);
    expectNear(part(Vec3(1.0, 1.0, 0.0)), Vec3(0.0, R - r, 0.0));
}

TEST(DeformationsTest, SampledGridsConvergeToTheFunction)
{
    // Smooth functions sampled at n cells per axis: trilinear interpolation error O(h^2),
    // about 4 times smaller per doubling (measured 3.52 to 4.03 with these boxes, seed 7).
    struct Deformation
    {
        const char* name;
        Box box;
        Function f;
    };
    const Box unit(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0));
    const Box slab(Vec3(0.0), Vec3(1.0, 1.0, 0.2));
    const Deformation cases[] = {
        {"twist", unit, twist(unit, Axis::Z, Pi)},
        {"taper", unit, taper(unit, Axis::Z, 0.3)}, // bilinear in (x, z): exact on any lattice
        {"bend", unit, bend(unit, Axis::Y, Pi / 2)},
        {"cylinder", slab, cylinder(slab, 2.0, 2 * Pi)},
        {"torus", slab, torus(slab, 3.0, 1.0, 2 * Pi, 2 * Pi)},
    };
    for (const Deformation& d : cases)
    {
        // The control points are the function at the lattice nodes.
        Grid g;
        ASSERT_TRUE(Grid::sample(IVec3(4), d.box, d.f, g).ok());
        for (int k = 0; k <= 4; k += 2)
            for (int j = 0; j <= 4; ++j)
                for (int i = 0; i <= 4; ++i)
                    EXPECT_NEAR(glm::length(g.point(i, j, k) - d.f(g.latticePoint(i, j, k))), 0.0,
                                1e-14);
        double previous = 0.0;
        for (int n : {4, 8, 16, 32})
        {
            const double e = samplingError(d.f, d.box, IVec3(n), 7);
            if (std::string(d.name) == "taper")
            {
                EXPECT_LT(e, 1e-12) << "taper is trilinear";
            }
            else if (n > 4)
            {
                EXPECT_GT(previous / e, 3.3) << d.name << " at " << n;
                EXPECT_LT(previous / e, 4.7) << d.name << " at " << n;
            }
            previous = e;
        }
        if (std::string(d.name) != "taper")
        {
            EXPECT_LT(previous, 0.03) << d.name; // 1.6e-3 to 2.6e-2 at 32 cells
        }
    }
}
