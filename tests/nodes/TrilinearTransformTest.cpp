// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/TrilinearTransform>

#include "NodeTestUtil.h"

#include <osg/Geode>

#include <gtest/gtest.h>

using namespace nodetest;
using osgTrilinear::TrilinearTransform;

namespace
{

// A transform with random (non-linear) corners over a random domain.
osg::ref_ptr<TrilinearTransform> randomTransform(Rng& rng)
{
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    t->setDomain(rng.box());
    for (unsigned int i = 0; i < 8; ++i)
        t->setCorner(i, domainCorner(t->getDomain(), i) + rng.vec(-0.4, 0.4));
    return t;
}

osg::ref_ptr<osg::Geode> sphereGeode(const osg::Vec3& c, float r)
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(makeSphere(c, r).get());
    return geode;
}

} // namespace

TEST(TrilinearTransformTest, DefaultIsIdentityOfUnitCube)
{
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    const osg::BoundingBoxd d = t->getDomain();
    EXPECT_EQ(d._min, osg::Vec3d(0, 0, 0));
    EXPECT_EQ(d._max, osg::Vec3d(1, 1, 1));
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_EQ(t->getCorner(i), osg::Vec3d(i & 1, (i >> 1) & 1, (i >> 2) & 1)) << i;
    EXPECT_TRUE(t->isLinear());
    EXPECT_TRUE(t->getLinearMatrix().isIdentity());
    EXPECT_EQ(t->getEvaluationMode(), osgTrilinear::DeformationNode::PRECISE);
}

TEST(TrilinearTransformTest, CornerOrderBit0IsX)
{
    Rng rng(11);
    for (int trial = 0; trial < 20; ++trial)
    {
        osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
        const osg::BoundingBoxd d = t->getDomain();
        osg::Vec3d c[8];
        for (unsigned int i = 0; i < 8; ++i)
        {
            c[i] = rng.vec(-5.0, 5.0);
            t->setCorner(i, c[i]);
        }
        for (unsigned int i = 0; i < 8; ++i)
        {
            EXPECT_EQ(t->getCorner(i), c[i]);
            // Domain corner i goes exactly (to rounding) to corner i.
            EXPECT_LT((t->deform(domainCorner(d, i)) - c[i]).length(), 1e-12) << i;
        }
        // Inside and outside the domain: the direct form of docs/DESIGN.md section 1.
        for (int n = 0; n < 20; ++n)
        {
            const osg::Vec3d q = rng.inBox(d) + rng.vec(-1.0, 1.0);
            const osg::Vec3d expected = referenceTrilinear(c, toUnit(d, q));
            EXPECT_LT((t->deform(q) - expected).length(), 1e-11 * (1.0 + expected.length()));
        }
    }
}

TEST(TrilinearTransformTest, SetCornersSetsAllEight)
{
    Rng rng(12);
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    osg::Vec3d c[8];
    for (osg::Vec3d& p : c)
        p = rng.vec(-2.0, 2.0);
    t->setCorners(c);
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_EQ(t->getCorner(i), c[i]);
}

TEST(TrilinearTransformTest, SetDomainKeepsCornersAndResetMapsDomainCorners)
{
    Rng rng(13);
    osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
    osg::Vec3d c[8];
    for (unsigned int i = 0; i < 8; ++i)
        c[i] = t->getCorner(i);
    const osg::BoundingBoxd d = rng.box();
    t->setDomain(d);
    EXPECT_EQ(t->getDomain()._min, d._min);
    EXPECT_EQ(t->getDomain()._max, d._max);
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_EQ(t->getCorner(i), c[i]);
    // The new domain maps onto the same cuboid.
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_LT((t->deform(domainCorner(d, i)) - c[i]).length(), 1e-12);

    t->resetToIdentity();
    EXPECT_EQ(t->getDomain()._min, d._min);
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_LT((t->getCorner(i) - domainCorner(d, i)).length(), 1e-12);
    EXPECT_TRUE(t->isLinear());
    EXPECT_LT(maxDiff(t->getLinearMatrix(), osg::Matrixd::identity()), 1e-12);
    for (int n = 0; n < 10; ++n)
    {
        const osg::Vec3d q = rng.vec(-10.0, 10.0);
        EXPECT_LT((t->deform(q) - q).length(), 1e-11);
    }
}

