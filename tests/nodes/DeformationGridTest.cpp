// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>

#include "NodeTestUtil.h"

#include <osg/Geode>

#include <gtest/gtest.h>

using namespace nodetest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::TrilinearTransform;

namespace
{

std::size_t expectedIndex(const osg::Vec3i& n, int i, int j, int k)
{
    return std::size_t(i + (n.x() + 1) * (j + (n.y() + 1) * k));
}

std::size_t expectedCount(const osg::Vec3i& n)
{
    return std::size_t(n.x() + 1) * std::size_t(n.y() + 1) * std::size_t(n.z() + 1);
}

osg::Vec3d latticePoint(const osg::BoundingBoxd& d, const osg::Vec3i& n, int i, int j, int k)
{
    return osg::Vec3d(d.xMin() + (d.xMax() - d.xMin()) * i / n.x(),
                      d.yMin() + (d.yMax() - d.yMin()) * j / n.y(),
                      d.zMin() + (d.zMax() - d.zMin()) * k / n.z());
}

// A grid of resolution n over a random domain with random (non-linear) control points.
osg::ref_ptr<DeformationGrid> randomGrid(Rng& rng, const osg::Vec3i& n)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setDomain(rng.box());
    g->setResolution(n.x(), n.y(), n.z());
    std::vector<osg::Vec3d> pts = g->getControlPoints();
    for (osg::Vec3d& p : pts)
        p += rng.vec(-0.2, 0.2);
    g->setControlPoints(pts);
    return g;
}

osg::ref_ptr<osg::Geode> sphereGeode(const osg::Vec3& c, float r)
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(makeSphere(c, r).get());
    return geode;
}

} // namespace

TEST(DeformationGridTest, DefaultIsUnitIdentity)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    EXPECT_EQ(g->getResolution(), osg::Vec3i(1, 1, 1));
    EXPECT_EQ(g->getDomain()._min, osg::Vec3d(0, 0, 0));
    EXPECT_EQ(g->getDomain()._max, osg::Vec3d(1, 1, 1));
    EXPECT_TRUE(g->isLinear());
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 1; ++j)
            for (int i = 0; i <= 1; ++i)
                EXPECT_EQ(g->getControlPoint(i, j, k), osg::Vec3d(i, j, k));
}

TEST(DeformationGridTest, SetResolutionResetsToLatticeOfDomain)
{
    Rng rng(21);
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    const osg::BoundingBoxd d = rng.box();
    g->setDomain(d);
    g->setResolution(3, 2, 5);
    const osg::Vec3i n(3, 2, 5);
    EXPECT_EQ(g->getResolution(), n);
    EXPECT_EQ(g->getControlPoints().size(), expectedCount(n));
    for (int k = 0; k <= n.z(); ++k)
        for (int j = 0; j <= n.y(); ++j)
            for (int i = 0; i <= n.x(); ++i)
                EXPECT_LT((g->getControlPoint(i, j, k) - latticePoint(d, n, i, j, k)).length(),
                          1e-12);
    EXPECT_TRUE(g->isLinear());
    EXPECT_LT(maxDiff(g->getLinearMatrix(), osg::Matrixd::identity()), 1e-12);
}

TEST(DeformationGridTest, ControlPointsAreXFastest)
{
    Rng rng(22);
    const osg::Vec3i n(2, 3, 4);
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setResolution(n.x(), n.y(), n.z());
    std::vector<osg::Vec3d> pts(expectedCount(n));
    for (osg::Vec3d& p : pts)
        p = rng.vec(-3, 3);
    g->setControlPoints(pts);
    for (int k = 0; k <= n.z(); ++k)
        for (int j = 0; j <= n.y(); ++j)
            for (int i = 0; i <= n.x(); ++i)
                EXPECT_EQ(g->getControlPoint(i, j, k), pts[expectedIndex(n, i, j, k)]);

    // setControlPoint writes exactly the x-fastest slot.
    const osg::Vec3d p(7, 8, 9);
    g->setControlPoint(1, 2, 3, p);
    const std::vector<osg::Vec3d> after = g->getControlPoints();
    for (std::size_t m = 0; m < after.size(); ++m)
        EXPECT_EQ(after[m], m == expectedIndex(n, 1, 2, 3) ? p : pts[m]) << m;

    // The lattice node (i, j, k) of the domain goes to control point (i, j, k).
    const osg::BoundingBoxd d = g->getDomain();
    for (int k = 0; k <= n.z(); ++k)
        for (int j = 0; j <= n.y(); ++j)
            for (int i = 0; i <= n.x(); ++i)
                EXPECT_LT(
                    (g->deform(latticePoint(d, n, i, j, k)) - g->getControlPoint(i, j, k)).length(),
                    1e-12);
}

