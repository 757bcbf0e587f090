#include <osgTrilinear/math/Grid>

#include <algorithm>
#include <cstdint>
#include <sstream>

// The batch evaluate() has an AVX2 path, chosen at run time, on x86-64 with GCC or Clang.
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

namespace
{

// Cell index along one axis and the coordinate within it; NaN goes to cell 0 (no UB).
inline int locateAxis(double u, int n, double& t)
{
    const double s = u * double(n);
    double f = std::floor(s);
    if (!(f >= 0.0))
        f = 0.0;
    if (f > double(n - 1))
        f = double(n - 1);
    t = s - f;
    return int(f);
}

inline Vec3 lerp(const Vec3& a, const Vec3& b, double t)
{
    return a + (b - a) * t;
}

} // namespace

Grid::Grid()
{
    resetToIdentity();
}

Status Grid::checkResolution(const IVec3& res)
{
    if (res.x < 1 || res.y < 1 || res.z < 1)
    {
        std::ostringstream msg;
        msg << "grid resolution " << res.x << "x" << res.y << "x" << res.z
            << " has an axis below 1";
        return Status::error(msg.str());
    }
    if (res.x > MaxResolutionPerAxis || res.y > MaxResolutionPerAxis ||
        res.z > MaxResolutionPerAxis)
    {
        std::ostringstream msg;
        msg << "grid resolution " << res.x << "x" << res.y << "x" << res.z << " exceeds the cap of "
            << MaxResolutionPerAxis << " cells per axis";
        return Status::error(msg.str());
    }
    // At most 1025^3 here, which fits std::size_t comfortably.
    const std::size_t count =
        std::size_t(res.x + 1) * std::size_t(res.y + 1) * std::size_t(res.z + 1);
    if (count > MaxControlPoints)
    {
        std::ostringstream msg;
        msg << "grid resolution " << res.x << "x" << res.y << "x" << res.z << " needs " << count
            << " control points, more than the cap of " << MaxControlPoints;
        return Status::error(msg.str());
    }
    return Status();
}

Status Grid::create(const IVec3& res, const Box& domain, Grid& out)
{
    if (Status s = checkResolution(res); !s)
        return s;
    if (Status s = domain.checkDomain(); !s)
        return s;
    out._res = res;
    out._domain = domain;
    out._interp = Interpolation::Trilinear;
    out.resetToIdentity();
    return Status();
}

Status Grid::fromCuboid(const Cuboid& cuboid, const Box& domain, Grid& out)
{
    if (Status s = cuboid.check(); !s)
        return s;
    if (Status s = domain.checkDomain(); !s)
        return s;
    out._res = IVec3(1);
    out._domain = domain;
    out._interp = Interpolation::Trilinear;
    out._points.assign(cuboid.corners().begin(), cuboid.corners().end());
    return Status();
}

Status Grid::sample(const IVec3& res, const Box& domain, const Function& f, Grid& out)
{
    if (!f)
        return Status::error("no function to sample");
    Grid g;
    if (Status s = create(res, domain, g); !s)
        return s;
    for (Vec3& p : g._points)
    {
        const Vec3 q = p;
        p = f(q);
        if (!isInRange(p))
        {
            std::ostringstream msg;
            msg << "sampled function is " << (isFinite(p) ? "beyond +-1e30" : "not finite")
                << " at (" << q.x << ", " << q.y << ", " << q.z << ")";
            return Status::error(msg.str());
        }
    }
    out = std::move(g);
    return Status();
}

Status Grid::sample(const IVec3& res, const Box& domain, const Function& f, Interpolation kind,
                    Grid& out)
{
    Grid g;
    if (Status s = sample(res, domain, f, g); !s)
        return s;
    if (kind == Interpolation::CubicBSpline)
        fitCubicBSpline(res, g._points.data());
    g._interp = kind;
    out = std::move(g);
    return Status();
}

Status Grid::setDomain(const Box& domain)
{
    if (Status s = domain.checkDomain(); !s)
        return s;
    _domain = domain;
    return Status();
}

