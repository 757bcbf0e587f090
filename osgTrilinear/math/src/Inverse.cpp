// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Inverse>

#include <algorithm>
#include <utility>

namespace osgTrilinear
{
namespace math
{

namespace
{

enum class Newton
{
    Converged,
    Failed
};

// Newton's iteration for T(t) = p on one cell, from its centre; t stays within [lo, hi].
// cell(t, j) returns T(t) and sets j = dT/dt (trilinear coefficients or cubic taps).
template <class Cell>
Newton solveCell(const Cell& cell, const Vec3& p, double tol, int maxIterations, double lo,
                 double hi, Vec3& t, double& residual, int& iterations)
{
    t = Vec3(0.5);
    for (iterations = 0; iterations <= maxIterations; ++iterations)
    {
        Mat3 j;
        const Vec3 r = cell(t, j) - p;
        residual = glm::length(r);
        if (residual <= tol)
            return Newton::Converged;
        if (iterations == maxIterations)
            break;
        const double det = glm::determinant(j);
        if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
            return Newton::Failed;
        t = glm::clamp(t - glm::inverse(j) * r, Vec3(lo), Vec3(hi));
        if (!isFinite(t))
            return Newton::Failed;
    }
    return Newton::Failed;
}

} // namespace

InverseResult inverse(const Grid& grid, const Vec3& p, const InverseOptions& options)
{
    InverseResult result;
    if (!isFinite(p))
        return result;
    const IVec3 n = grid.resolution();
    const double size = std::max(grid.size(), 1e-300);
    const double tol = options.relativeTolerance * size;
    const double margin = options.cellMargin;
    bool sawFailure = false;

    // Accepts a cell solution when it lies in the cell, or beyond it only across the domain's
    // boundary (where that cell's polynomial is the one that extrapolates).
    auto accept = [&](const IVec3& c, const Vec3& t, bool extrapolate)
    {
        for (int a = 0; a < 3; ++a)
        {
            if (t[a] < -margin && !(extrapolate && c[a] == 0))
                return false;
            if (t[a] > 1.0 + margin && !(extrapolate && c[a] == n[a] - 1))
                return false;
        }
        return true;
    };

    auto tryCell = [&](const IVec3& c, bool extrapolate)
    {
        Vec3 t;
        double residual = 0.0;
        int iterations = 0;
        const double range = extrapolate ? 1e6 : 2.0;
        Newton outcome;
        if (grid.isCubic())
        {
            const CubicCell cubic = grid.cubicCell(c);
            auto f = [&](const Vec3& u, Mat3& j) { return cubic.evaluate(u, j); };
            outcome = solveCell(f, p, tol, options.maxIterations, -range, 1.0 + range, t, residual,
                                iterations);
        }
        else
        {
            const Coefficients coeff = grid.cell(c.x, c.y, c.z).coefficients();
            auto f = [&](const Vec3& u, Mat3& j)
            {
                j = coeff.jacobian(u);
                return coeff.evaluate(u);
            };
            outcome = solveCell(f, p, tol, options.maxIterations, -range, 1.0 + range, t, residual,
                                iterations);
        }
        if (outcome != Newton::Converged)
        {
            sawFailure = true;
            return false;
        }
        if (!accept(c, t, extrapolate))
            return false;
        result.status = InverseStatus::Converged;
        result.cell = c;
        result.local = grid.domain().fromUnit((Vec3(c) + t) / Vec3(n));
        result.residual = residual;
        result.iterations = iterations;
        return true;
    };

    const double boxMargin = 1e-9 * size;
    std::vector<std::pair<double, IVec3>> boundary;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i)
            {
                const IVec3 c(i, j, k);
                // The box that holds the cell's image: its corners (trilinear) or the Bezier
                // points of its cubic (CubicCell::bounds).
                Box b = Box::empty();
                if (grid.isCubic())
                    grid.cubicCell(c).bounds(Vec3(0.0), Vec3(1.0), b);
                else
                    for (int m = 0; m < 8; ++m)
                        b.expand(grid.point(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1)));
                if (b.contains(p, boxMargin) && tryCell(c, false))
                    return result;
                const bool onBoundary =
                    i == 0 || j == 0 || k == 0 || i == n.x - 1 || j == n.y - 1 || k == n.z - 1;
                if (onBoundary && options.allowExtrapolation)
                {
                    const Vec3 d = glm::max(glm::max(b.min - p, p - b.max), Vec3(0.0));
                    boundary.emplace_back(glm::length(d), c);
                }
            }

    // Outside every cell of the domain: the boundary cells extrapolate, nearest first.
    std::sort(boundary.begin(), boundary.end(),
              [](const std::pair<double, IVec3>& a, const std::pair<double, IVec3>& b)
              { return a.first < b.first; });
    const std::size_t tries = std::min<std::size_t>(boundary.size(), 27);
    for (std::size_t m = 0; m < tries; ++m)
        if (tryCell(boundary[m].second, true))
            return result;

    result.status = sawFailure ? InverseStatus::NotConverged : InverseStatus::OutOfReach;
    return result;
}

} // namespace math
} // namespace osgTrilinear
