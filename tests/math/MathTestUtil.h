// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Shared helpers of the math tests: a fixed-seed RNG and independent reference formulas
// written from docs/DESIGN.md (never from the library's code paths).
#ifndef OSGTRILINEAR_TESTS_MATH_TEST_UTIL_H
#define OSGTRILINEAR_TESTS_MATH_TEST_UTIL_H 1

#include <osgTrilinear/math/Grid>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace testutil
{

using namespace osgTrilinear::math;

constexpr double Pi = 3.14159265358979323846;
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();
constexpr double Inf = std::numeric_limits<double>::infinity();

/** Deterministic random numbers: every test seeds its own generator. */
class Rng
{
public:
    explicit Rng(std::uint64_t seed) : _gen(seed) {}

    double uniform(double lo, double hi)
    {
        return std::uniform_real_distribution<double>(lo, hi)(_gen);
    }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(_gen); }
    Vec3 vec(double lo, double hi)
    {
        return Vec3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
    }
    Vec3 inBox(const Box& b)
    {
        return Vec3(uniform(b.min.x, b.max.x), uniform(b.min.y, b.max.y),
                    uniform(b.min.z, b.max.z));
    }
    /** A random direction of unit length. */
    Vec3 direction()
    {
        for (;;)
        {
            const Vec3 v = vec(-1.0, 1.0);
            const double l = glm::length(v);
            if (l > 0.1 && l <= 1.0)
                return v / l;
        }
    }
    /** A random domain box with extents in [0.5, 4] somewhere near the origin. */
    Box box()
    {
        const Vec3 lo = vec(-3.0, 3.0);
        return Box(lo, lo + vec(0.5, 4.0));
    }

private:
    std::mt19937_64 _gen;
};

/** A box grown by factor times its size on every side. */
inline Box grown(const Box& b, double factor)
{
    const Vec3 d = b.size() * factor;
    return Box(b.min - d, b.max + d);
}

/** A random point of the grown box that lies outside b itself. */
inline Vec3 outside(Rng& rng, const Box& b, double factor)
{
    const Box g = grown(b, factor);
    for (;;)
    {
        const Vec3 p = rng.inBox(g);
        if (!b.contains(p))
            return p;
    }
}

/** The trilinear map of docs/DESIGN.md section 1, written as the sum of the weighted corners. */
inline Vec3 referenceTrilinear(const Vec3 p[8], const Vec3& u)
{
    Vec3 r(0.0);
    for (int i = 0; i < 8; ++i)
    {
        const double wx = (i & 1) ? u.x : 1.0 - u.x;
        const double wy = (i & 2) ? u.y : 1.0 - u.y;
        const double wz = (i & 4) ? u.z : 1.0 - u.z;
        r += wx * wy * wz * p[i];
    }
    return r;
}

/** Grid evaluation of docs/DESIGN.md section 3 over raw data: x-fastest points, clamp-to-boundary
 *  cells, extrapolation outside the domain. */
inline Vec3 referenceGrid(const std::vector<Vec3>& pts, const IVec3& n, const Box& domain,
                          const Vec3& q)
{
    int cell[3];
    Vec3 t;
    for (int a = 0; a < 3; ++a)
    {
        const double s = (q[a] - domain.min[a]) / (domain.max[a] - domain.min[a]) * n[a];
        const int c = std::clamp(int(std::floor(s)), 0, n[a] - 1);
        cell[a] = c;
        t[a] = s - c;
    }
    Vec3 corners[8];
    for (int m = 0; m < 8; ++m)
    {
        const int i = cell[0] + (m & 1), j = cell[1] + ((m >> 1) & 1), k = cell[2] + ((m >> 2) & 1);
        corners[m] = pts[std::size_t(i + (n.x + 1) * (j + (n.y + 1) * k))];
    }
    return referenceTrilinear(corners, t);
}

/** Largest absolute component of a matrix difference. */
inline double maxDiff(const Mat3& a, const Mat3& b)
{
    double m = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            m = std::max(m, std::abs(a[c][r] - b[c][r]));
    return m;
}

/** Central finite differences of f at x with step h per axis: column a is df/dx_a. */
template <class F> Mat3 finiteDifferenceJacobian(const F& f, const Vec3& x, double h)
{
    Mat3 j;
    for (int a = 0; a < 3; ++a)
    {
        Vec3 d(0.0);
        d[a] = h;
        j[a] = (f(x + d) - f(x - d)) / (2.0 * h);
    }
    return j;
}

/** A random affine map x -> A x + b with a well-conditioned, orientation-preserving A. */
inline Mat4 randomAffine(Rng& rng)
{
    for (;;)
    {
        Mat3 a;
        for (int c = 0; c < 3; ++c)
            a[c] = rng.vec(-2.0, 2.0);
        const double det = glm::determinant(a);
        if (det < 0.5)
            continue;
        Mat4 m(a);
        m[3] = glm::dvec4(rng.vec(-5.0, 5.0), 1.0);
        return m;
    }
}

/** An identity grid with every control point moved randomly by up to amount * cell size. */
inline Grid perturbedGrid(Rng& rng, const IVec3& res, const Box& domain, double amount)
{
    Grid g;
    Grid::create(res, domain, g);
    const Vec3 h = domain.size() / Vec3(res);
    std::vector<Vec3> pts = g.points();
    for (Vec3& p : pts)
        p += rng.vec(-amount, amount) * h;
    g.setPoints(pts);
    return g;
}

} // namespace testutil

#endif
