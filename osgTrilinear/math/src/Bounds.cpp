// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Bounds>

#include <algorithm>
#include <cmath>

namespace osgTrilinear
{
namespace math
{

Box imageBounds(const Grid& grid, const Box& local)
{
    Box result = Box::empty();
    if (local.isEmpty() || !isFinite(local.min) || !isFinite(local.max))
        return result;
    const IVec3 n = grid.resolution();
    const Box& domain = grid.domain();
    const Vec3 lo = domain.toUnit(local.min) * Vec3(n), hi = domain.toUnit(local.max) * Vec3(n);

    // The cell range the box touches, per axis, and the box's cut positions in cell units.
    IVec3 first, last;
    for (int a = 0; a < 3; ++a)
    {
        first[a] = int(std::clamp(std::floor(lo[a]), 0.0, double(n[a] - 1)));
        last[a] = int(std::clamp(std::floor(hi[a]), 0.0, double(n[a] - 1)));
    }
    for (int k = first.z; k <= last.z; ++k)
        for (int j = first.y; j <= last.y; ++j)
            for (int i = first.x; i <= last.x; ++i)
            {
                const IVec3 c(i, j, k);
                Vec3 t0, t1;
                for (int a = 0; a < 3; ++a)
                {
                    // Interior cells clip the box to [c, c+1]; boundary cells extend outwards.
                    const double cellLo = c[a] == 0 ? -HUGE_VAL : double(c[a]);
                    const double cellHi = c[a] == n[a] - 1 ? HUGE_VAL : double(c[a] + 1);
                    t0[a] = std::max(lo[a], cellLo) - c[a];
                    t1[a] = std::min(hi[a], cellHi) - c[a];
                }
                if (grid.isCubic())
                {
                    // The tensor Bezier points of the piece (CubicCell::bounds: a proof).
                    grid.cubicCell(c).bounds(t0, t1, result);
                    continue;
                }
                const Coefficients coeff = grid.cell(i, j, k).coefficients();
                for (int m = 0; m < 8; ++m)
                {
                    const Vec3 t((m & 1) ? t1.x : t0.x, (m & 2) ? t1.y : t0.y,
                                 (m & 4) ? t1.z : t0.z);
                    result.expand(coeff.evaluate(t));
                }
            }
    return result;
}

} // namespace math
} // namespace osgTrilinear
