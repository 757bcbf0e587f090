// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The node API in OSG's dialect (issue 15): the order of setResolution() and setDomain(), the
// accessors that mirror the setters, the per-node composition settings, fitting a domain to a
// subgraph; the setters' answers and the getters' warnings (issue 33).

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/lattice/LatticeCage>

#include "NodeTestUtil.h"

#include <osg/Geode>

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

using namespace nodetest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::TrilinearTransform;

namespace
{

// Lattice node (i, j, k) of a domain, written out (not the nodekit's formula).
osg::Vec3d node(const osg::BoundingBoxd& d, const osg::Vec3i& n, int i, int j, int k)
{
    return osg::Vec3d(d.xMin() + (d.xMax() - d.xMin()) * i / n.x(),
                      d.yMin() + (d.yMax() - d.yMin()) * j / n.y(),
                      d.zMin() + (d.zMax() - d.zMin()) * k / n.z());
}

double largestDeviationFromLattice(const DeformationGrid& g)
{
    const osg::Vec3i n = g.getResolution();
    double worst = 0.0;
    for (int k = 0; k <= n.z(); ++k)
        for (int j = 0; j <= n.y(); ++j)
            for (int i = 0; i <= n.x(); ++i)
                worst = std::max(
                    worst, (g.getControlPoint(i, j, k) - node(g.getDomain(), n, i, j, k)).length());
    return worst;
}

// A flat quad from (0, 0, 0) to (2, 1, 0): its box has no extent along z.
osg::ref_ptr<osg::Geode> flatQuad()
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    v->push_back(osg::Vec3(0, 0, 0));
    v->push_back(osg::Vec3(2, 0, 0));
    v->push_back(osg::Vec3(2, 1, 0));
    v->push_back(osg::Vec3(0, 1, 0));
    g->setVertexArray(v.get());
    g->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

} // namespace

TEST(NodeApiTest, ResolutionAndDomainInEitherOrderGiveTheIdentityOfTheDomain)
{
    const osg::BoundingBoxd d(-3.0, 1.0, 0.5, 5.0, 2.0, 4.5);
    const osg::Vec3i n(4, 3, 2);
    osg::ref_ptr<DeformationGrid> first = new DeformationGrid, second = new DeformationGrid;
    first->setResolution(n);
    first->setDomain(d);
    second->setDomain(d);
    second->setResolution(n.x(), n.y(), n.z());
    for (DeformationGrid* g : {first.get(), second.get()})
    {
        EXPECT_EQ(g->getResolution(), n);
        EXPECT_LT(largestDeviationFromLattice(*g), 1e-12);
        EXPECT_TRUE(g->isLinear());
        EXPECT_LT((g->deform(osg::Vec3d(0.25, 1.5, 3.0)) - osg::Vec3d(0.25, 1.5, 3.0)).length(),
                  1e-12);
    }

    // An edited grid keeps its points when the domain changes.
    const osg::Vec3d moved = first->getControlPoint(2, 1, 1) + osg::Vec3d(0.0, 0.0, 0.7);
    first->setControlPoint(2, 1, 1, moved);
    const std::vector<osg::Vec3d> edited = first->getControlPoints();
    first->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 1.0, 1.0, 1.0));
    EXPECT_EQ(first->getControlPoints(), edited);

    // The int and the Vec3i overloads agree, and both refuse what the caps refuse.
    ScopedNotifyCapture notes;
    second->setResolution(osg::Vec3i(0, 2, 2));
    EXPECT_EQ(second->getResolution(), n);
    EXPECT_TRUE(notes->mentions("setResolution"));
}

TEST(NodeApiTest, TransformCornersFollowTheDomainUntilEditedAndGetCornersMirrorsSetCorners)
{
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    const osg::BoundingBoxd d(-1.0, -2.0, -3.0, 1.0, 2.0, 3.0);
    t->setDomain(d);
    osg::Vec3d c[8];
    t->getCorners(c);
    for (unsigned int i = 0; i < 8; ++i)
    {
        EXPECT_EQ(c[i], domainCorner(d, i)) << i;
        EXPECT_EQ(c[i], t->getCorner(i)) << i;
    }
    c[7] += osg::Vec3d(0.5, 0.0, 0.0);
    t->setCorners(c);
    t->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 1.0, 1.0, 1.0));
    osg::Vec3d kept[8];
    t->getCorners(kept);
    for (unsigned int i = 0; i < 8; ++i)
        EXPECT_EQ(kept[i], c[i]) << i; // edited: kept
}

