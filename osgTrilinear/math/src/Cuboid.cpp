// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Cuboid>

#include <algorithm>
#include <sstream>

namespace osgTrilinear
{
namespace math
{

Cuboid::Cuboid()
{
    for (int i = 0; i < 8; ++i)
        _p[i] = unitCorner(i);
}

Cuboid Cuboid::fromBox(const Box& box)
{
    Corners c;
    for (int i = 0; i < 8; ++i)
        c[i] = box.fromUnit(unitCorner(i));
    return Cuboid(c);
}

std::array<double, 8> Cuboid::weights(const Vec3& u)
{
    const double x = u.x, y = u.y, z = u.z;
    return {
        (1 - x) * (1 - y) * (1 - z), x * (1 - y) * (1 - z), (1 - x) * y * (1 - z), x * y * (1 - z),
        (1 - x) * (1 - y) * z,       x * (1 - y) * z,       (1 - x) * y * z,       x * y * z};
}

Status Cuboid::setCorner(int i, const Vec3& p)
{
    if (i < 0 || i > 7)
    {
        std::ostringstream msg;
        msg << "corner index " << i << " is outside 0..7";
        return Status::error(msg.str());
    }
    if (!isFinite(p))
        return Status::error("corner point is not finite");
    if (!isInRange(p))
        return Status::error("corner point is beyond +-1e30 (math::MaxCoordinate)");
    _p[i] = p;
    return Status();
}

Status Cuboid::check() const
{
    for (int i = 0; i < 8; ++i)
        if (!isFinite(_p[i]))
            return Status::error("corner " + std::to_string(i) + " is not finite");
        else if (!isInRange(_p[i]))
            return Status::error("corner " + std::to_string(i) +
                                 " is beyond +-1e30 (math::MaxCoordinate)");
    return Status();
}

Vec3 Cuboid::evaluateDirect(const Vec3& u) const
{
    const std::array<double, 8> w = weights(u);
    Vec3 r(0.0);
    for (int i = 0; i < 8; ++i)
        r += w[i] * _p[i];
    return r;
}

Coefficients Cuboid::coefficients() const
{
    const Corners& p = _p;
    Coefficients c;
    c.xyz = p[7] - p[6] - p[5] + p[4] - p[3] + p[2] + p[1] - p[0];
    c.yz = p[6] - p[4] - p[2] + p[0];
    c.xz = p[5] - p[4] - p[1] + p[0];
    c.xy = p[3] - p[2] - p[1] + p[0];
    c.z = p[4] - p[0];
    c.y = p[2] - p[0];
    c.x = p[1] - p[0];
    c.one = p[0];
    return c;
}

double Cuboid::largestEdge() const
{
    double m = 0.0;
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit))
                m = std::max(m, glm::length(_p[i | bit] - _p[i]));
    return m;
}

bool Cuboid::isLinear(double relativeTolerance) const
{
    const Coefficients c = coefficients();
    const double tol = relativeTolerance * largestEdge();
    return glm::length(c.xyz) <= tol && glm::length(c.yz) <= tol && glm::length(c.xz) <= tol &&
           glm::length(c.xy) <= tol;
}

Mat4 Cuboid::affineMatrix() const
{
    const Coefficients c = coefficients();
    return Mat4(glm::dvec4(c.x, 0.0), glm::dvec4(c.y, 0.0), glm::dvec4(c.z, 0.0),
                glm::dvec4(c.one, 1.0));
}

} // namespace math
} // namespace osgTrilinear
