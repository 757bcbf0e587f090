// SPDX-License-Identifier: MIT
// A DeformationGrid's border rule and every deformation node's strength (issue 32) through the
// node API: refused input, the map (1 - s) id + s f on the CPU consumers (deform(), bounds,
// linearity, picking, the bake), the authored control points kept, copies keeping both.
#include "NodeTestUtil.h"

#include <osgTrilinear/Bake>
#include <osgTrilinear/Intersection>
#include <osgTrilinear/math/Deformations>

#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include <cstdio>

using namespace osgTrilinear;
using namespace nodetest;

namespace
{

const DeformationGrid::BorderRule Rules[3] = {DeformationGrid::LINEAR, DeformationGrid::CLAMPED,
                                              DeformationGrid::ZERO};
const DeformationGrid::Interpolation Kinds[3] = {
    DeformationGrid::TRILINEAR, DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE};

// A random grid whose points move up to twice the domain's size (far beyond its bounds).
osg::ref_ptr<DeformationGrid> randomGrid(Rng& rng, DeformationGrid::Interpolation kind,
                                         DeformationGrid::BorderRule rule)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    const osg::BoundingBoxd domain(-1.0, 0.0, 2.0, 1.0, 3.0, 2.5);
    EXPECT_TRUE(g->setDomain(domain));
    EXPECT_TRUE(g->setResolution(int(rng.uniform(1, 5.99)), int(rng.uniform(1, 5.99)),
                                 int(rng.uniform(1, 5.99))));
    std::vector<osg::Vec3d> pts = g->getControlPoints();
    const osg::Vec3d size = domain._max - domain._min;
    for (osg::Vec3d& p : pts)
    {
        const osg::Vec3d r = rng.vec(-2.0, 2.0);
        p += osg::Vec3d(r.x() * size.x(), r.y() * size.y(), r.z() * size.z());
    }
    EXPECT_TRUE(g->setControlPoints(pts));
    EXPECT_TRUE(g->setInterpolation(kind));
    EXPECT_TRUE(g->setBorderRule(rule));
    return g;
}

osg::Vec3d farPoint(Rng& rng, const osg::BoundingBoxd& d)
{
    const osg::Vec3d u = rng.vec(-1.0, 2.0);
    return d._min + osg::Vec3d(u.x() * (d.xMax() - d.xMin()), u.y() * (d.yMax() - d.yMin()),
                               u.z() * (d.zMax() - d.zMin()));
}

} // namespace

TEST(BorderStrengthTest, UnknownBorderRuleIsRefusedAndLeavesTheNodeUnchanged)
{
    Rng rng(1);
    osg::ref_ptr<DeformationGrid> g =
        randomGrid(rng, DeformationGrid::CATMULL_ROM, DeformationGrid::CLAMPED);
    const NodeState before = NodeState::of(*g);
    for (int bad : {-1, 3, 1000})
    {
        ScopedNotifyCapture notes;
        EXPECT_FALSE(g->setBorderRule(DeformationGrid::BorderRule(bad)));
        EXPECT_TRUE(notes->mentions("unknown border rule")) << bad;
        EXPECT_EQ(g->getBorderRule(), DeformationGrid::CLAMPED);
        expectSameState(before, NodeState::of(*g));
    }
    osg::ref_ptr<DeformationGrid> fresh = new DeformationGrid;
    EXPECT_EQ(fresh->getBorderRule(), DeformationGrid::LINEAR);
}

TEST(BorderStrengthTest, StrengthOutsideZeroToOneOrNotFiniteIsRefused)
{
    Rng rng(2);
    osg::ref_ptr<DeformationGrid> g =
        randomGrid(rng, DeformationGrid::CUBIC_BSPLINE, DeformationGrid::ZERO);
    ASSERT_TRUE(g->setStrength(0.4));
    const NodeState before = NodeState::of(*g);
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    for (double bad : {-0.001, 1.0000001, 2.0, -Inf, Inf, NaN})
    {
        ScopedNotifyCapture notes;
        EXPECT_FALSE(g->setStrength(bad)) << bad;
        EXPECT_TRUE(notes->mentions("setStrength")) << bad;
        EXPECT_EQ(g->getStrength(), 0.4);
        expectSameState(before, NodeState::of(*g));
        EXPECT_FALSE(t->setStrength(bad));
        EXPECT_EQ(t->getStrength(), 1.0);
    }
    EXPECT_TRUE(g->setStrength(0.0));
    EXPECT_TRUE(g->setStrength(1.0));
}

