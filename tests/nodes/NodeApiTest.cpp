/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The node API in OSG's dialect (issue 15): the order of setResolution() and setDomain(), the
// accessors that mirror the setters, the per-node composition settings, fitting a domain to a
// subgraph.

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
