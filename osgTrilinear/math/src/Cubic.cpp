// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Cubic>
#include <osgTrilinear/math/Grid>

#include <algorithm>
#include <vector>

namespace osgTrilinear
{
namespace math
{

namespace
{

// Power-basis coefficients (constant term first) of the four weights of a cell.
const double CatmullRomBasis[4][4] = {
    {0.0, -0.5, 1.0, -0.5}, {1.0, 0.0, -2.5, 1.5}, {0.0, 0.5, 2.0, -1.5}, {0.0, 0.0, -0.5, 0.5}};
const double BSplineBasis[4][4] = {{1.0 / 6.0, -0.5, 0.5, -1.0 / 6.0},
                                   {4.0 / 6.0, 0.0, -1.0, 0.5},
                                   {1.0 / 6.0, 0.5, 0.5, -0.5},
                                   {0.0, 0.0, 0.0, 1.0 / 6.0}};

// M[k][m]: the Bernstein coefficients on [t0, t0 + h] of weight m (see CubicCell::bounds).
void bezierMatrix(Interpolation kind, double t0, double h, double M[4][4])
{
    static const double binom[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
    const double(&a)[4][4] = cubicBasis(kind);
    for (int m = 0; m < 4; ++m)
    {
        // Power coefficients in s of w_m(t0 + h s).
        double b[4] = {0.0, 0.0, 0.0, 0.0};
        for (int p = 0; p < 4; ++p)
            for (int q = 0; q <= p; ++q)
                b[q] += a[m][p] * binom[p][q] * std::pow(t0, p - q) * std::pow(h, q);
        // Power basis to Bernstein basis of degree 3: c_k = sum_{q <= k} C(k,q) / C(3,q) b_q.
        for (int k = 0; k < 4; ++k)
        {
            double c = 0.0;
            for (int q = 0; q <= k; ++q)
                c += binom[k][q] / binom[3][q] * b[q];
            M[k][m] = c;
        }
    }
}

} // namespace

const char* interpolationName(Interpolation kind)
{
    switch (kind)
    {
    case Interpolation::CatmullRom:
        return "catmull-rom";
    case Interpolation::CubicBSpline:
        return "cubic-bspline";
    default:
        return "trilinear";
    }
}

const char* borderRuleName(BorderRule rule)
{
    switch (rule)
    {
    case BorderRule::Clamped:
        return "clamped";
    case BorderRule::Zero:
        return "zero";
    default:
        return "linear";
    }
}

const double (&cubicBasis(Interpolation kind))[4][4]
{
    return kind == Interpolation::CatmullRom ? CatmullRomBasis : BSplineBasis;
}

void cubicWeights(Interpolation kind, double t, double w[4], double* dw)
{
    const double(&a)[4][4] = cubicBasis(kind);
    for (int m = 0; m < 4; ++m)
    {
        w[m] = a[m][0] + t * (a[m][1] + t * (a[m][2] + t * a[m][3]));
        if (dw)
            dw[m] = a[m][1] + t * (2.0 * a[m][2] + t * 3.0 * a[m][3]);
    }
}

CubicCell CubicCell::gather(const Grid& grid, const IVec3& c, Interpolation kind)
{
    CubicCell cell;
    cell.kind = kind;
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x)
                cell.p[z][y][x] = grid.extendedPoint(c.x - 1 + x, c.y - 1 + y, c.z - 1 + z);
    return cell;
}

Vec3 CubicCell::evaluate(const Vec3& t) const
{
    double wx[4], wy[4], wz[4];
    cubicWeights(kind, t.x, wx, nullptr);
    cubicWeights(kind, t.y, wy, nullptr);
    cubicWeights(kind, t.z, wz, nullptr);
    Vec3 r(0.0);
    for (int z = 0; z < 4; ++z)
    {
        Vec3 plane(0.0);
        for (int y = 0; y < 4; ++y)
        {
            const Vec3* row = p[z][y];
            plane += wy[y] * (wx[0] * row[0] + wx[1] * row[1] + wx[2] * row[2] + wx[3] * row[3]);
        }
        r += wz[z] * plane;
    }
    return r;
}

Vec3 CubicCell::evaluate(const Vec3& t, Mat3& jacobian) const
{
    double wx[4], wy[4], wz[4], dx[4], dy[4], dz[4];
    cubicWeights(kind, t.x, wx, dx);
    cubicWeights(kind, t.y, wy, dy);
    cubicWeights(kind, t.z, wz, dz);
    Vec3 r(0.0), jx(0.0), jy(0.0), jz(0.0);
    for (int z = 0; z < 4; ++z)
    {
        Vec3 v(0.0), vx(0.0), vy(0.0);
        for (int y = 0; y < 4; ++y)
        {
            const Vec3* row = p[z][y];
            const Vec3 a = wx[0] * row[0] + wx[1] * row[1] + wx[2] * row[2] + wx[3] * row[3];
            const Vec3 d = dx[0] * row[0] + dx[1] * row[1] + dx[2] * row[2] + dx[3] * row[3];
            v += wy[y] * a;
            vx += wy[y] * d;
            vy += dy[y] * a;
        }
        r += wz[z] * v;
        jx += wz[z] * vx;
        jy += wz[z] * vy;
        jz += dz[z] * v;
    }
    jacobian = Mat3(jx, jy, jz);
    return r;
}

Mat3 CubicCell::jacobian(const Vec3& t) const
{
    Mat3 j;
    evaluate(t, j);
    return j;
}

void CubicCell::bounds(const Vec3& t0, const Vec3& t1, Box& inout) const
{
    double mx[4][4], my[4][4], mz[4][4];
    bezierMatrix(kind, t0.x, t1.x - t0.x, mx);
    bezierMatrix(kind, t0.y, t1.y - t0.y, my);
    bezierMatrix(kind, t0.z, t1.z - t0.z, mz);
    // Separable: the Bezier points along x, then y, then z.
    Vec3 ax[4][4][4], ay[4][4][4];
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 4; ++y)
            for (int k = 0; k < 4; ++k)
                ax[z][y][k] = mx[k][0] * p[z][y][0] + mx[k][1] * p[z][y][1] +
                              mx[k][2] * p[z][y][2] + mx[k][3] * p[z][y][3];
    for (int z = 0; z < 4; ++z)
        for (int k = 0; k < 4; ++k)
            for (int x = 0; x < 4; ++x)
                ay[z][k][x] = my[k][0] * ax[z][0][x] + my[k][1] * ax[z][1][x] +
                              my[k][2] * ax[z][2][x] + my[k][3] * ax[z][3][x];
    for (int k = 0; k < 4; ++k)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x)
                inout.expand(mz[k][0] * ay[0][y][x] + mz[k][1] * ay[1][y][x] +
                             mz[k][2] * ay[2][y][x] + mz[k][3] * ay[3][y][x]);
}