TEST(DeformationGridTest, DeformMatchesReferenceInsideAndOutside)
{
    Rng rng(23);
    for (int trial = 0; trial < 10; ++trial)
    {
        const osg::Vec3i n(1 + trial % 3, 1 + (trial / 3) % 3, 2);
        osg::ref_ptr<DeformationGrid> g = randomGrid(rng, n);
        const osg::BoundingBoxd d = g->getDomain();
        const std::vector<osg::Vec3d> pts = g->getControlPoints();
        for (int m = 0; m < 50; ++m)
        {
            osg::BoundingBoxd big(d._min - osg::Vec3d(1, 1, 1), d._max + osg::Vec3d(1, 1, 1));
            const osg::Vec3d q = rng.inBox(big);
            // docs/DESIGN.md section 3, written out: clamped cell, extrapolating polynomial.
            const osg::Vec3d u = toUnit(d, q);
            int cell[3];
            osg::Vec3d t;
            for (int a = 0; a < 3; ++a)
            {
                const double s = u[a] * n[a];
                cell[a] = std::min(std::max(int(std::floor(s)), 0), n[a] - 1);
                t[a] = s - cell[a];
            }
            osg::Vec3d c[8];
            for (unsigned int b = 0; b < 8; ++b)
                c[b] = pts[expectedIndex(n, cell[0] + (b & 1), cell[1] + ((b >> 1) & 1),
                                         cell[2] + ((b >> 2) & 1))];
            const osg::Vec3d expected = referenceTrilinear(c, t);
            EXPECT_LT((g->deform(q) - expected).length(), 1e-10 * (1.0 + expected.length()));
        }
    }
}

TEST(DeformationGridTest, SetDomainKeepsPointsResetToIdentityUsesDomain)
{
    Rng rng(24);
    osg::ref_ptr<DeformationGrid> g = randomGrid(rng, osg::Vec3i(2, 2, 3));
    const std::vector<osg::Vec3d> pts = g->getControlPoints();
    const osg::BoundingBoxd d = rng.box();
    g->setDomain(d);
    EXPECT_EQ(g->getDomain()._min, d._min);
    EXPECT_EQ(g->getDomain()._max, d._max);
    EXPECT_EQ(g->getControlPoints(), pts);
    EXPECT_EQ(g->getResolution(), osg::Vec3i(2, 2, 3));

    g->resetToIdentity();
    EXPECT_EQ(g->getResolution(), osg::Vec3i(2, 2, 3));
    for (int k = 0; k <= 3; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i)
                EXPECT_LT(
                    (g->getControlPoint(i, j, k) - latticePoint(d, osg::Vec3i(2, 2, 3), i, j, k))
                        .length(),
                    1e-12);
    EXPECT_TRUE(g->isLinear());
    for (int m = 0; m < 10; ++m)
    {
        const osg::Vec3d q = rng.vec(-10, 10);
        EXPECT_LT((g->deform(q) - q).length(), 1e-10);
    }
}