TEST(NodeApiTest, CompositionSettingsAreValidatedCopiedAndCountAsChanges)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    EXPECT_EQ(g->getCompositionTolerance(), 1e-3);
    EXPECT_EQ(g->getMaxCompositionResolution(), 64);
    const unsigned int r0 = g->getRevision();
    g->setCompositionTolerance(1e-4);
    g->setMaxCompositionResolution(16);
    EXPECT_GT(g->getRevision(), r0);
    {
        ScopedNotifyCapture notes;
        for (double bad : {0.0, -1e-3, 1.0, NaN, Inf})
            g->setCompositionTolerance(bad);
        for (int bad : {0, -4, osgTrilinear::math::Grid::MaxResolutionPerAxis + 1})
            g->setMaxCompositionResolution(bad);
        EXPECT_EQ(notes->messages.size(), 8u);
    }
    EXPECT_EQ(g->getCompositionTolerance(), 1e-4);
    EXPECT_EQ(g->getMaxCompositionResolution(), 16);
    const unsigned int r1 = g->getRevision();
    g->setCompositionTolerance(1e-4); // no change, no new revision
    EXPECT_EQ(g->getRevision(), r1);
    osg::ref_ptr<DeformationGrid> copy = new DeformationGrid(*g);
    EXPECT_EQ(copy->getCompositionTolerance(), 1e-4);
    EXPECT_EQ(copy->getMaxCompositionResolution(), 16);
}

// Issue 23, point 6: the grid's texture follows the grid revision, which settings leave alone.
TEST(NodeApiTest, SettingsChangeTheRevisionButNotTheGridRevision)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setResolution(2, 2, 2);
    const unsigned int r0 = g->getRevision(), grid0 = g->getGridRevision();
    g->setNormalMethod(osgTrilinear::DeformationNode::TANGENT_SPACE);
    g->setCompositionTolerance(1e-4);
    g->setMaxCompositionResolution(16);
    EXPECT_EQ(g->getRevision(), r0 + 3);
    EXPECT_EQ(g->getGridRevision(), grid0);
    g->setEvaluationMode(
        osgTrilinear::DeformationNode::HARDWARE); // the texture's filtering changes
    EXPECT_EQ(g->getGridRevision(), grid0 + 1);
    g->setControlPoint(1, 1, 1, osg::Vec3d(0.5, 0.5, 0.7));
    EXPECT_EQ(g->getGridRevision(), grid0 + 2);
    EXPECT_EQ(g->getRevision(), r0 + 5);
    osg::ref_ptr<DeformationGrid> copy = new DeformationGrid(*g);
    EXPECT_EQ(copy->getGridRevision(), g->getGridRevision());
}

TEST(NodeApiTest, FitDomainToChildrenWidensFlatAxesAndRefusesEmptySubgraphs)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setResolution(4, 2, 1);
    {
        ScopedNotifyCapture notes;
        EXPECT_FALSE(g->fitDomainToChildren()); // no children
        EXPECT_TRUE(notes->mentions("no geometry"));
    }
    EXPECT_EQ(g->getDomain(), osg::BoundingBoxd(0, 0, 0, 1, 1, 1));
    g->addChild(flatQuad().get());
    ASSERT_TRUE(g->fitDomainToChildren());
    // x and y are the quad's; z, of no extent, is widened by 1e-3 of the largest extent (2).
    const osg::BoundingBoxd expected(0.0, 0.0, -0.002, 2.0, 1.0, 0.002);
    const osg::BoundingBoxd domain = g->getDomain();
    EXPECT_LT((domain._min - expected._min).length(), 1e-6);
    EXPECT_LT((domain._max - expected._max).length(), 1e-6);
    EXPECT_LT(largestDeviationFromLattice(*g), 1e-12); // the identity followed the domain
    const osg::BoundingBoxd free = osgTrilinear::computeDomain(*flatQuad());
    EXPECT_EQ(free._min, domain._min);
    EXPECT_EQ(free._max, domain._max);
    osg::ref_ptr<osg::Group> empty = new osg::Group;
    EXPECT_FALSE(osgTrilinear::computeDomain(*empty).valid());
}

