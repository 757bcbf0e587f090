// SPDX-License-Identifier: MIT
#include "GridBatch.h"

#include <algorithm>
#include <cstdint>
#include <vector>

// The AVX2 path, chosen at run time, on x86-64 with GCC or Clang.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define OSGTRILINEAR_GRID_AVX2 1
#else
#define OSGTRILINEAR_GRID_AVX2 0
#endif

namespace osgTrilinear
{
namespace math
{
namespace batch
{

// The cell comes from clamping s to [0, n-1] and then truncating: the same cell as
// floor-then-clamp (trunc and floor agree on [0, n-1]; NaN clamps to 0 as in Grid::locate()),
// without a call to floor() (a libm call on baseline x86-64) or an out-of-range conversion.
// Both paths compute the same nested lerps in the same order, so they agree bit for bit; they
// differ from Grid::evaluateUnit() only in how s is rounded (one scale multiply).
void evaluateScalar(const TrilinearLayout& g, const Vec3* in, Vec3* out, std::size_t count)
{
    const double lx = g.lo.x, ly = g.lo.y, lz = g.lo.z;
    const double kx = g.scale.x, ky = g.scale.y, kz = g.scale.z;
    const double mx = g.maxCell.x, my = g.maxCell.y, mz = g.maxCell.z;
    const std::size_t sy = g.sy, sz = g.sz;
    const double* pts = &g.points->x;
    for (std::size_t n = 0; n < count; ++n)
    {
        const double sx = (in[n].x - lx) * kx, syy = (in[n].y - ly) * ky, szz = (in[n].z - lz) * kz;
        const int ix = int(sx > 0.0 ? (sx < mx ? sx : mx) : 0.0);
        const int iy = int(syy > 0.0 ? (syy < my ? syy : my) : 0.0);
        const int iz = int(szz > 0.0 ? (szz < mz ? szz : mz) : 0.0);
        const double tx = sx - double(ix), ty = syy - double(iy), tz = szz - double(iz);
        const double* p0 =
            pts + 3 * (std::size_t(ix) + sy * std::size_t(iy) + sz * std::size_t(iz));
        const double* p1 = p0 + 3 * sy;
        const double* p2 = p0 + 3 * sz;
        const double* p3 = p2 + 3 * sy;
        double r[3];
        for (int c = 0; c < 3; ++c)
        {
            const double a = p0[c] + (p0[c + 3] - p0[c]) * tx, b = p1[c] + (p1[c + 3] - p1[c]) * tx;
            const double d = p2[c] + (p2[c + 3] - p2[c]) * tx, e = p3[c] + (p3[c + 3] - p3[c]) * tx;
            const double ab = a + (b - a) * ty, de = d + (e - d) * ty;
            r[c] = ab + (de - ab) * tz;
        }
        out[n] = Vec3(r[0], r[1], r[2]);
    }
}

#if OSGTRILINEAR_GRID_AVX2

bool avx2Available()
{
    return __builtin_cpu_supports("avx2");
}

namespace
{

// The control points are copied into 32-byte slots, each with its difference to the next point
// along x, so a corner pair is two aligned loads and one x-lerp is a multiply and an add.
__attribute__((target("avx2"))) const __m256d* copySlots(const TrilinearLayout& g,
                                                         std::vector<double>& storage)
{
    storage.assign(8 * g.pointCount + 4, 0.0);
    double* slots = reinterpret_cast<double*>(
        (reinterpret_cast<std::uintptr_t>(storage.data()) + 31) & ~std::uintptr_t(31));
    for (int k = 0; k <= g.res.z; ++k)
        for (int j = 0; j <= g.res.y; ++j)
            for (int i = 0; i <= g.res.x; ++i)
            {
                const std::size_t n =
                    std::size_t(i) + g.sy * std::size_t(j) + g.sz * std::size_t(k);
                const Vec3& p = g.points[n];
                const Vec3 d = i < g.res.x ? g.points[n + 1] - p : Vec3(0.0);
                _mm256_store_pd(slots + 8 * n, _mm256_setr_pd(p.x, p.y, p.z, 0.0));
                _mm256_store_pd(slots + 8 * n + 4, _mm256_setr_pd(d.x, d.y, d.z, 0.0));
            }
    return reinterpret_cast<const __m256d*>(slots);
}

constexpr std::size_t Block = 16;

// The cells and coordinates of a block of points.
struct BlockCells
{
    alignas(32) double tx[Block], ty[Block], tz[Block];
    alignas(16) std::uint32_t cell[Block];
};

// Cells and coordinates of the m <= Block points at q (x y z x y z ...), four at a time, the
// rest one by one as in evaluateScalar().
__attribute__((target("avx2"))) void locateBlock(const TrilinearLayout& g, const double* q,
                                                 std::size_t m, BlockCells& b)
{
    const __m256d zero = _mm256_setzero_pd();
    const __m256d lo4x = _mm256_set1_pd(g.lo.x), lo4y = _mm256_set1_pd(g.lo.y),
                  lo4z = _mm256_set1_pd(g.lo.z);
    const __m256d k4x = _mm256_set1_pd(g.scale.x), k4y = _mm256_set1_pd(g.scale.y),
                  k4z = _mm256_set1_pd(g.scale.z);
    const __m256d m4x = _mm256_set1_pd(g.maxCell.x), m4y = _mm256_set1_pd(g.maxCell.y),
                  m4z = _mm256_set1_pd(g.maxCell.z);
    const __m128i vsy = _mm_set1_epi32(int(g.sy)), vsz = _mm_set1_epi32(int(g.sz));
    std::size_t n = 0;
    for (; n + 4 <= m; n += 4, q += 12)
    {
        // Four points x0 y0 z0 x1 y1 z1 ... into x, y and z vectors.
        const __m256d a =
            _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q)), _mm_loadu_pd(q + 6), 1);
        const __m256d bb = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q + 2)),
                                                _mm_loadu_pd(q + 8), 1);
        const __m256d c = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q + 4)),
                                               _mm_loadu_pd(q + 10), 1);
        const __m256d sX = _mm256_mul_pd(_mm256_sub_pd(_mm256_shuffle_pd(a, bb, 0xA), lo4x), k4x);
        const __m256d sY = _mm256_mul_pd(_mm256_sub_pd(_mm256_shuffle_pd(a, c, 0x5), lo4y), k4y);
        const __m256d sZ = _mm256_mul_pd(_mm256_sub_pd(_mm256_shuffle_pd(bb, c, 0xA), lo4z), k4z);
        // max(s, 0) gives 0 for NaN, like the scalar clamp.
        const __m128i iX = _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(sX, zero), m4x));
        const __m128i iY = _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(sY, zero), m4y));
        const __m128i iZ = _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(sZ, zero), m4z));
        _mm256_store_pd(b.tx + n, _mm256_sub_pd(sX, _mm256_cvtepi32_pd(iX)));
        _mm256_store_pd(b.ty + n, _mm256_sub_pd(sY, _mm256_cvtepi32_pd(iY)));
        _mm256_store_pd(b.tz + n, _mm256_sub_pd(sZ, _mm256_cvtepi32_pd(iZ)));
        _mm_store_si128(
            reinterpret_cast<__m128i*>(b.cell + n),
            _mm_add_epi32(iX, _mm_add_epi32(_mm_mullo_epi32(iY, vsy), _mm_mullo_epi32(iZ, vsz))));
    }
    const double mx = g.maxCell.x, my = g.maxCell.y, mz = g.maxCell.z;
    for (; n < m; ++n, q += 3)
    {
        const double sx = (q[0] - g.lo.x) * g.scale.x, syy = (q[1] - g.lo.y) * g.scale.y,
                     szz = (q[2] - g.lo.z) * g.scale.z;
        const int ix = int(sx > 0.0 ? (sx < mx ? sx : mx) : 0.0);
        const int iy = int(syy > 0.0 ? (syy < my ? syy : my) : 0.0);
        const int iz = int(szz > 0.0 ? (szz < mz ? szz : mz) : 0.0);
        b.tx[n] = sx - double(ix);
        b.ty[n] = syy - double(iy);
        b.tz[n] = szz - double(iz);
        b.cell[n] =
            std::uint32_t(std::size_t(ix) + g.sy * std::size_t(iy) + g.sz * std::size_t(iz));
    }
}