TEST(TrilinearTransformTest, RandomParallelepipedsAreLinear)
{
    Rng rng(14);
    for (int trial = 0; trial < 200; ++trial)
    {
        osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
        t->setDomain(rng.box());
        osg::Vec3d c[8];
        randomParallelepiped(rng, c);
        // Scale-free: the same shape at very different sizes.
        const double scale = std::pow(10.0, rng.uniform(-3.0, 4.0));
        for (osg::Vec3d& p : c)
            p *= scale;
        t->setCorners(c);
        EXPECT_TRUE(t->isLinear()) << "trial " << trial << " scale " << scale;

        // A relative displacement far below the tolerance keeps it linear.
        const double edge = largestEdge(c);
        const unsigned int moved = unsigned(trial % 8);
        t->setCorner(moved, c[moved] + rng.direction() * (1e-9 * edge));
        EXPECT_TRUE(t->isLinear()) << "trial " << trial;

        // One corner moved by 1e-4 of the size breaks the parallelepiped.
        t->setCorner(moved, c[moved] + rng.direction() * (1e-4 * edge));
        EXPECT_FALSE(t->isLinear()) << "trial " << trial << " scale " << scale;
        // And back.
        t->setCorner(moved, c[moved]);
        EXPECT_TRUE(t->isLinear());
    }
}

TEST(TrilinearTransformTest, NonLinearComputeLocalToWorldIsIdentity)
{
    Rng rng(15);
    osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
    ASSERT_FALSE(t->isLinear());
    const osg::Matrixd pre = randomAffine(rng);
    osg::Matrixd m = pre;
    EXPECT_TRUE(t->computeLocalToWorldMatrix(m, nullptr));
    EXPECT_TRUE(m == pre);
    EXPECT_TRUE(t->computeWorldToLocalMatrix(m, nullptr));
    EXPECT_TRUE(m == pre);
}

TEST(TrilinearTransformTest, RefusesInvalidCorners)
{
    Rng rng(16);
    osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
    t->addChild(sphereGeode(osg::Vec3(0.5f, 0.5f, 0.5f), 1.0f).get());
    const NodeState before = NodeState::of(*t);

    const osg::Vec3d bad[] = {osg::Vec3d(NaN, 0, 0), osg::Vec3d(0, NaN, 0),  osg::Vec3d(0, 0, NaN),
                              osg::Vec3d(Inf, 0, 0), osg::Vec3d(0, -Inf, 0), osg::Vec3d(0, 0, Inf)};
    for (unsigned int i = 0; i < 8; ++i)
        for (const osg::Vec3d& p : bad)
        {
            ScopedNotifyCapture capture;
            t->setCorner(i, p);
            EXPECT_TRUE(capture->mentions("setCorner")) << "corner " << i;
            // The corner by its index, as the caller named it (not the lattice's (i, j, k)).
            EXPECT_TRUE(capture->mentions("corner " + std::to_string(i) + " is not finite"))
                << "corner " << i;
            EXPECT_FALSE(capture->mentions("control point")) << "corner " << i;
            expectSameState(before, NodeState::of(*t));
        }
    for (unsigned int i : {8u, 9u, 100u, ~0u})
    {
        ScopedNotifyCapture capture;
        t->setCorner(i, osg::Vec3d(1, 2, 3));
        EXPECT_TRUE(capture->mentions("setCorner")) << "index " << i;
        expectSameState(before, NodeState::of(*t));
    }
    // A bad index reads as the origin, never out of bounds.
    EXPECT_EQ(t->getCorner(8), osg::Vec3d());

    osg::Vec3d corners[8];
    for (unsigned int i = 0; i < 8; ++i)
        corners[i] = rng.vec(-1, 1);
    corners[5] = osg::Vec3d(0, Inf, 0);
    {
        ScopedNotifyCapture capture;
        t->setCorners(corners);
        EXPECT_TRUE(capture->mentions("setCorners"));
        EXPECT_TRUE(capture->mentions("corner 5 is not finite"));
        expectSameState(before, NodeState::of(*t));
    }
}

TEST(TrilinearTransformTest, RefusesInvalidDomains)
{
    Rng rng(17);
    osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
    t->addChild(sphereGeode(osg::Vec3(0.5f, 0.5f, 0.5f), 1.0f).get());
    const NodeState before = NodeState::of(*t);
    const osg::BoundingBoxd bad[] = {
        osg::BoundingBoxd(),                                            // empty (init)
        osg::BoundingBoxd(osg::Vec3d(1, 1, 1), osg::Vec3d(1, 1, 1)),    // a point
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(1, 0, 1)),    // zero extent in y
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(1, 1, 0)),    // zero extent in z
        osg::BoundingBoxd(osg::Vec3d(2, 0, 0), osg::Vec3d(1, 1, 1)),    // inverted in x
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(-1, -1, -1)), // inverted
        osg::BoundingBoxd(osg::Vec3d(NaN, 0, 0), osg::Vec3d(1, 1, 1)),
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(1, NaN, 1)),
        osg::BoundingBoxd(osg::Vec3d(-Inf, 0, 0), osg::Vec3d(1, 1, 1)),
        osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(1, 1, Inf)),
    };
    for (const osg::BoundingBoxd& d : bad)
    {
        ScopedNotifyCapture capture;
        t->setDomain(d);
        EXPECT_TRUE(capture->mentions("setDomain")) << "domain " << d._min.x() << " " << d._max.x();
        expectSameState(before, NodeState::of(*t));
    }
}

