// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Shared helpers of the node tests (no GL context): a fixed-seed RNG, a capture of osg::notify,
// a snapshot of a node's whole state, test geometry and reference formulas written from
// docs/DESIGN.md (never from the library's code paths).
#ifndef OSGTRILINEAR_TESTS_NODES_NODE_TEST_UTIL_H
#define OSGTRILINEAR_TESTS_NODES_NODE_TEST_UTIL_H 1

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>

#include <support/TestScenes.h>

#include <osg/BoundingBox>
#include <osg/BoundingSphere>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Matrixd>
#include <osg/Notify>
#include <osg/PrimitiveSet>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace nodetest
{

constexpr double Pi = 3.14159265358979323846;
const double NaN = std::numeric_limits<double>::quiet_NaN();
const double Inf = std::numeric_limits<double>::infinity();

/** Deterministic random numbers: every test seeds its own generator. */
class Rng
{
public:
    explicit Rng(std::uint64_t seed) : _gen(seed) {}

    double uniform(double lo, double hi)
    {
        return std::uniform_real_distribution<double>(lo, hi)(_gen);
    }
    osg::Vec3d vec(double lo, double hi)
    {
        return osg::Vec3d(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
    }
    osg::Vec3d inBox(const osg::BoundingBoxd& b)
    {
        return osg::Vec3d(uniform(b.xMin(), b.xMax()), uniform(b.yMin(), b.yMax()),
                          uniform(b.zMin(), b.zMax()));
    }
    osg::Vec3d direction()
    {
        for (;;)
        {
            osg::Vec3d v = vec(-1.0, 1.0);
            const double l = v.length();
            if (l > 0.1 && l <= 1.0)
                return v / l;
        }
    }
    /** A random domain box with extents in [0.5, 4] near the origin. */
    osg::BoundingBoxd box()
    {
        const osg::Vec3d lo = vec(-3.0, 3.0);
        return osg::BoundingBoxd(lo, lo + vec(0.5, 4.0));
    }

private:
    std::mt19937_64 _gen;
};

/** Every osg::notify message at WARN or more severe, while alive. */
class NotifyCapture : public osg::NotifyHandler
{
public:
    void notify(osg::NotifySeverity severity, const char* message) override
    {
        if (severity <= osg::WARN)
            messages.push_back(message);
    }

    bool mentions(const std::string& text) const
    {
        for (const std::string& m : messages)
            if (m.find(text) != std::string::npos)
                return true;
        return false;
    }

    std::vector<std::string> messages;
};

/** Installs a NotifyCapture for the scope and restores the standard handler afterwards. */
class ScopedNotifyCapture
{
public:
    ScopedNotifyCapture() : _capture(new NotifyCapture)
    {
        osg::setNotifyLevel(osg::NOTICE);
        osg::setNotifyHandler(_capture.get());
    }
    ~ScopedNotifyCapture() { osg::setNotifyHandler(new osg::StandardNotifyHandler); }

    NotifyCapture& operator*() { return *_capture; }
    NotifyCapture* operator->() { return _capture.get(); }
    void clear() { _capture->messages.clear(); }

private:
    osg::ref_ptr<NotifyCapture> _capture;
};

/** Everything a refused setter must leave untouched, read through the public API. */
struct NodeState
{
    osg::Vec3i resolution;
    osg::BoundingBoxd domain;
    std::vector<osg::Vec3d> points;
    bool linear = false;
    osg::Matrixd matrix;
    int mode = 0;
    unsigned int revision = 0;
    osg::BoundingSphere bound;

    static NodeState of(const osgTrilinear::DeformationNode& node)
    {
        NodeState s;
        const osgTrilinear::math::Grid& g = node.getGrid();
        s.resolution = osg::Vec3i(g.resolution().x, g.resolution().y, g.resolution().z);
        s.domain = node.getDomain();
        for (const auto& p : g.points())
            s.points.emplace_back(p.x, p.y, p.z);
        s.linear = node.isLinear();
        s.matrix = node.getLinearMatrix();
        s.mode = int(node.getEvaluationMode());
        s.revision = node.getRevision();
        s.bound = node.getBound();
        return s;
    }
};

/** Exact equality of two states (a refused call must not even round anything). */
inline void expectSameState(const NodeState& a, const NodeState& b)
{
    EXPECT_EQ(a.resolution, b.resolution);
    EXPECT_EQ(a.domain._min, b.domain._min);
    EXPECT_EQ(a.domain._max, b.domain._max);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t n = 0; n < a.points.size(); ++n)
        EXPECT_EQ(a.points[n], b.points[n]) << "control point " << n;
    EXPECT_EQ(a.linear, b.linear);
    EXPECT_TRUE(a.matrix == b.matrix);
    EXPECT_EQ(a.mode, b.mode);
    EXPECT_EQ(a.revision, b.revision);
    EXPECT_EQ(a.bound.center(), b.bound.center());
    EXPECT_EQ(a.bound.radius(), b.bound.radius());
}

/** Domain corner i, bit 0 being x (docs/DESIGN.md section 1), written out here. */
inline osg::Vec3d domainCorner(const osg::BoundingBoxd& d, unsigned int i)
{
    return osg::Vec3d((i & 1) ? d.xMax() : d.xMin(), (i & 2) ? d.yMax() : d.yMin(),
                      (i & 4) ? d.zMax() : d.zMin());
}

/** The trilinear map of docs/DESIGN.md section 1 (weighted corners), at unit coordinates u. */
inline osg::Vec3d referenceTrilinear(const osg::Vec3d p[8], const osg::Vec3d& u)
{
    osg::Vec3d r;
    for (int i = 0; i < 8; ++i)
    {
        const double wx = (i & 1) ? u.x() : 1.0 - u.x();
        const double wy = (i & 2) ? u.y() : 1.0 - u.y();
        const double wz = (i & 4) ? u.z() : 1.0 - u.z();
        r += p[i] * (wx * wy * wz);
    }
    return r;
}

/** Unit coordinates of q in the domain d. */
inline osg::Vec3d toUnit(const osg::BoundingBoxd& d, const osg::Vec3d& q)
{
    return osg::Vec3d((q.x() - d.xMin()) / (d.xMax() - d.xMin()),
                      (q.y() - d.yMin()) / (d.yMax() - d.yMin()),
                      (q.z() - d.zMin()) / (d.zMax() - d.zMin()));
}

/** A random parallelepiped: p0 plus the combinations of three well-conditioned edges. */
inline void randomParallelepiped(Rng& rng, osg::Vec3d corners[8])
{
    osg::Vec3d e[3];
    for (;;)
    {
        for (osg::Vec3d& v : e)
            v = rng.vec(-3.0, 3.0);
        const double det = (e[0] ^ e[1]) * e[2];
        if (std::abs(det) > 0.5 && e[0].length() > 0.3 && e[1].length() > 0.3 &&
            e[2].length() > 0.3)
            break;
    }
    const osg::Vec3d p0 = rng.vec(-5.0, 5.0);
    for (unsigned int i = 0; i < 8; ++i)
        corners[i] =
            p0 + e[0] * double(i & 1) + e[1] * double((i >> 1) & 1) + e[2] * double((i >> 2) & 1);
}

/** The longest of the twelve edges of a cuboid. */
inline double largestEdge(const osg::Vec3d c[8])
{
    double m = 0.0;
    for (unsigned int i = 0; i < 8; ++i)
        for (unsigned int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit))
                m = std::max(m, (c[i | bit] - c[i]).length());
    return m;
}

