// SPDX-License-Identifier: MIT
// The batch evaluation of a trilinear grid (internal): the scalar loop and, on x86-64 with GCC
// or Clang, an AVX2 kernel chosen at run time. Grid::evaluate(in, out, count) calls them.
#pragma once

#include <osgTrilinear/math/Types>

#include <cstddef>

namespace osgTrilinear
{
namespace math
{
namespace batch
{

/** What the batch loops need of a trilinear grid: its points in the grid's order (x fastest)
 *  and the map from a point to its cell. */
struct TrilinearLayout
{
    const Vec3* points = nullptr;
    std::size_t pointCount = 0;
    IVec3 res{1};
    Vec3 lo{0.0};               ///< the domain's minimum
    Vec3 scale{1.0};            ///< cells per unit along each axis: res / domain size
    Vec3 maxCell{0.0};          ///< res - 1, the last cell along each axis
    std::size_t sy = 0, sz = 0; ///< row and layer strides in points
};

/** The cells and coordinates of every point, then the nested lerps, one point at a time. */
void evaluateScalar(const TrilinearLayout& grid, const Vec3* in, Vec3* out, std::size_t count);

/** Whether evaluateAVX2() can run: compiled in and supported by this CPU. */
bool avx2Available();

/** The same as evaluateScalar(), bit for bit, with AVX2: worth it when count is several times
 *  the number of points (it first copies the points into 32-byte slots). Call it only when
 *  avx2Available(); in == out works. */
void evaluateAVX2(const TrilinearLayout& grid, const Vec3* in, Vec3* out, std::size_t count);

} // namespace batch
} // namespace math
} // namespace osgTrilinear