Status Grid::setResolution(const IVec3& res)
{
    if (Status s = checkResolution(res); !s)
        return s;
    _res = res;
    resetToIdentity();
    return Status();
}

void Grid::resetToIdentity()
{
    _points.resize(std::size_t(_res.x + 1) * std::size_t(_res.y + 1) * std::size_t(_res.z + 1));
    for (int k = 0; k <= _res.z; ++k)
        for (int j = 0; j <= _res.y; ++j)
            for (int i = 0; i <= _res.x; ++i)
                _points[index(i, j, k)] = latticePoint(i, j, k);
}

bool Grid::isIdentity(double relativeTolerance) const
{
    const double tolerance = relativeTolerance * _domain.diagonal();
    for (int k = 0; k <= _res.z; ++k)
        for (int j = 0; j <= _res.y; ++j)
            for (int i = 0; i <= _res.x; ++i)
                if (glm::length(_points[index(i, j, k)] - latticePoint(i, j, k)) > tolerance)
                    return false;
    return true;
}

Vec3 Grid::extendedPoint(int i, int j, int k) const
{
    // One axis at a time: a ghost of a ghost is the tensor-product extension.
    if (i < 0)
        return 2.0 * extendedPoint(0, j, k) - extendedPoint(1, j, k);
    if (i > _res.x)
        return 2.0 * extendedPoint(_res.x, j, k) - extendedPoint(_res.x - 1, j, k);
    if (j < 0)
        return 2.0 * extendedPoint(i, 0, k) - extendedPoint(i, 1, k);
    if (j > _res.y)
        return 2.0 * extendedPoint(i, _res.y, k) - extendedPoint(i, _res.y - 1, k);
    if (k < 0)
        return 2.0 * extendedPoint(i, j, 0) - extendedPoint(i, j, 1);
    if (k > _res.z)
        return 2.0 * extendedPoint(i, j, _res.z) - extendedPoint(i, j, _res.z - 1);
    return point(i, j, k);
}

Vec3 Grid::latticePoint(int i, int j, int k) const
{
    return _domain.fromUnit(Vec3(double(i) / _res.x, double(j) / _res.y, double(k) / _res.z));
}

Status Grid::setPoint(int i, int j, int k, const Vec3& p)
{
    if (!isValidIndex(i, j, k))
    {
        std::ostringstream msg;
        msg << "control point (" << i << ", " << j << ", " << k << ") is outside the " << _res.x + 1
            << "x" << _res.y + 1 << "x" << _res.z + 1 << " lattice";
        return Status::error(msg.str());
    }
    if (!isFinite(p))
        return Status::error("control point is not finite");
    if (!isInRange(p))
        return Status::error("control point is beyond +-1e30 (math::MaxCoordinate)");
    _points[index(i, j, k)] = p;
    return Status();
}

Status Grid::setPoints(const std::vector<Vec3>& points)
{
    if (points.size() != _points.size())
    {
        std::ostringstream msg;
        msg << "got " << points.size() << " control points, the resolution needs "
            << _points.size();
        return Status::error(msg.str());
    }
    for (const Vec3& p : points)
        if (!isFinite(p))
            return Status::error("a control point is not finite");
        else if (!isInRange(p))
            return Status::error("a control point is beyond +-1e30 (math::MaxCoordinate)");
    _points = points;
    return Status();
}