// The nested lerps of the m located points of a block into out.
__attribute__((target("avx2"))) void interpolateBlock(const TrilinearLayout& g,
                                                      const __m256d* cells, const BlockCells& b,
                                                      std::size_t m, Vec3* out)
{
    const std::size_t ry = 2 * g.sy, rz = 2 * g.sz; // row and layer strides in slots
    for (std::size_t n = 0; n < m; ++n)
    {
        const __m256d* p0 = cells + 2 * std::size_t(b.cell[n]);
        const __m256d* p1 = p0 + ry;
        const __m256d* p2 = p0 + rz;
        const __m256d* p3 = p2 + ry;
        const __m256d wx = _mm256_broadcast_sd(b.tx + n);
        const __m256d wy = _mm256_broadcast_sd(b.ty + n);
        const __m256d wz = _mm256_broadcast_sd(b.tz + n);
        // x-lerps: slot [0] is the point, slot [1] its difference to the next one.
        const __m256d a = _mm256_add_pd(p0[0], _mm256_mul_pd(p0[1], wx));
        const __m256d bb = _mm256_add_pd(p1[0], _mm256_mul_pd(p1[1], wx));
        const __m256d d = _mm256_add_pd(p2[0], _mm256_mul_pd(p2[1], wx));
        const __m256d e = _mm256_add_pd(p3[0], _mm256_mul_pd(p3[1], wx));
        const __m256d ab = _mm256_add_pd(a, _mm256_mul_pd(_mm256_sub_pd(bb, a), wy));
        const __m256d de = _mm256_add_pd(d, _mm256_mul_pd(_mm256_sub_pd(e, d), wy));
        const __m256d r = _mm256_add_pd(ab, _mm256_mul_pd(_mm256_sub_pd(de, ab), wz));
        double* o = &out[n].x;
        _mm_storeu_pd(o, _mm256_castpd256_pd128(r));
        _mm_store_sd(o + 2, _mm256_extractf128_pd(r, 1));
    }
}

} // namespace

// Points go in blocks: first the cells and coordinates of 16 points, four at a time, then the
// interpolation, whose loads then no longer wait on the cell arithmetic of the same point.
// Reading a block before writing it keeps in == out working.
__attribute__((target("avx2"))) void evaluateAVX2(const TrilinearLayout& g, const Vec3* in,
                                                  Vec3* out, std::size_t count)
{
    std::vector<double> storage;
    const __m256d* cells = copySlots(g, storage);
    BlockCells block;
    for (std::size_t first = 0; first < count; first += Block)
    {
        const std::size_t m = std::min(Block, count - first);
        locateBlock(g, &in[first].x, m, block);
        interpolateBlock(g, cells, block, m, out + first);
    }
}

#else

bool avx2Available()
{
    return false;
}

void evaluateAVX2(const TrilinearLayout& g, const Vec3* in, Vec3* out, std::size_t count)
{
    evaluateScalar(g, in, out, count);
}

#endif

} // namespace batch
} // namespace math
} // namespace osgTrilinear