// Issue 33: every setter of the edit protocol says whether it took the change (false: warned,
// nothing changed; true: changed, nothing warned), and the getters say when an index is bad.
TEST(NodeApiTest, GridSettersReturnWhetherTheyTookTheChange)
{
    const double NaN = std::numeric_limits<double>::quiet_NaN();
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    ASSERT_TRUE(g->setResolution(2, 1, 1));
    ASSERT_TRUE(g->setDomain(osg::BoundingBoxd(0, 0, 0, 2, 1, 1)));
    NodeState before = NodeState::of(*g);

    struct Refusal
    {
        const char* what;
        std::function<bool()> call;
        const char* says;
    };
    const Refusal refused[] = {
        {"resolution 0", [&] { return g->setResolution(0, 1, 1); }, "setResolution"},
        {"resolution vector", [&] { return g->setResolution(osg::Vec3i(1, -2, 1)); },
         "setResolution"},
        {"point index", [&] { return g->setControlPoint(3, 0, 0, osg::Vec3d()); },
         "setControlPoint"},
        {"NaN point", [&] { return g->setControlPoint(1, 0, 0, osg::Vec3d(NaN, 0, 0)); },
         "not finite"},
        {"huge point", [&] { return g->setControlPoint(1, 0, 0, osg::Vec3d(2e30, 0, 0)); },
         "beyond +-1e30"},
        {"point count", [&] { return g->setControlPoints(std::vector<osg::Vec3d>(5)); },
         "setControlPoints"},
        {"default box", [&] { return g->setDomain(osg::BoundingBoxd()); },
         "the domain box is empty (a default osg::BoundingBoxd, never expanded)"},
        {"inverted box", [&] { return g->setDomain(osg::BoundingBoxd(0, 0, 0, 1, -1, 1)); },
         "domain box is empty (min above max)"},
        {"flat box", [&] { return g->setDomain(osg::BoundingBoxd(0, 0, 0, 1, 0, 1)); },
         "zero extent"},
        {"interpolation", [&] { return g->setInterpolation(DeformationGrid::Interpolation(7)); },
         "unknown interpolation"},
    };
    for (const Refusal& r : refused)
    {
        ScopedNotifyCapture capture;
        EXPECT_FALSE(r.call()) << r.what;
        EXPECT_TRUE(capture->mentions(r.says)) << r.what;
        EXPECT_TRUE(capture->mentions("node unchanged")) << r.what;
        expectSameState(before, NodeState::of(*g));
    }
    {
        // An empty box is not called huge (it holds +-FLT_MAX).
        ScopedNotifyCapture capture;
        g->setDomain(osg::BoundingBoxd());
        EXPECT_FALSE(capture->mentions("beyond"));
    }

    ScopedNotifyCapture quiet;
    EXPECT_TRUE(g->setControlPoint(1, 0, 0, osg::Vec3d(1, 0.5, 0.25)));
    EXPECT_TRUE(g->setControlPoints(g->getControlPoints()));
    EXPECT_TRUE(g->setResolution(osg::Vec3i(2, 2, 1)));
    EXPECT_TRUE(g->setDomain(osg::BoundingBoxd(-1, -1, -1, 1, 1, 1)));
    EXPECT_TRUE(g->setInterpolation(DeformationGrid::CATMULL_ROM));
    EXPECT_TRUE(g->setInterpolation(DeformationGrid::CATMULL_ROM)); // unchanged, not refused
    EXPECT_TRUE(quiet->messages.empty());
}

TEST(NodeApiTest, GettersOutOfRangeWarnAndSaySo)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setResolution(2, 1, 1);
    {
        ScopedNotifyCapture capture;
        osg::Vec3d p(7, 7, 7);
        EXPECT_FALSE(g->getControlPoint(3, 0, 0, p));
        EXPECT_EQ(p, osg::Vec3d(7, 7, 7)); // untouched
        EXPECT_TRUE(capture->mentions("getControlPoint: point 3,0,0 is outside the lattice "
                                      "(indices up to 2,1,1)"));
        capture.clear();
        EXPECT_EQ(g->getControlPoint(0, -1, 0), osg::Vec3d()); // the documented value
        EXPECT_TRUE(capture->mentions("getControlPoint: point 0,-1,0 is outside the lattice"));
    }
    {
        ScopedNotifyCapture capture;
        osg::Vec3d p;
        EXPECT_TRUE(g->getControlPoint(2, 1, 1, p));
        EXPECT_EQ(p, osg::Vec3d(1, 1, 1));
        EXPECT_TRUE(capture->messages.empty());
    }

    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    {
        ScopedNotifyCapture capture;
        osg::Vec3d c(7, 7, 7);
        EXPECT_FALSE(t->getCorner(8, c));
        EXPECT_EQ(c, osg::Vec3d(7, 7, 7));
        EXPECT_TRUE(capture->mentions("getCorner: corner index 8 is outside 0..7"));
        capture.clear();
        EXPECT_EQ(t->getCorner(9), osg::Vec3d());
        EXPECT_TRUE(capture->mentions("corner index 9 is outside 0..7"));
        capture.clear();
        EXPECT_TRUE(t->getCorner(7, c));
        EXPECT_EQ(c, osg::Vec3d(1, 1, 1));
        EXPECT_TRUE(capture->messages.empty());
    }
}