Cuboid Grid::cell(int i, int j, int k) const
{
    Cuboid::Corners c;
    for (int n = 0; n < 8; ++n)
        c[n] = point(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
    return Cuboid(c);
}

void Grid::locate(const Vec3& u, IVec3& c, Vec3& t) const
{
    c.x = locateAxis(u.x, _res.x, t.x);
    c.y = locateAxis(u.y, _res.y, t.y);
    c.z = locateAxis(u.z, _res.z, t.z);
}

CubicCell Grid::cubicCell(const IVec3& c) const
{
    return CubicCell::gather(*this, c, isCubic() ? _interp : Interpolation::CubicBSpline);
}

Vec3 Grid::evaluateUnit(const Vec3& u) const
{
    IVec3 c;
    Vec3 t;
    locate(u, c, t);
    if (isCubic())
        return cubicCell(c).evaluate(t);
    // The trilinear polynomial of the cell as nested lerps: the same map as the direct form.
    const std::size_t sx = 1, sy = std::size_t(_res.x + 1), sz = sy * std::size_t(_res.y + 1);
    const Vec3* p = _points.data() + index(c.x, c.y, c.z);
    const Vec3 a = lerp(p[0], p[sx], t.x), b = lerp(p[sy], p[sy + sx], t.x);
    const Vec3 d = lerp(p[sz], p[sz + sx], t.x), e = lerp(p[sz + sy], p[sz + sy + sx], t.x);
    return lerp(lerp(a, b, t.y), lerp(d, e, t.y), t.z);
}

void Grid::evaluate(const Vec3* in, Vec3* out, std::size_t count) const
{
    // The cell comes from clamping s to [0, n-1] and then truncating: the same cell as
    // floor-then-clamp (trunc and floor agree on [0, n-1]; NaN clamps to 0 as in locate()),
    // without a call to floor() (a libm call on baseline x86-64) or an out-of-range conversion.
    // Both paths below compute the same nested lerps in the same order, so they agree bit for
    // bit; they differ from evaluateUnit() only in how s is rounded (one scale multiply).
    const double lx = _domain.min.x, ly = _domain.min.y, lz = _domain.min.z;
    const Vec3 scale = Vec3(_res) / _domain.size();
    const double kx = scale.x, ky = scale.y, kz = scale.z;
    const double mx = _res.x - 1, my = _res.y - 1, mz = _res.z - 1;
    const std::size_t sy = std::size_t(_res.x + 1), sz = sy * std::size_t(_res.y + 1);
    if (isCubic())
    {
        // Consecutive points often share a cell: its taps are gathered once for a run.
        IVec3 current(-1);
        CubicCell cell;
        for (std::size_t n = 0; n < count; ++n)
        {
            IVec3 c;
            Vec3 t;
            locate(_domain.toUnit(in[n]), c, t);
            if (c != current)
            {
                cell = cubicCell(c);
                current = c;
            }
            out[n] = cell.evaluate(t);
        }
        return;
    }

#if OSGTRILINEAR_GRID_AVX2
    // Large batches on AVX2: the control points are copied into 32-byte slots, each with its
    // difference to the next point along x, so a corner pair is two aligned loads and one
    // x-lerp is a multiply and an add. Points go in blocks: first the cells and coordinates of
    // 16 points, four at a time, then the interpolation, whose loads then no longer wait on
    // the cell arithmetic of the same point. Reading a block before writing it keeps in == out
    // working.
    if (count >= 4 * _points.size() && __builtin_cpu_supports("avx2"))
    {
        auto kernel = [&]() __attribute__((target("avx2")))
        {
            std::vector<double> storage(8 * _points.size() + 4);
            double* slots = reinterpret_cast<double*>(
                (reinterpret_cast<std::uintptr_t>(storage.data()) + 31) & ~std::uintptr_t(31));
            for (int k = 0; k <= _res.z; ++k)
                for (int j = 0; j <= _res.y; ++j)
                    for (int i = 0; i <= _res.x; ++i)
                    {
                        const std::size_t n = index(i, j, k);
                        const Vec3& p = _points[n];
                        const Vec3 d = i < _res.x ? _points[n + 1] - p : Vec3(0.0);
                        _mm256_store_pd(slots + 8 * n, _mm256_setr_pd(p.x, p.y, p.z, 0.0));
                        _mm256_store_pd(slots + 8 * n + 4, _mm256_setr_pd(d.x, d.y, d.z, 0.0));
                    }
            const __m256d* cells = reinterpret_cast<const __m256d*>(slots);
            const std::size_t ry = 2 * sy, rz = 2 * sz; // row and layer strides in slots

            const __m256d zero = _mm256_setzero_pd();
            const __m256d lo4x = _mm256_set1_pd(lx), lo4y = _mm256_set1_pd(ly),
                          lo4z = _mm256_set1_pd(lz);
            const __m256d k4x = _mm256_set1_pd(kx), k4y = _mm256_set1_pd(ky),
                          k4z = _mm256_set1_pd(kz);
            const __m256d m4x = _mm256_set1_pd(mx), m4y = _mm256_set1_pd(my),
                          m4z = _mm256_set1_pd(mz);
            const __m128i vsy = _mm_set1_epi32(int(sy)), vsz = _mm_set1_epi32(int(sz));

            constexpr std::size_t Block = 16;
            alignas(32) double tx[Block], ty[Block], tz[Block];
            alignas(16) std::uint32_t cell[Block];
            for (std::size_t first = 0; first < count; first += Block)
            {
                const std::size_t m = std::min(Block, count - first);
                const double* q = &in[first].x;
                std::size_t n = 0;
                for (; n + 4 <= m; n += 4, q += 12)
                {
                    // Four points x0 y0 z0 x1 y1 z1 ... into x, y and z vectors.
                    const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(q)),
                                                           _mm_loadu_pd(q + 6), 1);
                    const __m256d b = _mm256_insertf128_pd(
                        _mm256_castpd128_pd256(_mm_loadu_pd(q + 2)), _mm_loadu_pd(q + 8), 1);
                    const __m256d c = _mm256_insertf128_pd(
                        _mm256_castpd128_pd256(_mm_loadu_pd(q + 4)), _mm_loadu_pd(q + 10), 1);
                    const __m256d sX =
                        _mm256_mul_pd(_mm256_sub_pd(_mm256_shuffle_pd(a, b, 0xA), lo4x), k4x);
                    const __m256d sY =
                        _mm256_mul_pd(_mm256_sub_pd(_mm256_shuffle_pd(a, c, 0x5), lo4y), k4y);
                    const __m256d sZ =
                        _mm256_mul_pd(_mm256_sub_pd(_mm256_shuffle_pd(b, c, 0xA), lo4z), k4z);
                    // max(s, 0) gives 0 for NaN, like the scalar clamp.
                    const __m128i iX =
                        _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(sX, zero), m4x));
                    const __m128i iY =
                        _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(sY, zero), m4y));
                    const __m128i iZ =
                        _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_max_pd(sZ, zero), m4z));
                    _mm256_store_pd(tx + n, _mm256_sub_pd(sX, _mm256_cvtepi32_pd(iX)));
                    _mm256_store_pd(ty + n, _mm256_sub_pd(sY, _mm256_cvtepi32_pd(iY)));
                    _mm256_store_pd(tz + n, _mm256_sub_pd(sZ, _mm256_cvtepi32_pd(iZ)));
                    _mm_store_si128(reinterpret_cast<__m128i*>(cell + n),
                                    _mm_add_epi32(iX, _mm_add_epi32(_mm_mullo_epi32(iY, vsy),
                                                                    _mm_mullo_epi32(iZ, vsz))));
                }
                for (; n < m; ++n, q += 3)
                {
                    const double sx = (q[0] - lx) * kx, syy = (q[1] - ly) * ky,
                                 szz = (q[2] - lz) * kz;
                    const int ix = int(sx > 0.0 ? (sx < mx ? sx : mx) : 0.0);
                    const int iy = int(syy > 0.0 ? (syy < my ? syy : my) : 0.0);
                    const int iz = int(szz > 0.0 ? (szz < mz ? szz : mz) : 0.0);
                    tx[n] = sx - double(ix);
                    ty[n] = syy - double(iy);
                    tz[n] = szz - double(iz);
                    cell[n] = std::uint32_t(std::size_t(ix) + sy * std::size_t(iy) +
                                            sz * std::size_t(iz));
                }
                for (n = 0; n < m; ++n)
                {
                    const __m256d* p0 = cells + 2 * std::size_t(cell[n]);
                    const __m256d* p1 = p0 + ry;
                    const __m256d* p2 = p0 + rz;
                    const __m256d* p3 = p2 + ry;
                    const __m256d wx = _mm256_broadcast_sd(tx + n);
                    const __m256d wy = _mm256_broadcast_sd(ty + n);
                    const __m256d wz = _mm256_broadcast_sd(tz + n);
                    // x-lerps: slot [0] is the point, slot [1] its difference to the next one.
                    const __m256d a = _mm256_add_pd(p0[0], _mm256_mul_pd(p0[1], wx));
                    const __m256d b = _mm256_add_pd(p1[0], _mm256_mul_pd(p1[1], wx));
                    const __m256d d = _mm256_add_pd(p2[0], _mm256_mul_pd(p2[1], wx));
                    const __m256d e = _mm256_add_pd(p3[0], _mm256_mul_pd(p3[1], wx));
                    const __m256d ab = _mm256_add_pd(a, _mm256_mul_pd(_mm256_sub_pd(b, a), wy));
                    const __m256d de = _mm256_add_pd(d, _mm256_mul_pd(_mm256_sub_pd(e, d), wy));
                    const __m256d r = _mm256_add_pd(ab, _mm256_mul_pd(_mm256_sub_pd(de, ab), wz));
                    double* o = &out[first + n].x;
                    _mm_storeu_pd(o, _mm256_castpd256_pd128(r));
                    _mm_store_sd(o + 2, _mm256_extractf128_pd(r, 1));
                }
            }
        };
        kernel();
        return;
    }