// deform() is (1 - s) q + s f(q), f the node at strength 1, for every interpolation, border rule
// and strength, far outside the domain; the control points read back as authored.
TEST(BorderStrengthTest, StrengthBlendsTheMapWithTheIdentityUnderEveryRule)
{
    Rng rng(3);
    double worst = 0.0;
    for (DeformationGrid::Interpolation kind : Kinds)
        for (DeformationGrid::BorderRule rule : Rules)
            for (double s : {0.0, 0.3, 0.75, 1.0})
            {
                osg::ref_ptr<DeformationGrid> full = randomGrid(rng, kind, rule);
                osg::ref_ptr<DeformationGrid> weak =
                    new DeformationGrid(*full, osg::CopyOp::DEEP_COPY_ALL);
                ASSERT_TRUE(weak->setStrength(s));
                EXPECT_EQ(weak->getControlPoints(), full->getControlPoints());
                const osg::BoundingBoxd d = full->getDomain();
                const double diag = (d._max - d._min).length();
                for (int i = 0; i < 100; ++i)
                {
                    const osg::Vec3d q = farPoint(rng, d);
                    const osg::Vec3d expected = q * (1.0 - s) + full->deform(q) * s;
                    worst = std::max(worst, (weak->deform(q) - expected).length() /
                                                (diag + expected.length()));
                }
                // An edit at a strength keeps the O(1) path's points those of a full blend.
                osg::Vec3d p = full->getControlPoint(1, 0, 1 % (full->getResolution().z() + 1));
                p += osg::Vec3d(0.3, -0.2, 0.1);
                ASSERT_TRUE(weak->setControlPoint(1, 0, 1 % (full->getResolution().z() + 1), p));
                osg::ref_ptr<DeformationGrid> again =
                    new DeformationGrid(*weak, osg::CopyOp::DEEP_COPY_ALL);
                ASSERT_TRUE(again->setStrength(1.0));
                ASSERT_TRUE(again->setStrength(s));
                EXPECT_EQ(again->getGrid().points(), weak->getGrid().points());
            }
    std::printf("strength: max |deform - ((1-s) q + s f(q))| %.3g of (diagonal + |value|)\n",
                worst);
    EXPECT_LE(worst, 1e-10);
}

// Strength on a TrilinearTransform too (every deformer has one): the corners read back as set,
// the map blends; strength 0 is the identity and takes the matrix path.
TEST(BorderStrengthTest, TrilinearTransformHasAStrength)
{
    Rng rng(4);
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    osg::Vec3d corners[8];
    for (unsigned int i = 0; i < 8; ++i)
    {
        corners[i] = domainCorner(t->getDomain(), i) + rng.vec(-0.4, 0.4);
        ASSERT_TRUE(t->setCorner(i, corners[i]));
    }
    EXPECT_FALSE(t->isLinear());
    osg::ref_ptr<TrilinearTransform> full = new TrilinearTransform(*t);
    ASSERT_TRUE(t->setStrength(0.5));
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_EQ(t->getCorner(i), corners[i]);
    for (int n = 0; n < 50; ++n)
    {
        const osg::Vec3d q = rng.vec(-1.0, 2.0);
        const osg::Vec3d expected = (q + full->deform(q)) * 0.5;
        EXPECT_LE((t->deform(q) - expected).length(), 1e-12);
    }
    ASSERT_TRUE(t->setStrength(0.0));
    EXPECT_TRUE(t->isLinear());
    EXPECT_TRUE(t->getLinearMatrix().isIdentity());
}