TEST(NodeApiTest, TransformSettersReturnWhetherTheyTookTheChange)
{
    const double Inf = std::numeric_limits<double>::infinity();
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    const NodeState before = NodeState::of(*t);
    osg::Vec3d corners[8];
    t->getCorners(corners);
    osg::Vec3d bad[8];
    t->getCorners(bad);
    bad[5] = osg::Vec3d(0, Inf, 0);
    {
        ScopedNotifyCapture capture;
        EXPECT_FALSE(t->setCorner(8, osg::Vec3d()));
        EXPECT_TRUE(capture->mentions("corner index 8 is outside 0..7"));
        EXPECT_FALSE(t->setCorner(2, osg::Vec3d(0, 0, -Inf)));
        EXPECT_TRUE(capture->mentions("corner 2 is not finite"));
        EXPECT_FALSE(t->setCorners(bad));
        EXPECT_TRUE(capture->mentions("corner 5 is not finite"));
        EXPECT_FALSE(t->setDomain(osg::BoundingBoxd()));
        EXPECT_TRUE(capture->mentions("TrilinearTransform::setDomain: the domain box is empty"));
        EXPECT_FALSE(capture->mentions("beyond"));
        expectSameState(before, NodeState::of(*t));
    }
    ScopedNotifyCapture quiet;
    EXPECT_TRUE(t->setCorner(7, osg::Vec3d(2, 2, 2)));
    EXPECT_TRUE(t->setCorners(corners));
    EXPECT_TRUE(t->setDomain(osg::BoundingBoxd(0, 0, 0, 2, 2, 2)));
    EXPECT_TRUE(quiet->messages.empty());
}

// What shares the edit protocol: the deprecated Attachment (a DeformationGrid) and the lattice
// library's index-based osgTrilinear::setControlPoint() pass the answer on.
TEST(NodeApiTest, AttachmentAndLatticeSetControlPointPassTheAnswerOn)
{
    osg::ref_ptr<osgTrilinear::Attachment> a = new osgTrilinear::Attachment;
    {
        ScopedNotifyCapture capture;
        EXPECT_FALSE(a->setResolution(0, 0, 0));
        EXPECT_FALSE(a->setDomain(osg::BoundingBoxd()));
        EXPECT_TRUE(capture->mentions("Attachment::setDomain: the domain box is empty"));
        EXPECT_TRUE(a->setResolution(3, 1, 1));
    }
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    ScopedNotifyCapture capture;
    EXPECT_TRUE(osgTrilinear::setControlPoint(*g, 7, osg::Vec3d(1, 1, 2)));
    EXPECT_EQ(g->getControlPoint(1, 1, 1), osg::Vec3d(1, 1, 2));
    EXPECT_TRUE(osgTrilinear::setControlPoint(*t, 6, osg::Vec3d(0, 1, 2)));
    EXPECT_TRUE(capture->messages.empty());
    EXPECT_FALSE(osgTrilinear::setControlPoint(*g, 7, osg::Vec3d(3e30, 0, 0)));
    EXPECT_TRUE(capture->mentions("beyond +-1e30"));
    EXPECT_FALSE(osgTrilinear::setControlPoint(*t, 6, osg::Vec3d(0, 0, 3e30)));
    EXPECT_FALSE(osgTrilinear::setControlPoint(*g, 8, osg::Vec3d()));
    EXPECT_EQ(g->getControlPoint(1, 1, 1), osg::Vec3d(1, 1, 2));
}