#endif

    const double* pts = &_points.data()->x;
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

Mat3 Grid::jacobian(const Vec3& q) const
{
    IVec3 c;
    Vec3 t;
    locate(_domain.toUnit(q), c, t);
    const Mat3 ju = isCubic() ? cubicCell(c).jacobian(t) : cell(c.x, c.y, c.z).jacobian(t);
    // du_cell/dq = n / extent per axis: scale column a by that factor.
    const Vec3 s = Vec3(_res) / _domain.size();
    return Mat3(ju[0] * s.x, ju[1] * s.y, ju[2] * s.z);
}

Box Grid::pointBounds() const
{
    Box b = Box::empty();
    for (const Vec3& p : _points)
        b.expand(p);
    return b;
}

Box Grid::bounds() const
{
    if (_interp != Interpolation::CatmullRom)
        return pointBounds();
    Box b = Box::empty();
    for (int k = 0; k < _res.z; ++k)
        for (int j = 0; j < _res.y; ++j)
            for (int i = 0; i < _res.x; ++i)
                cubicCell(IVec3(i, j, k)).bounds(Vec3(0.0), Vec3(1.0), b);
    return b;
}

double Grid::size() const
{
    const Vec3 e = pointBounds().size();
    return std::max({e.x, e.y, e.z});
}