// Under CLAMPED and ZERO an affine lattice is not an affine map (the ghosts bend it near the
// faces): the node does not take the matrix path; a translation is affine under CLAMPED.
TEST(BorderStrengthTest, LinearityFollowsTheBorderRule)
{
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
        for (const osg::Vec3i& res : {osg::Vec3i(1, 1, 1), osg::Vec3i(3, 2, 2)})
        {
            osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
            ASSERT_TRUE(g->setResolution(res));
            ASSERT_TRUE(g->setInterpolation(kind));
            const osg::Matrixd rotate = osg::Matrixd::rotate(0.4, osg::Vec3d(0, 0, 1)) *
                                        osg::Matrixd::translate(1.0, 2.0, 3.0);
            std::vector<osg::Vec3d> pts = g->getControlPoints();
            for (osg::Vec3d& p : pts)
                p = p * rotate;
            ASSERT_TRUE(g->setControlPoints(pts));
            EXPECT_TRUE(g->isLinear());
            ASSERT_TRUE(g->setBorderRule(DeformationGrid::CLAMPED));
            EXPECT_FALSE(g->isLinear());
            const osg::Vec3d q(0.01, 0.5, 0.5);
            EXPECT_GT((g->deform(q) - q * rotate).length(), 1e-4);
            ASSERT_TRUE(g->setBorderRule(DeformationGrid::ZERO));
            EXPECT_FALSE(g->isLinear());
            g->resetToIdentity();
            EXPECT_TRUE(g->isLinear());
            for (osg::Vec3d& p : pts)
                p = p * osg::Matrixd::inverse(rotate) * osg::Matrixd::translate(1.0, 2.0, 3.0);
            ASSERT_TRUE(g->setControlPoints(pts));
            EXPECT_FALSE(g->isLinear());
            ASSERT_TRUE(g->setBorderRule(DeformationGrid::CLAMPED));
            EXPECT_TRUE(g->isLinear());
            EXPECT_LE((g->deform(q) - (q + osg::Vec3d(1.0, 2.0, 3.0))).length(), 1e-12);
        }
}

// The deformed bound holds every deformed point of the content, for every rule and strength.
TEST(BorderStrengthTest, DeformedBoundsHoldTheContent)
{
    Rng rng(5);
    for (DeformationGrid::Interpolation kind : Kinds)
        for (DeformationGrid::BorderRule rule : Rules)
            for (double s : {0.2, 1.0})
            {
                osg::ref_ptr<DeformationGrid> g = randomGrid(rng, kind, rule);
                ASSERT_TRUE(g->setStrength(s));
                const osg::BoundingBoxd d = g->getDomain();
                osg::ref_ptr<osg::Geometry> block = makeBlock(d, 10);
                osg::ref_ptr<osg::Geode> geode = new osg::Geode;
                geode->addDrawable(block.get());
                g->addChild(geode.get());
                g->dirtyBound();
                const osg::BoundingSphere bound = g->getBound();
                const osg::BoundingBoxd box = g->getDeformedBox();
                const double slack = 1e-9 * (d._max - d._min).length();
                osg::BoundingBoxd wide = box;
                wide.expandBy(box._min - osg::Vec3d(slack, slack, slack));
                wide.expandBy(box._max + osg::Vec3d(slack, slack, slack));
                for (const osg::Vec3d& v : verticesOf(*block))
                {
                    const osg::Vec3d p = g->deform(v);
                    ASSERT_TRUE(boxContains(wide, p)) << int(kind) << " " << int(rule) << " " << s;
                    ASSERT_LE((p - bound.center()).length(), bound.radius() * (1.0 + 1e-6));
                }
            }
}

