// SPDX-License-Identifier: MIT
#include "cull/FoldCheck.h"

namespace osgTrilinear
{

bool findFold(const math::Grid& grid, math::IVec3& cell)
{
    const math::IVec3 r = grid.resolution();
    const std::vector<math::Vec3>& p = grid.points();
    const auto at = [&](int i, int j, int k)
    {
        return p[std::size_t(i) +
                 std::size_t(r.x + 1) * (std::size_t(j) + std::size_t(r.y + 1) * std::size_t(k))];
    };
    double reference = 0.0;
    for (int k = 0; k < r.z; ++k)
        for (int j = 0; j < r.y; ++j)
            for (int i = 0; i < r.x; ++i)
                for (int n = 0; n < 8; ++n)
                {
                    // At corner n the Jacobian's columns are the cell's edges leaving it (the
                    // sign of each edge taken so that it points along +x, +y, +z).
                    const int ci = i + (n & 1), cj = j + ((n >> 1) & 1), ck = k + ((n >> 2) & 1);
                    const int oi = i + 1 - (n & 1), oj = j + 1 - ((n >> 1) & 1),
                              ok = k + 1 - ((n >> 2) & 1);
                    const math::Vec3 o = at(ci, cj, ck);
                    const math::Vec3 ex = (at(oi, cj, ck) - o) * double(oi - ci);
                    const math::Vec3 ey = (at(ci, oj, ck) - o) * double(oj - cj);
                    const math::Vec3 ez = (at(ci, cj, ok) - o) * double(ok - ck);
                    const double det = glm::dot(ex, glm::cross(ey, ez));
                    if (reference == 0.0)
                        reference = det;
                    if (!(det * reference > 0.0))
                    {
                        cell = math::IVec3(i, j, k);
                        return true;
                    }
                }
    return false;
}

} // namespace osgTrilinear