TEST(TrilinearTransformTest, RefusesUnknownEvaluationMode)
{
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    const NodeState before = NodeState::of(*t);
    ScopedNotifyCapture capture;
    t->setEvaluationMode(osgTrilinear::DeformationNode::EvaluationMode(7));
    EXPECT_TRUE(capture->mentions("setEvaluationMode"));
    expectSameState(before, NodeState::of(*t));
}

TEST(TrilinearTransformTest, ValidSettersWarnNothing)
{
    Rng rng(18);
    ScopedNotifyCapture capture;
    osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
    t->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
    t->resetToIdentity();
    EXPECT_TRUE(capture->messages.empty()) << capture->messages.front();
}

TEST(TrilinearTransformTest, SettersDirtyTheBound)
{
    Rng rng(19);
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    osg::ref_ptr<osg::Geode> geode = sphereGeode(osg::Vec3(0.5f, 0.5f, 0.5f), 0.5f);
    const std::vector<osg::Vec3d> verts = verticesOf(*geode->getDrawable(0)->asGeometry());
    t->addChild(geode.get());

    auto checkContains = [&](const char* what)
    {
        const osg::BoundingSphere bs = t->getBound();
        for (const osg::Vec3d& v : verts)
            ASSERT_TRUE(sphereContains(bs, t->deform(v))) << what;
    };
    osg::BoundingSphere last = t->getBound();
    checkContains("identity");

    auto expectChanged = [&](const char* what)
    {
        const osg::BoundingSphere now = t->getBound();
        EXPECT_FALSE(now.center() == last.center() && now.radius() == last.radius()) << what;
        checkContains(what);
        last = now;
    };

    // A linear move (translation of all corners).
    osg::Vec3d c[8];
    for (unsigned int i = 0; i < 8; ++i)
        c[i] = t->getCorner(i) + osg::Vec3d(3, 0, 0);
    t->setCorners(c);
    expectChanged("setCorners");
    // One corner: non-linear.
    t->setCorner(7, c[7] + osg::Vec3d(2, 2, 2));
    ASSERT_FALSE(t->isLinear());
    expectChanged("setCorner non-linear");
    t->setCorner(0, c[0] - osg::Vec3d(1, 0, 0));
    expectChanged("setCorner non-linear again");
    t->setDomain(osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(2, 1, 1)));
    expectChanged("setDomain");
    t->resetToIdentity();
    expectChanged("resetToIdentity");
}

TEST(TrilinearTransformTest, CopyConstructorCopiesState)
{
    Rng rng(20);
    for (const osg::CopyOp::Options op : {osg::CopyOp::SHALLOW_COPY, osg::CopyOp::DEEP_COPY_ALL})
    {
        osg::ref_ptr<TrilinearTransform> t = randomTransform(rng);
        t->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
        osg::ref_ptr<osg::Geode> geode = sphereGeode(osg::Vec3(0, 0, 0), 1.0f);
        t->addChild(geode.get());

        osg::ref_ptr<TrilinearTransform> copy = new TrilinearTransform(*t, osg::CopyOp(op));
        const NodeState a = NodeState::of(*t), b = NodeState::of(*copy);
        EXPECT_EQ(a.domain._min, b.domain._min);
        EXPECT_EQ(a.domain._max, b.domain._max);
        for (unsigned int i = 0; i < 8; ++i)
            EXPECT_EQ(t->getCorner(i), copy->getCorner(i));
        EXPECT_EQ(a.linear, b.linear);
        EXPECT_EQ(copy->getEvaluationMode(), osgTrilinear::DeformationNode::HARDWARE);
        EXPECT_EQ(a.bound.center(), b.bound.center());
        EXPECT_EQ(a.bound.radius(), b.bound.radius());
        ASSERT_EQ(copy->getNumChildren(), 1u);
        if (op == osg::CopyOp::SHALLOW_COPY)
            EXPECT_EQ(copy->getChild(0), geode.get());
        else
            EXPECT_NE(copy->getChild(0), geode.get());

        // Independent afterwards.
        copy->setCorner(3, osg::Vec3d(9, 9, 9));
        EXPECT_NE(t->getCorner(3), osg::Vec3d(9, 9, 9));

        // clone() (META_Node) goes through the same constructor.
        osg::ref_ptr<osg::Object> cloned = t->clone(osg::CopyOp(op));
        TrilinearTransform* c2 = dynamic_cast<TrilinearTransform*>(cloned.get());
        ASSERT_NE(c2, nullptr);
        for (unsigned int i = 0; i < 8; ++i)
            EXPECT_EQ(t->getCorner(i), c2->getCorner(i));
    }
}