/**
 * The affine map (OSG's row-vector convention) taking the domain's corners to a parallelepiped:
 * q -> p0 + (p1 - p0) ux + (p2 - p0) uy + (p4 - p0) uz, u the unit coordinates of q.
 */
inline osg::Matrixd expectedAffine(const osg::Vec3d c[8], const osg::BoundingBoxd& d)
{
    const osg::Vec3d ex = (c[1] - c[0]) / (d.xMax() - d.xMin());
    const osg::Vec3d ey = (c[2] - c[0]) / (d.yMax() - d.yMin());
    const osg::Vec3d ez = (c[4] - c[0]) / (d.zMax() - d.zMin());
    const osg::Vec3d t = c[0] - ex * d.xMin() - ey * d.yMin() - ez * d.zMin();
    return osg::Matrixd(ex.x(), ex.y(), ex.z(), 0.0, ey.x(), ey.y(), ey.z(), 0.0, ez.x(), ez.y(),
                        ez.z(), 0.0, t.x(), t.y(), t.z(), 1.0);
}

/** A random well-conditioned affine matrix (row-vector convention). */
inline osg::Matrixd randomAffine(Rng& rng)
{
    for (;;)
    {
        osg::Matrixd m;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                m(r, c) = rng.uniform(-2.0, 2.0);
        const osg::Vec3d t = rng.vec(-5.0, 5.0);
        m(3, 0) = t.x();
        m(3, 1) = t.y();
        m(3, 2) = t.z();
        const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
        if (std::abs(det) > 0.5)
            return m;
    }
}