TEST(DeformationGridTest, AffineGridsAreLinearPerturbedAreNot)
{
    Rng rng(25);
    for (int trial = 0; trial < 50; ++trial)
    {
        const osg::Vec3i n(1 + trial % 4, 1 + (trial / 4) % 3, 1 + (trial / 12) % 3);
        osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
        const osg::BoundingBoxd d = rng.box();
        g->setDomain(d);
        g->setResolution(n.x(), n.y(), n.z());
        const osg::Matrixd a = randomAffine(rng);
        std::vector<osg::Vec3d> pts(expectedCount(n));
        osg::BoundingBoxd pb;
        for (int k = 0; k <= n.z(); ++k)
            for (int j = 0; j <= n.y(); ++j)
                for (int i = 0; i <= n.x(); ++i)
                {
                    pts[expectedIndex(n, i, j, k)] = latticePoint(d, n, i, j, k) * a;
                    pb.expandBy(pts[expectedIndex(n, i, j, k)]);
                }
        g->setControlPoints(pts);
        EXPECT_TRUE(g->isLinear()) << "trial " << trial;
        EXPECT_LT(maxDiff(g->getLinearMatrix(), a), 1e-9 * (1.0 + maxAbs(a)));

        // Perturb one control point by 1e-4 of the grid's size: no longer one affine map.
        const double size =
            std::max({pb.xMax() - pb.xMin(), pb.yMax() - pb.yMin(), pb.zMax() - pb.zMin()});
        const int i = trial % (n.x() + 1), j = trial % (n.y() + 1), k = trial % (n.z() + 1);
        const osg::Vec3d p = g->getControlPoint(i, j, k);
        g->setControlPoint(i, j, k, p + rng.direction() * (1e-4 * size));
        EXPECT_FALSE(g->isLinear()) << "trial " << trial;
        g->setControlPoint(i, j, k, p + rng.direction() * (1e-9 * size));
        EXPECT_TRUE(g->isLinear()) << "trial " << trial;
    }
}

TEST(DeformationGridTest, OneCellGridEqualsTrilinearTransform)
{
    Rng rng(26);
    for (int trial = 0; trial < 30; ++trial)
    {
        const osg::BoundingBoxd d = rng.box();
        osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
        osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
        t->setDomain(d);
        g->setDomain(d);
        osg::Vec3d c[8];
        if (trial % 3 == 0)
            randomParallelepiped(rng, c);
        else
            for (unsigned int i = 0; i < 8; ++i)
                c[i] = domainCorner(d, i) + rng.vec(-0.5, 0.5);
        for (unsigned int i = 0; i < 8; ++i)
        {
            t->setCorner(i, c[i]);
            g->setControlPoint(int(i & 1), int((i >> 1) & 1), int((i >> 2) & 1), c[i]);
        }
        EXPECT_EQ(t->isLinear(), g->isLinear());
        EXPECT_LT(maxDiff(t->getLinearMatrix(), g->getLinearMatrix()),
                  1e-12 * (1.0 + maxAbs(t->getLinearMatrix())));
        for (int m = 0; m < 50; ++m)
        {
            const osg::Vec3d q = rng.inBox(d) + rng.vec(-2.0, 2.0) * (m % 2);
            EXPECT_LT((t->deform(q) - g->deform(q)).length(), 1e-12 * (1.0 + q.length()));
        }
        const osg::BoundingBoxd local(rng.inBox(d), rng.inBox(d) + rng.vec(0.1, 2.0));
        const osg::BoundingBoxd bt = t->computeDeformedBound(local);
        const osg::BoundingBoxd bg = g->computeDeformedBound(local);
        EXPECT_LT((bt._min - bg._min).length(), 1e-9);
        EXPECT_LT((bt._max - bg._max).length(), 1e-9);
    }
}

TEST(DeformationGridTest, RefusesInvalidResolution)
{
    Rng rng(27);
    osg::ref_ptr<DeformationGrid> g = randomGrid(rng, osg::Vec3i(2, 3, 1));
    g->addChild(sphereGeode(osg::Vec3(0, 0, 0), 2.0f).get());
    const NodeState before = NodeState::of(*g);
    const osg::Vec3i bad[] = {
        osg::Vec3i(0, 1, 1),
        osg::Vec3i(1, 0, 1),
        osg::Vec3i(1, 1, 0),
        osg::Vec3i(0, 0, 0),
        osg::Vec3i(-1, 2, 2),
        osg::Vec3i(2, -5, 2),
        osg::Vec3i(2, 2, -100),
        osg::Vec3i(INT32_MIN, 1, 1),
        osg::Vec3i(1025, 1, 1),
        osg::Vec3i(1, 1, 5000),
        osg::Vec3i(INT32_MAX, 1, 1),
        osg::Vec3i(1024, 1024, 8), // each axis within the cap, too many points in all
    };
    for (const osg::Vec3i& r : bad)
    {
        ScopedNotifyCapture capture;
        g->setResolution(r.x(), r.y(), r.z());
        EXPECT_TRUE(capture->mentions("setResolution")) << r.x() << "x" << r.y() << "x" << r.z();
        expectSameState(before, NodeState::of(*g));
    }
}