void fitCubicBSpline(const IVec3& res, Vec3* points)
{
    const std::size_t stride[3] = {1, std::size_t(res.x + 1),
                                   std::size_t(res.x + 1) * std::size_t(res.y + 1)};
    std::vector<double> c;
    std::vector<Vec3> d;
    for (int axis = 0; axis < 3; ++axis)
    {
        const int n = res[axis];
        if (n < 2)
            continue; // C[0] = f[0], C[1] = f[1]: nothing to solve
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        c.assign(std::size_t(n), 0.0);
        d.assign(std::size_t(n), Vec3(0.0));
        for (int v = 0; v <= res[a2]; ++v)
            for (int w = 0; w <= res[a1]; ++w)
            {
                Vec3* line = points + std::size_t(w) * stride[a1] + std::size_t(v) * stride[a2];
                const std::size_t s = stride[axis];
                // Unknowns C[1..n-1]: C[i-1] + 4 C[i] + C[i+1] = 6 f[i], the ends known (Thomas).
                for (int i = 1; i < n; ++i)
                {
                    Vec3 rhs = 6.0 * line[std::size_t(i) * s];
                    if (i == 1)
                        rhs -= line[0];
                    if (i == n - 1)
                        rhs -= line[std::size_t(n) * s];
                    const double sub = i > 1 ? 1.0 : 0.0;
                    const double denom = 4.0 - sub * (i > 1 ? c[i - 1] : 0.0);
                    c[i] = 1.0 / denom;
                    d[i] = (rhs - sub * (i > 1 ? d[i - 1] : Vec3(0.0))) / denom;
                }
                for (int i = n - 1; i >= 1; --i)
                {
                    Vec3 x = d[i];
                    if (i < n - 1)
                        x -= c[i] * line[std::size_t(i + 1) * s];
                    line[std::size_t(i) * s] = x;
                }
            }
    }
}

void fitCubicBSpline(const IVec3& res, Vec3* values, BorderRule rule)
{
    if (rule == BorderRule::Linear)
    {
        fitCubicBSpline(res, values);
        return;
    }
    // The end rows b D[0] + D[1] = 6 g[0] (and the mirror at n), b = 5 (Clamped) or 4 (Zero).
    const double end = rule == BorderRule::Clamped ? 5.0 : 4.0;
    const std::size_t stride[3] = {1, std::size_t(res.x + 1),
                                   std::size_t(res.x + 1) * std::size_t(res.y + 1)};
    std::vector<double> cp;
    std::vector<Vec3> dp;
    for (int axis = 0; axis < 3; ++axis)
    {
        const int n = res[axis];
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        cp.assign(std::size_t(n + 1), 0.0);
        dp.assign(std::size_t(n + 1), Vec3(0.0));
        for (int v = 0; v <= res[a2]; ++v)
            for (int w = 0; w <= res[a1]; ++w)
            {
                Vec3* line = values + std::size_t(w) * stride[a1] + std::size_t(v) * stride[a2];
                const std::size_t s = stride[axis];
                // Rows i = 0..n: sub a_i, diagonal b_i, super c_i (Thomas' elimination).
                for (int i = 0; i <= n; ++i)
                {
                    const double a = i > 0 ? 1.0 : 0.0, c = i < n ? 1.0 : 0.0;
                    const double b = (i == 0 || i == n) ? end : 4.0;
                    const Vec3 rhs = 6.0 * line[std::size_t(i) * s];
                    const double m = b - (i > 0 ? a * cp[i - 1] : 0.0);
                    cp[i] = c / m;
                    dp[i] = (rhs - (i > 0 ? a * dp[i - 1] : Vec3(0.0))) / m;
                }
                line[std::size_t(n) * s] = dp[n];
                for (int i = n - 1; i >= 0; --i)
                    line[std::size_t(i) * s] = dp[i] - cp[i] * line[std::size_t(i + 1) * s];
            }
    }
}

} // namespace math
} // namespace osgTrilinear
