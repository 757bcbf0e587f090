// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Deformations>

#include <cmath>

namespace osgTrilinear
{
namespace math
{

namespace
{

// Where q lies along the axis of the box: 0 at box.min, 1 at box.max.
inline double along(const Box& box, int a, const Vec3& q)
{
    return (q[a] - box.min[a]) / (box.max[a] - box.min[a]);
}

} // namespace

Function twist(const Box& box, Axis axis, double angle)
{
    const int a = int(axis), b = (a + 1) % 3, c = (a + 2) % 3;
    const Vec3 centre = box.center();
    return [=](const Vec3& q)
    {
        const double phi = angle * along(box, a, q);
        const double cs = std::cos(phi), sn = std::sin(phi);
        const double u = q[b] - centre[b], v = q[c] - centre[c];
        Vec3 r = q;
        r[b] = centre[b] + cs * u - sn * v;
        r[c] = centre[c] + sn * u + cs * v;
        return r;
    };
}

Function taper(const Box& box, Axis axis, double endScale)
{
    const int a = int(axis), b = (a + 1) % 3, c = (a + 2) % 3;
    const Vec3 centre = box.center();
    return [=](const Vec3& q)
    {
        const double s = 1.0 + (endScale - 1.0) * along(box, a, q);
        Vec3 r = q;
        r[b] = centre[b] + s * (q[b] - centre[b]);
        r[c] = centre[c] + s * (q[c] - centre[c]);
        return r;
    };
}

Function bend(const Box& box, Axis axis, double angle)
{
    const int a = int(axis), b = (a + 1) % 3;
    const double length = box.max[a] - box.min[a];
    const double mid = box.center()[b];
    if (std::abs(angle) < 1e-12)
        return [](const Vec3& q) { return q; };
    const double radius = length / angle; // signed: the centre of curvature lies at mid + radius
    return [=](const Vec3& q)
    {
        const double theta = angle * along(box, a, q);
        const double rho = radius - (q[b] - mid); // distance from the centre of curvature
        Vec3 r = q;
        r[a] = box.min[a] + rho * std::sin(theta);
        r[b] = mid + radius - rho * std::cos(theta);
        return r;
    };
}

Function cylinder(const Box& box, double radius, double angle)
{
    return [=](const Vec3& q)
    {
        const double phi = angle * along(box, 0, q);
        const double r = radius + (q.z - box.min.z);
        return Vec3(r * std::sin(phi), q.y, r * std::cos(phi));
    };
}

Function torus(const Box& box, double majorRadius, double minorRadius, double majorAngle,
               double minorAngle)
{
    return [=](const Vec3& q)
    {
        const double alpha = majorAngle * along(box, 0, q);
        const double beta = minorAngle * along(box, 1, q);
        const double r = minorRadius + (q.z - box.min.z);
        const double ring = majorRadius + r * std::cos(beta);
        return Vec3(ring * std::cos(alpha), ring * std::sin(alpha), r * std::sin(beta));
    };
}

} // namespace math
} // namespace osgTrilinear