bool Grid::isAffine(double relativeTolerance, Mat4* matrix) const
{
    // The affine map through the origin node and the three axis-end nodes, in local space.
    const Vec3 p0 = point(0, 0, 0);
    const Vec3 ex = (point(_res.x, 0, 0) - p0) / _domain.size().x;
    const Vec3 ey = (point(0, _res.y, 0) - p0) / _domain.size().y;
    const Vec3 ez = (point(0, 0, _res.z) - p0) / _domain.size().z;
    Mat4 m(glm::dvec4(ex, 0.0), glm::dvec4(ey, 0.0), glm::dvec4(ez, 0.0), glm::dvec4(0, 0, 0, 1));
    m[3] = glm::dvec4(p0 - Mat3(m) * _domain.min, 1.0);
    const double tol = relativeTolerance * size();
    for (int k = 0; k <= _res.z; ++k)
        for (int j = 0; j <= _res.y; ++j)
            for (int i = 0; i <= _res.x; ++i)
                if (glm::length(transformPoint(m, latticePoint(i, j, k)) - point(i, j, k)) > tol)
                    return false;
    if (matrix)
        *matrix = m;
    return true;
}

Status Grid::refine(const IVec3& factors, Grid& out) const
{
    if (factors.x < 1 || factors.y < 1 || factors.z < 1)
        return Status::error("refinement factors must be at least 1");
    const glm::i64vec3 wide = glm::i64vec3(_res) * glm::i64vec3(factors);
    if (wide.x > MaxResolutionPerAxis || wide.y > MaxResolutionPerAxis ||
        wide.z > MaxResolutionPerAxis)
        return Status::error("refined resolution exceeds the cap of " +
                             std::to_string(MaxResolutionPerAxis) + " cells per axis");
    const IVec3 res = _res * factors;
    Grid g;
    if (Status s = create(res, _domain, g); !s)
        return s;
    if (isCubic())
    {
        // Each new node in the cubic cell that holds it (no extrapolation): trilinear result.
        for (int k = 0; k <= res.z; ++k)
            for (int j = 0; j <= res.y; ++j)
                for (int i = 0; i <= res.x; ++i)
                {
                    const IVec3 idx(i, j, k), c = glm::min(idx / factors, _res - 1);
                    const Vec3 t = Vec3(idx - c * factors) / Vec3(factors);
                    g._points[g.index(i, j, k)] = cubicCell(c).evaluate(t);
                }
        out = std::move(g);
        return Status();
    }
    // Each new node is evaluated in the old cell that holds it (exact: no extrapolation), by the
    // same nested lerps as evaluateUnit(), straight on the control points.
    const std::size_t sy = std::size_t(_res.x + 1), sz = sy * std::size_t(_res.y + 1);
    Vec3* node = g._points.data();
    for (int k = 0; k <= res.z; ++k)
    {
        const int cz = std::min(k / factors.z, _res.z - 1);
        const double tz = double(k - cz * factors.z) / factors.z;
        for (int j = 0; j <= res.y; ++j)
        {
            const int cy = std::min(j / factors.y, _res.y - 1);
            const double ty = double(j - cy * factors.y) / factors.y;
            for (int i = 0; i <= res.x; ++i)
            {
                const int cx = std::min(i / factors.x, _res.x - 1);
                const double tx = double(i - cx * factors.x) / factors.x;
                const Vec3* p = _points.data() + index(cx, cy, cz);
                const Vec3 a = lerp(p[0], p[1], tx), b = lerp(p[sy], p[sy + 1], tx);
                const Vec3 d = lerp(p[sz], p[sz + 1], tx), e = lerp(p[sz + sy], p[sz + sy + 1], tx);
                *node++ = lerp(lerp(a, b, ty), lerp(d, e, ty), tz);
            }
        }
    }
    out = std::move(g);
    return Status();
}

void Grid::transform(const Mat4& m)
{
    for (Vec3& p : _points)
        p = transformPoint(m, p);
}

std::vector<IVec3> Grid::foldedCells() const
{
    std::vector<IVec3> folded;
    for (int k = 0; k < _res.z; ++k)
        for (int j = 0; j < _res.y; ++j)
            for (int i = 0; i < _res.x; ++i)
            {
                const Coefficients c = cell(i, j, k).coefficients();
                const CubicCell cubic = isCubic() ? cubicCell(IVec3(i, j, k)) : CubicCell();
                auto det = [&](const Vec3& t)
                { return glm::determinant(isCubic() ? cubic.jacobian(t) : c.jacobian(t)); };
                bool bad = !(det(Vec3(0.5)) > 0.0);
                for (int n = 0; n < 8 && !bad; ++n)
                    bad = !(det(Cuboid::unitCorner(n)) > 0.0);
                if (bad)
                    folded.emplace_back(i, j, k);
            }
    return folded;
}

} // namespace math
} // namespace osgTrilinear
