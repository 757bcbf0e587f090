// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Grid>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "GridBatch.h"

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

// Names the point, so that a caller setting many finds the bad one.
Status badPoint(const IVec3& at, const Vec3& p)
{
    std::ostringstream msg;
    msg << "control point (" << at.x << ", " << at.y << ", " << at.z << ") "
        << (isFinite(p) ? "is beyond +-1e30 (math::MaxCoordinate)" : "is not finite");
    return Status::error(msg.str());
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
    out._border = BorderRule::Linear;
    out._base = Mat4(1.0);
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
    out._border = BorderRule::Linear;
    out._base = Mat4(1.0);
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

Status Grid::sample(const IVec3& res, const Box& domain, const Function& f, Interpolation kind,
                    BorderRule rule, Grid& out)
{
    if (!isValidBorderRule(rule))
        return Status::error("unknown border rule " + std::to_string(int(rule)));
    if (rule == BorderRule::Linear || kind != Interpolation::CubicBSpline)
    {
        Grid g;
        if (Status s = sample(res, domain, f, kind, g); !s)
            return s;
        g._border = rule;
        out = std::move(g);
        return Status();
    }
    Grid g;
    if (Status s = sample(res, domain, f, g); !s)
        return s;
    // The rule is one on displacements: fit g = f - X, then add the lattice back.
    std::vector<Vec3> d(g._points.size());
    for (int k = 0; k <= res.z; ++k)
        for (int j = 0; j <= res.y; ++j)
            for (int i = 0; i <= res.x; ++i)
                d[g.index(i, j, k)] = g._points[g.index(i, j, k)] - g.latticePoint(i, j, k);
    fitCubicBSpline(res, d.data(), rule);
    for (int k = 0; k <= res.z; ++k)
        for (int j = 0; j <= res.y; ++j)
            for (int i = 0; i <= res.x; ++i)
            {
                const Vec3 p = g.latticePoint(i, j, k) + d[g.index(i, j, k)];
                if (!isInRange(p))
                    return Status::error("the fitted B-spline control points leave +-1e30");
                g._points[g.index(i, j, k)] = p;
            }
    g._interp = kind;
    g._border = rule;
    out = std::move(g);
    return Status();
}

Status Grid::blendWithIdentity(double s)
{
    if (!std::isfinite(s))
        return Status::error("the blend factor is not finite");
    std::vector<Vec3> blended(_points.size());
    for (int k = 0; k <= _res.z; ++k)
        for (int j = 0; j <= _res.y; ++j)
            for (int i = 0; i <= _res.x; ++i)
            {
                const std::size_t n = index(i, j, k);
                const Vec3 x = latticePoint(i, j, k);
                blended[n] = x + s * (_points[n] - x);
                if (!isInRange(blended[n]))
                    return badPoint(IVec3(i, j, k), blended[n]);
            }
    _points = std::move(blended);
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
    // The Clamped and Zero rules measure from the base map: lattice points are the identity
    // only when that is (what transform() did not touch).
    if (isCubic() && _border != BorderRule::Linear && _base != Mat4(1.0))
        return false;
    const double tolerance = relativeTolerance * _domain.diagonal();
    for (int k = 0; k <= _res.z; ++k)
        for (int j = 0; j <= _res.y; ++j)
            for (int i = 0; i <= _res.x; ++i)
                if (glm::length(_points[index(i, j, k)] - latticePoint(i, j, k)) > tolerance)
                    return false;
    return true;
}

Vec3 Grid::baseLatticePoint(int i, int j, int k) const
{
    return transformPoint(_base, latticePoint(i, j, k));
}

Vec3 Grid::extendedPoint(int i, int j, int k) const
{
    if (_border == BorderRule::Zero)
    {
        // Any ghost index: no displacement, whatever the other indices.
        if (!isValidIndex(i, j, k))
            return baseLatticePoint(i, j, k);
        return point(i, j, k);
    }
    if (_border == BorderRule::Clamped)
    {
        // The neighbour's point moved by the base lattice's step: D[-1] = D[0], one axis at a
        // time (a ghost of a ghost keeps the corner's displacement).
        IVec3 in(i, j, k);
        for (int a = 0; a < 3; ++a)
            in[a] = std::clamp(in[a], 0, _res[a]);
        if (in == IVec3(i, j, k))
            return point(i, j, k);
        return point(in.x, in.y, in.z) + baseLatticePoint(i, j, k) -
               baseLatticePoint(in.x, in.y, in.z);
    }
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
    if (!isInRange(p))
        return badPoint(IVec3(i, j, k), p);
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
    for (std::size_t n = 0; n < points.size(); ++n)
        if (!isInRange(points[n]))
        {
            // x fastest, as index() lays them out.
            const int nx = _res.x + 1, ny = _res.y + 1, at = int(n);
            return badPoint(IVec3(at % nx, (at / nx) % ny, at / (nx * ny)), points[n]);
        }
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
    // Trilinear: the scalar loop and the AVX2 kernel of GridBatch.cpp, which agree bit for bit.
    batch::TrilinearLayout layout;
    layout.points = _points.data();
    layout.pointCount = _points.size();
    layout.res = _res;
    layout.lo = _domain.min;
    layout.scale = Vec3(_res) / _domain.size();
    layout.maxCell = Vec3(_res - IVec3(1));
    layout.sy = std::size_t(_res.x + 1);
    layout.sz = layout.sy * std::size_t(_res.y + 1);
    // Large batches only: the kernel first copies the points into its own layout.
    if (count >= 4 * _points.size() && batch::avx2Available())
        batch::evaluateAVX2(layout, in, out, count);
    else
        batch::evaluateScalar(layout, in, out, count);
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
    if (_interp == Interpolation::CubicBSpline && _border != BorderRule::Linear)
    {
        // The weights are non-negative and sum to one over the taps, ghosts included.
        Box b = pointBounds();
        for (int k = -1; k <= _res.z + 1; ++k)
            for (int j = -1; j <= _res.y + 1; ++j)
                for (int i = -1; i <= _res.x + 1; ++i)
                    if (!isValidIndex(i, j, k))
                        b.expand(extendedPoint(i, j, k));
        return b;
    }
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
    if (isCubic() && _border != BorderRule::Linear)
    {
        // The ghosts keep (Clamped) or drop (Zero) the border's displacement: the map is
        // affine only where that is the linear extrapolation, for a constant displacement
        // (Clamped) or none (Zero).
        const Vec3 d0 =
            _border == BorderRule::Clamped ? point(0, 0, 0) - baseLatticePoint(0, 0, 0) : Vec3(0.0);
        for (int k = 0; k <= _res.z; ++k)
            for (int j = 0; j <= _res.y; ++j)
                for (int i = 0; i <= _res.x; ++i)
                    if (glm::length(point(i, j, k) - baseLatticePoint(i, j, k) - d0) > tol)
                        return false;
    }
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
    _base = m * _base;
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