TEST(DeformationGridTest, RefusesInvalidControlPoints)
{
    Rng rng(28);
    const osg::Vec3i n(2, 3, 1);
    osg::ref_ptr<DeformationGrid> g = randomGrid(rng, n);
    g->addChild(sphereGeode(osg::Vec3(0, 0, 0), 2.0f).get());
    const NodeState before = NodeState::of(*g);

    const int outside[][3] = {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1},  {3, 0, 0},        {0, 4, 0},
                              {0, 0, 2},  {3, 4, 2},  {100, 0, 0}, {INT32_MIN, 0, 0}};
    for (const auto& ijk : outside)
    {
        ScopedNotifyCapture capture;
        g->setControlPoint(ijk[0], ijk[1], ijk[2], osg::Vec3d(1, 2, 3));
        EXPECT_TRUE(capture->mentions("setControlPoint"))
            << ijk[0] << " " << ijk[1] << " " << ijk[2];
        expectSameState(before, NodeState::of(*g));
        EXPECT_EQ(g->getControlPoint(ijk[0], ijk[1], ijk[2]), osg::Vec3d());
    }
    for (const osg::Vec3d& p : {osg::Vec3d(NaN, 0, 0), osg::Vec3d(0, Inf, 0),
                                osg::Vec3d(0, 0, -Inf), osg::Vec3d(NaN, NaN, NaN)})
    {
        ScopedNotifyCapture capture;
        g->setControlPoint(1, 1, 1, p);
        EXPECT_TRUE(capture->mentions("setControlPoint"));
        EXPECT_TRUE(capture->mentions("control point (1, 1, 1)")) << "names the point";
        expectSameState(before, NodeState::of(*g));
    }

    // Wrong counts, and the right count with one non-finite point.
    const std::size_t count = expectedCount(n);
    for (std::size_t c : {std::size_t(0), std::size_t(8), count - 1, count + 1, 2 * count})
    {
        ScopedNotifyCapture capture;
        g->setControlPoints(std::vector<osg::Vec3d>(c, osg::Vec3d(1, 1, 1)));
        EXPECT_TRUE(capture->mentions("setControlPoints")) << c;
        expectSameState(before, NodeState::of(*g));
    }
    // Point (1, 2, 1) of the 3 x 4 x 2 lattice, x fastest: 1 + 3 * (2 + 4 * 1).
    std::vector<osg::Vec3d> pts(count, osg::Vec3d(1, 1, 1));
    pts[19] = osg::Vec3d(0, NaN, 0);
    {
        ScopedNotifyCapture capture;
        g->setControlPoints(pts);
        EXPECT_TRUE(capture->mentions("setControlPoints"));
        EXPECT_TRUE(capture->mentions("control point (1, 2, 1) is not finite"))
            << "names the point";
        expectSameState(before, NodeState::of(*g));
    }
}

TEST(DeformationGridTest, RefusesInvalidDomains)
{
    Rng rng(29);
    osg::ref_ptr<DeformationGrid> g = randomGrid(rng, osg::Vec3i(2, 2, 2));
    g->addChild(sphereGeode(osg::Vec3(0, 0, 0), 2.0f).get());
    const NodeState before = NodeState::of(*g);
    const osg::BoundingBoxd bad[] = {
        osg::BoundingBoxd(),
        osg::BoundingBoxd(osg::Vec3d(1, 2, 3), osg::Vec3d(1, 2, 3)),
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(0, 1, 1)),
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(1, 1, -1)),
        osg::BoundingBoxd(osg::Vec3d(0, 5, 0), osg::Vec3d(1, 1, 1)),
        osg::BoundingBoxd(osg::Vec3d(0, 0, NaN), osg::Vec3d(1, 1, 1)),
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(Inf, 1, 1)),
        osg::BoundingBoxd(osg::Vec3d(-Inf, -Inf, -Inf), osg::Vec3d(Inf, Inf, Inf)),
    };
    for (const osg::BoundingBoxd& d : bad)
    {
        ScopedNotifyCapture capture;
        g->setDomain(d);
        EXPECT_TRUE(capture->mentions("setDomain"));
        expectSameState(before, NodeState::of(*g));
    }
}