/** Largest absolute element difference of two matrices. */
inline double maxDiff(const osg::Matrixd& a, const osg::Matrixd& b)
{
    double m = 0.0;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m = std::max(m, std::abs(a(r, c) - b(r, c)));
    return m;
}

/** Largest absolute element of a matrix (a scale for tolerances). */
inline double maxAbs(const osg::Matrixd& a)
{
    double m = 0.0;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            m = std::max(m, std::abs(a(r, c)));
    return m;
}

/** A closed lat-long sphere of triangles (one DrawElements, so primitive indices vary), with
 *  unit normals (tests/support/TestScenes.h). */
using testsupport::makeSphere;

/** A dense block of points (as GL_POINTS) filling a box: the content of a deformed domain. */
inline osg::ref_ptr<osg::Geometry> makeBlock(const osg::BoundingBoxd& b, unsigned int n = 12)
{
    osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (unsigned int k = 0; k <= n; ++k)
        for (unsigned int j = 0; j <= n; ++j)
            for (unsigned int i = 0; i <= n; ++i)
            {
                const osg::Vec3d u(double(i) / n, double(j) / n, double(k) / n);
                v->push_back(osg::Vec3(float(b.xMin() + u.x() * (b.xMax() - b.xMin())),
                                       float(b.yMin() + u.y() * (b.yMax() - b.yMin())),
                                       float(b.zMin() + u.z() * (b.zMax() - b.zMin()))));
            }
    geom->setVertexArray(v.get());
    geom->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(v->size())));
    return geom;
}

/** The vertices of a geometry, in double. */
inline std::vector<osg::Vec3d> verticesOf(const osg::Geometry& g)
{
    std::vector<osg::Vec3d> out;
    const osg::Vec3Array* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
    if (v)
        for (const osg::Vec3& p : *v)
            out.emplace_back(p);
    return out;
}

/** True when p is inside the sphere, up to float rounding of the sphere. */
inline bool sphereContains(const osg::BoundingSphere& s, const osg::Vec3d& p)
{
    const double d = (p - osg::Vec3d(s.center())).length();
    return d <= double(s.radius()) * (1.0 + 1e-5) + 1e-5;
}

/** True when p is inside the box, up to a small tolerance relative to the box's size. */
inline bool boxContains(const osg::BoundingBoxd& b, const osg::Vec3d& p)
{
    const double eps = 1e-9 * (1.0 + b.radius());
    return p.x() >= b.xMin() - eps && p.x() <= b.xMax() + eps && p.y() >= b.yMin() - eps &&
           p.y() <= b.yMax() + eps && p.z() >= b.zMin() - eps && p.z() <= b.zMax() + eps;
}

/** The axis-aligned box of points. */
inline osg::BoundingBoxd boxOf(const std::vector<osg::Vec3d>& pts)
{
    osg::BoundingBoxd b;
    for (const osg::Vec3d& p : pts)
        b.expandBy(p);
    return b;
}

} // namespace nodetest

#endif
