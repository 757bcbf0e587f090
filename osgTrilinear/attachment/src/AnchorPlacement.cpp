// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/attachment/AnchorPlacement>
#include <osgTrilinear/attachment/AttachmentHost>

#include <osg/TriangleIndexFunctor>

#include <algorithm>
#include <cmath>
#include <limits>

namespace osgTrilinear
{
namespace placement
{

namespace
{

struct Collector
{
    std::vector<unsigned int>* out = nullptr;
    void operator()(unsigned int a, unsigned int b, unsigned int c)
    {
        if (a == b || b == c || a == c)
            return;
        out->push_back(a);
        out->push_back(b);
        out->push_back(c);
    }
};

struct Surface
{
    std::vector<osg::Vec3d> points;
    std::vector<unsigned int> triangles;
    std::size_t count() const { return triangles.size() / 3; }
    const osg::Vec3d& p(std::size_t t, int c) const { return points[triangles[3 * t + c]]; }
};

// The host's placement positions (a rig's bind pose), or its current pose when posed is true.
bool surfaceOf(osg::Geometry& host, Surface& s, bool posed = false)
{
    osg::ref_ptr<AttachmentHost> h = new AttachmentHost(&host);
    if (!(posed ? h->allPositions(s.points) : h->placementPositions(s.points)))
        return false;
    s.triangles = triangles(host);
    // Triangles referring past the vertices are dropped.
    std::vector<unsigned int> kept;
    for (std::size_t i = 0; i + 2 < s.triangles.size(); i += 3)
        if (s.triangles[i] < s.points.size() && s.triangles[i + 1] < s.points.size() &&
            s.triangles[i + 2] < s.points.size())
            kept.insert(kept.end(), s.triangles.begin() + i, s.triangles.begin() + i + 3);
    s.triangles.swap(kept);
    return !s.triangles.empty();
}

// Barycentric coordinates of q (in the triangle's plane, or projected onto it).
osg::Vec3d barycentric(const osg::Vec3d& a, const osg::Vec3d& b, const osg::Vec3d& c,
                       const osg::Vec3d& q)
{
    const osg::Vec3d v0 = b - a, v1 = c - a, v2 = q - a;
    const double d00 = v0 * v0, d01 = v0 * v1, d11 = v1 * v1, d20 = v2 * v0, d21 = v2 * v1;
    const double den = d00 * d11 - d01 * d01;
    if (!(std::fabs(den) > 0.0))
        return osg::Vec3d(1.0, 0.0, 0.0);
    const double v = (d11 * d20 - d01 * d21) / den;
    const double w = (d00 * d21 - d01 * d20) / den;
    return osg::Vec3d(1.0 - v - w, v, w);
}

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection 5.1.5).
osg::Vec3d closestOnTriangle(const osg::Vec3d& p, const osg::Vec3d& a, const osg::Vec3d& b,
                             const osg::Vec3d& c)
{
    const osg::Vec3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab * ap, d2 = ac * ap;
    if (d1 <= 0.0 && d2 <= 0.0)
        return a;
    const osg::Vec3d bp = p - b;
    const double d3 = ab * bp, d4 = ac * bp;
    if (d3 >= 0.0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        return a + ab * (d1 / (d1 - d3));
    const osg::Vec3d cp = p - c;
    const double d5 = ab * cp, d6 = ac * cp;
    if (d6 >= 0.0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double den = 1.0 / (va + vb + vc);
    return a + ab * (vb * den) + ac * (vc * den);
}

struct Hit
{
    std::size_t triangle = 0;
    osg::Vec3d point;
    bool found = false;
};

Hit nearest(const Surface& s, const osg::Vec3d& p)
{
    Hit hit;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < s.count(); ++t)
    {
        const osg::Vec3d q = closestOnTriangle(p, s.p(t, 0), s.p(t, 1), s.p(t, 2));
        const double d = (q - p).length2();
        if (d < best)
        {
            best = d;
            hit.triangle = t;
            hit.point = q;
            hit.found = true;
        }
    }
    return hit;
}

// An anchor on triangle t at point, its tangent point one tenth of the triangle's size along the
// tangent direction projected into the plane (the first edge where that vanishes).
osg::ref_ptr<Anchor> makeAnchor(const Surface& s, std::size_t t, const osg::Vec3d& point,
                                const osg::Vec3d& tangent)
{
    const osg::Vec3d &a = s.p(t, 0), &b = s.p(t, 1), &c = s.p(t, 2);
    osg::Vec3d n = (b - a) ^ (c - a);
    const double size = std::max({(b - a).length(), (c - a).length(), (c - b).length()});
    if (!(n.length() > 1e-12 * size * size))
        return nullptr;
    n.normalize();
    osg::Vec3d d = tangent - n * (tangent * n);
    if (!(d.length() > 1e-6 * tangent.length()) || !(d.length() > 0.0))
        d = b - a;
    d.normalize();
    const osg::Vec3d q = point + d * (0.1 * size);
    return new Anchor(s.triangles[3 * t], s.triangles[3 * t + 1], s.triangles[3 * t + 2],
                      barycentric(a, b, c, point), barycentric(a, b, c, q));
}

} // namespace

std::vector<unsigned int> triangles(const osg::Geometry& host)
{
    std::vector<unsigned int> out;
    osg::TriangleIndexFunctor<Collector> functor;
    functor.out = &out;
    host.accept(functor);
    return out;
}

osg::ref_ptr<Anchor> nearestPoint(osg::Geometry& host, const osg::Vec3d& point,
                                  const osg::Vec3d& tangent)
{
    Surface s;
    if (!surfaceOf(host, s))
        return nullptr;
    const Hit hit = nearest(s, point);
    return hit.found ? makeAnchor(s, hit.triangle, hit.point, tangent) : nullptr;
}

namespace
{

// The first triangle the ray from start along dir hits (both faces, beyond start).
Hit firstHit(const Surface& s, const osg::Vec3d& start, const osg::Vec3d& dir)
{
    Hit hit;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < s.count(); ++t)
    {
        // Moeller-Trumbore, both faces.
        const osg::Vec3d &a = s.p(t, 0), &b = s.p(t, 1), &c = s.p(t, 2);
        const osg::Vec3d e1 = b - a, e2 = c - a, pv = dir ^ e2;
        const double det = e1 * pv;
        if (!(std::fabs(det) > 1e-300))
            continue;
        const osg::Vec3d tv = start - a;
        const double u = (tv * pv) / det;
        if (u < 0.0 || u > 1.0)
            continue;
        const osg::Vec3d qv = tv ^ e1;
        const double v = (dir * qv) / det;
        if (v < 0.0 || u + v > 1.0)
            continue;
        const double r = (e2 * qv) / det;
        if (r >= 0.0 && r < best)
        {
            best = r;
            hit.triangle = t;
            hit.point = start + dir * r;
            hit.found = true;
        }
    }
    return hit;
}

} // namespace

osg::ref_ptr<Anchor> rayHit(osg::Geometry& host, const osg::Vec3d& start, const osg::Vec3d& end,
                            const osg::Vec3d& tangent)
{
    Surface s;
    if (!((end - start).length2() > 0.0) || !surfaceOf(host, s))
        return nullptr;
    const Hit hit = firstHit(s, start, end - start);
    return hit.found ? makeAnchor(s, hit.triangle, hit.point, tangent) : nullptr;
}

osg::ref_ptr<Anchor> rayHitWorld(osg::Geometry& host, const osg::Vec3d& start,
                                 const osg::Vec3d& end, const osg::Vec3d& tangent)
{
    const osg::MatrixList worlds = host.getWorldMatrices();
    osg::Matrixd toHost;
    if (!worlds.empty() && !toHost.invert(worlds.front()))
        return nullptr; // a singular world matrix: nothing to hit
    const osg::Vec3d a = start * toHost, b = end * toHost;
    Surface s;
    if (!((b - a).length2() > 0.0) || !surfaceOf(host, s, true))
        return nullptr;
    const Hit hit = firstHit(s, a, b - a);
    return hit.found
               ? makeAnchor(s, hit.triangle, hit.point, osg::Matrixd::transform3x3(tangent, toHost))
               : nullptr;
}

std::vector<osg::ref_ptr<Anchor>>
alongPolyline(osg::Geometry& host, const std::vector<osg::Vec3d>& polyline, unsigned int count)
{
    std::vector<osg::ref_ptr<Anchor>> anchors;
    Surface s;
    if (count == 0 || polyline.empty() || !surfaceOf(host, s))
        return anchors;
    // Resample the drawn polyline finely and project every sample onto the surface.
    double drawn = 0.0;
    for (std::size_t i = 1; i < polyline.size(); ++i)
        drawn += (polyline[i] - polyline[i - 1]).length();
    const std::size_t samples = std::min<std::size_t>(2048, 32 * std::size_t(count) + 32);
    std::vector<osg::Vec3d> line;
    if (polyline.size() == 1 || !(drawn > 0.0))
        line.push_back(polyline.front());
    else
    {
        const double step = drawn / double(samples);
        for (std::size_t i = 1; i < polyline.size(); ++i)
        {
            const osg::Vec3d a = polyline[i - 1], b = polyline[i];
            const int steps = std::max(1, int(std::ceil((b - a).length() / step)));
            for (int k = 0; k < steps; ++k)
                line.push_back(a + (b - a) * (double(k) / steps));
        }
        line.push_back(polyline.back());
    }
    std::vector<Hit> projected(line.size());
    std::vector<double> arc(line.size(), 0.0);
    for (std::size_t i = 0; i < line.size(); ++i)
    {
        projected[i] = nearest(s, line[i]);
        if (i > 0)
            arc[i] = arc[i - 1] + (projected[i].point - projected[i - 1].point).length();
    }
    const double total = arc.back();
    for (unsigned int m = 0; m < count; ++m)
    {
        const double target = count == 1 ? 0.5 * total : total * double(m) / double(count - 1);
        std::size_t i = std::size_t(std::lower_bound(arc.begin(), arc.end(), target) - arc.begin());
        i = std::min(std::max<std::size_t>(i, 1), arc.size() - 1);
        osg::Vec3d point = projected[0].point,
                   tangent = line.size() > 1 ? line[1] - line[0] : osg::Vec3d(1.0, 0.0, 0.0);
        if (line.size() > 1)
        {
            const double span = arc[i] - arc[i - 1];
            const double f = span > 0.0 ? (target - arc[i - 1]) / span : 0.0;
            point = projected[i - 1].point * (1.0 - f) + projected[i].point * f;
            tangent = projected[i].point - projected[i - 1].point;
            if (!(tangent.length2() > 0.0))
                tangent = line[i] - line[i - 1];
        }
        const Hit hit = nearest(s, point);
        osg::ref_ptr<Anchor> a = makeAnchor(s, hit.triangle, hit.point, tangent);
        if (!a)
            return {};
        anchors.push_back(a);
    }
    return anchors;
}

std::vector<osg::ref_ptr<Anchor>> texCoordGrid(osg::Geometry& host, const osg::Vec2d& uvMin,
                                               const osg::Vec2d& uvMax, unsigned int columns,
                                               unsigned int rows, unsigned int unit)
{
    std::vector<osg::ref_ptr<Anchor>> anchors;
    Surface s;
    const auto* uv = dynamic_cast<const osg::Vec2Array*>(host.getTexCoordArray(unit));
    if (columns == 0 || rows == 0 || !uv || !surfaceOf(host, s))
        return anchors;
    const double du = 1e-3 * std::max(std::fabs(uvMax.x() - uvMin.x()), 1e-6);
    for (unsigned int j = 0; j < rows; ++j)
        for (unsigned int i = 0; i < columns; ++i)
        {
            const double fu = columns > 1 ? double(i) / (columns - 1) : 0.5;
            const double fv = rows > 1 ? double(j) / (rows - 1) : 0.5;
            const osg::Vec2d q(uvMin.x() + (uvMax.x() - uvMin.x()) * fu,
                               uvMin.y() + (uvMax.y() - uvMin.y()) * fv);
            osg::ref_ptr<Anchor> found;
            for (std::size_t t = 0; t < s.count() && !found; ++t)
            {
                const unsigned int i0 = s.triangles[3 * t], i1 = s.triangles[3 * t + 1],
                                   i2 = s.triangles[3 * t + 2];
                if (i0 >= uv->size() || i1 >= uv->size() || i2 >= uv->size())
                    continue;
                const osg::Vec3d a((*uv)[i0].x(), (*uv)[i0].y(), 0.0),
                    b((*uv)[i1].x(), (*uv)[i1].y(), 0.0), c((*uv)[i2].x(), (*uv)[i2].y(), 0.0);
                const osg::Vec3d bc = barycentric(a, b, c, osg::Vec3d(q.x(), q.y(), 0.0));
                const double eps = -1e-9;
                if (bc.x() < eps || bc.y() < eps || bc.z() < eps)
                    continue;
                const double area = ((b - a) ^ (c - a)).length();
                if (!(area > 0.0))
                    continue;
                const osg::Vec3d tc = barycentric(a, b, c, osg::Vec3d(q.x() + du, q.y(), 0.0));
                found = new Anchor(i0, i1, i2, bc, tc);
            }
            if (!found)
                return {};
            anchors.push_back(found);
        }
    return anchors;
}

} // namespace placement
} // namespace osgTrilinear