TEST(DeformationGridTest, SettersDirtyTheBound)
{
    Rng rng(30);
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    osg::ref_ptr<osg::Geode> geode = sphereGeode(osg::Vec3(0.5f, 0.5f, 0.5f), 0.5f);
    const std::vector<osg::Vec3d> verts = verticesOf(*geode->getDrawable(0)->asGeometry());
    g->addChild(geode.get());
    osg::BoundingSphere last = g->getBound();

    auto expectChanged = [&](const char* what)
    {
        const osg::BoundingSphere now = g->getBound();
        EXPECT_FALSE(now.center() == last.center() && now.radius() == last.radius()) << what;
        for (const osg::Vec3d& v : verts)
            ASSERT_TRUE(sphereContains(now, g->deform(v))) << what;
        last = now;
    };

    g->setControlPoint(1, 1, 1, osg::Vec3d(3, 3, 3));
    ASSERT_FALSE(g->isLinear());
    expectChanged("setControlPoint");
    g->setResolution(2, 2, 2); // resets to the identity
    expectChanged("setResolution");
    std::vector<osg::Vec3d> pts = g->getControlPoints();
    for (osg::Vec3d& p : pts)
        p = p * 2.0 + osg::Vec3d(1, 0, 0);
    g->setControlPoints(pts);
    expectChanged("setControlPoints");
    g->setDomain(osg::BoundingBoxd(osg::Vec3d(-1, -1, -1), osg::Vec3d(1, 1, 1)));
    expectChanged("setDomain");
    g->resetToIdentity();
    expectChanged("resetToIdentity");
    osgTrilinear::math::Grid sampled;
    ASSERT_TRUE(osgTrilinear::math::Grid::sample(
                    osgTrilinear::math::IVec3(2, 2, 2), g->getGrid().domain(),
                    [](const osgTrilinear::math::Vec3& p)
                    { return osgTrilinear::math::Vec3(p.x + p.y * p.y, p.y, p.z * 0.5); },
                    sampled)
                    .ok());
    g->setGrid(sampled);
    expectChanged("setGrid");
}

TEST(DeformationGridTest, CopyConstructorCopiesState)
{
    Rng rng(31);
    for (const osg::CopyOp::Options op : {osg::CopyOp::SHALLOW_COPY, osg::CopyOp::DEEP_COPY_ALL})
    {
        osg::ref_ptr<DeformationGrid> g = randomGrid(rng, osg::Vec3i(3, 2, 2));
        g->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
        osg::ref_ptr<osg::Geode> geode = sphereGeode(osg::Vec3(0, 0, 0), 1.0f);
        g->addChild(geode.get());

        osg::ref_ptr<DeformationGrid> copy = new DeformationGrid(*g, osg::CopyOp(op));
        EXPECT_EQ(copy->getResolution(), g->getResolution());
        EXPECT_EQ(copy->getDomain()._min, g->getDomain()._min);
        EXPECT_EQ(copy->getDomain()._max, g->getDomain()._max);
        EXPECT_EQ(copy->getControlPoints(), g->getControlPoints());
        EXPECT_EQ(copy->isLinear(), g->isLinear());
        EXPECT_EQ(copy->getEvaluationMode(), osgTrilinear::DeformationNode::HARDWARE);
        const osg::BoundingSphere a = g->getBound(), b = copy->getBound();
        EXPECT_EQ(a.center(), b.center());
        EXPECT_EQ(a.radius(), b.radius());
        ASSERT_EQ(copy->getNumChildren(), 1u);
        if (op == osg::CopyOp::SHALLOW_COPY)
            EXPECT_EQ(copy->getChild(0), geode.get());
        else
            EXPECT_NE(copy->getChild(0), geode.get());

        const std::vector<osg::Vec3d> original = g->getControlPoints();
        copy->setControlPoint(0, 0, 0, osg::Vec3d(-9, -9, -9));
        EXPECT_EQ(g->getControlPoints(), original);

        osg::ref_ptr<osg::Object> cloned = g->clone(osg::CopyOp(op));
        DeformationGrid* c2 = dynamic_cast<DeformationGrid*>(cloned.get());
        ASSERT_NE(c2, nullptr);
        EXPECT_EQ(c2->getControlPoints(), original);
        EXPECT_EQ(c2->getResolution(), g->getResolution());
    }
}