// The bake evaluates the node's map (rule and strength); the copy keeps both.
TEST(BorderStrengthTest, BakeAndCopiesFollowTheRuleAndTheStrength)
{
    Rng rng(6);
    for (DeformationGrid::BorderRule rule : Rules)
    {
        osg::ref_ptr<DeformationGrid> g = randomGrid(rng, DeformationGrid::CATMULL_ROM, rule);
        ASSERT_TRUE(g->setStrength(0.6));
        osg::ref_ptr<DeformationGrid> copy = new DeformationGrid(*g, osg::CopyOp::SHALLOW_COPY);
        EXPECT_EQ(copy->getBorderRule(), rule);
        EXPECT_EQ(copy->getStrength(), 0.6);
        osg::ref_ptr<DeformationGrid> clone =
            dynamic_cast<DeformationGrid*>(g->clone(osg::CopyOp::DEEP_COPY_ALL));
        EXPECT_EQ(clone->getBorderRule(), rule);
        EXPECT_EQ(clone->getStrength(), 0.6);

        osg::ref_ptr<osg::Geometry> block = makeBlock(g->getDomain(), 6);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(block.get());
        g->addChild(geode.get());
        osg::ref_ptr<osg::Node> baked = bakeDeformations(*g);
        const osg::Group* group = baked->asGroup();
        ASSERT_TRUE(group && group->getNumChildren() == 1);
        const osg::Geode* bg = group->getChild(0)->asGeode();
        ASSERT_TRUE(bg);
        const osg::Geometry* bgeom = bg->getDrawable(0)->asGeometry();
        ASSERT_TRUE(bgeom);
        const std::vector<osg::Vec3d> in = verticesOf(*block), out = verticesOf(*bgeom);
        ASSERT_EQ(in.size(), out.size());
        for (std::size_t i = 0; i < in.size(); ++i)
        {
            const osg::Vec3d expected = g->deform(in[i]);
            // The baked vertices are float.
            EXPECT_LE((out[i] - expected).length(), 1e-6 * (1.0 + expected.length()));
        }
    }
}

// Picking inverts the node's map (rule and strength): a ray through a deformed vertex hits the
// surface there, and the undeformed point maps onto the hit.
TEST(BorderStrengthTest, PickingHitsWhatTheRuleAndTheStrengthDeform)
{
    for (DeformationGrid::BorderRule rule : Rules)
    {
        namespace m = osgTrilinear::math;
        const m::Box box(m::Vec3(-1.0, -1.0, -0.2), m::Vec3(1.0, 1.0, 0.2));
        m::Grid grid;
        ASSERT_TRUE(m::Grid::sample(m::IVec3(4, 4, 1), box, m::bend(box, m::Axis::X, 0.9),
                                    m::Interpolation::CatmullRom, m::BorderRule(int(rule)), grid)
                        .ok());
        osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
        g->setGrid(grid);
        EXPECT_EQ(g->getBorderRule(), rule);
        ASSERT_TRUE(g->setStrength(0.7));
        // A fine flat sheet at z = 0 (triangles).
        osg::ref_ptr<osg::Geometry> sheet = testsupport::makeFloor(1.0f, 0.0f, 40);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(sheet.get());
        g->addChild(geode.get());
        int hits = 0;
        double worst = 0.0;
        for (const osg::Vec3d& local :
             {osg::Vec3d(0.9, 0.1, 0.0), osg::Vec3d(-0.93, -0.95, 0.0), osg::Vec3d(0.2, 0.96, 0.0)})
        {
            const osg::Vec3d target = g->deform(local);
            osg::ref_ptr<osgUtil::LineSegmentIntersector> picker =
                new osgUtil::LineSegmentIntersector(target + osg::Vec3d(0, 0, 5),
                                                    target - osg::Vec3d(0, 0, 5));
            osgUtil::IntersectionVisitor visitor(picker.get());
            g->accept(visitor);
            if (!picker->containsIntersections())
                continue;
            ++hits;
            const osgUtil::LineSegmentIntersector::Intersection hit =
                picker->getFirstIntersection();
            worst = std::max(worst, (hit.getWorldIntersectPoint() - target).length());
            osg::Vec3d back;
            ASSERT_TRUE(computeUndeformedPoint(hit, back));
            // The rest point of the hit's barycentric weights: on the flat triangle's chord.
            EXPECT_LE((g->deform(back) - hit.getWorldIntersectPoint()).length(), 2e-3);
        }
        EXPECT_EQ(hits, 3) << int(rule);
        // Flat triangles between deformed vertices: within a fraction of a 0.05 cell.
        EXPECT_LE(worst, 2e-3) << int(rule);
    }
}
