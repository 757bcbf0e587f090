// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Bounds of non-linear deformations: they must hold the CPU-deformed vertices of the children
// (inside and outside the domain, nested), and be tight enough to be worth culling with.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/math/Deformations>

#include "NodeTestUtil.h"

#include <osg/Geode>
#include <osg/MatrixTransform>

#include <gtest/gtest.h>

using namespace nodetest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::TrilinearTransform;
namespace tmath = osgTrilinear::math;

namespace
{

tmath::Box toMath(const osg::BoundingBoxd& b)
{
    return tmath::Box(tmath::Vec3(b.xMin(), b.yMin(), b.zMin()),
                      tmath::Vec3(b.xMax(), b.yMax(), b.zMax()));
}

osg::ref_ptr<DeformationGrid> sampledGrid(const osg::Vec3i& n, const osg::BoundingBoxd& domain,
                                          const tmath::Function& f)
{
    tmath::Grid grid;
    EXPECT_TRUE(
        tmath::Grid::sample(tmath::IVec3(n.x(), n.y(), n.z()), toMath(domain), f, grid).ok());
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setGrid(grid);
    return g;
}

osg::ref_ptr<osg::Geode> geodeOf(osg::Geometry* geom)
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geom);
    return geode;
}

double diagonal(const osg::BoundingBoxd& b)
{
    return (b._max - b._min).length();
}

// Every deformed vertex lies in the node's deformed box and in its bounding sphere.
void expectBounds(const osgTrilinear::DeformationNode& node,
                  const std::vector<osg::Vec3d>& deformed)
{
    const osg::BoundingSphere bs = node.getBound();
    ASSERT_TRUE(bs.valid());
    const osg::BoundingBoxd& box = node.getDeformedBox();
    ASSERT_TRUE(box.valid());
    std::size_t outBox = 0, outSphere = 0;
    for (const osg::Vec3d& p : deformed)
    {
        outBox += boxContains(box, p) ? 0 : 1;
        outSphere += sphereContains(bs, p) ? 0 : 1;
    }
    EXPECT_EQ(outBox, 0u) << "of " << deformed.size() << " deformed vertices";
    EXPECT_EQ(outSphere, 0u) << "of " << deformed.size() << " deformed vertices";
}

} // namespace

TEST(NonLinearBoundTest, BendBoundHoldsDeformedVerticesAndIsTight)
{
    const osg::BoundingBoxd domain(osg::Vec3d(0, 0, 0), osg::Vec3d(4, 1, 1));
    osg::ref_ptr<DeformationGrid> g =
        sampledGrid(osg::Vec3i(16, 2, 2), domain, tmath::bend(toMath(domain), tmath::Axis::X, Pi));
    ASSERT_FALSE(g->isLinear());
    osg::ref_ptr<osg::Geometry> block = makeBlock(domain, 16);
    g->addChild(geodeOf(block.get()).get());

    std::vector<osg::Vec3d> deformed;
    for (const osg::Vec3d& v : verticesOf(*block))
        deformed.push_back(g->deform(v));
    expectBounds(*g, deformed);

    // Close to the exact box of the deformed content (the cells' control-point boxes hug it).
    const osg::BoundingBoxd exact = boxOf(deformed);
    EXPECT_LT(diagonal(g->getDeformedBox()), 1.25 * diagonal(exact));
    // A half-circle bend: the image is not the rest box.
    EXPECT_GT(exact.yMax() - exact.yMin(), 1.5);
}

TEST(NonLinearBoundTest, TorusBoundIsMuchTighterThanRestBound)
{
    // A large flat sheet wrapped onto a small torus.
    const osg::BoundingBoxd domain(osg::Vec3d(0, 0, 0), osg::Vec3d(20, 20, 0.2));
    osg::ref_ptr<DeformationGrid> g = sampledGrid(
        osg::Vec3i(32, 24, 1), domain, tmath::torus(toMath(domain), 2.0, 0.5, 2.0 * Pi, 2.0 * Pi));
    ASSERT_FALSE(g->isLinear());
    osg::ref_ptr<osg::Geometry> sheet = makeBlock(domain, 40);
    osg::ref_ptr<osg::Geode> geode = geodeOf(sheet.get());
    g->addChild(geode.get());

    std::vector<osg::Vec3d> deformed;
    for (const osg::Vec3d& v : verticesOf(*sheet))
        deformed.push_back(g->deform(v));
    expectBounds(*g, deformed);

    const osg::BoundingBoxd exact = boxOf(deformed);
    EXPECT_LT(diagonal(g->getDeformedBox()), 1.25 * diagonal(exact));
    const osg::BoundingSphere rest = geode->getBound();
    EXPECT_LT(g->getBound().radius(), 0.4f * rest.radius());
}

TEST(NonLinearBoundTest, ContentMovedAwayIsBoundedWhereItGoes)
{
    // Bent, shrunk and moved far away: the deformed bound must not be near the rest content.
    const osg::BoundingBoxd domain(osg::Vec3d(-1, -1, -1), osg::Vec3d(1, 1, 1));
    const tmath::Function f = [](const tmath::Vec3& p)
    { return tmath::Vec3(100.0 + 0.1 * p.x, 0.1 * p.y + 0.05 * p.x * p.x, 0.1 * p.z); };
    osg::ref_ptr<DeformationGrid> g = sampledGrid(osg::Vec3i(4, 4, 4), domain, f);
    ASSERT_FALSE(g->isLinear());
    osg::ref_ptr<osg::Geometry> sphere = makeSphere(osg::Vec3(0, 0, 0), 1.0f);
    osg::ref_ptr<osg::Geode> geode = geodeOf(sphere.get());
    g->addChild(geode.get());

    std::vector<osg::Vec3d> deformed;
    for (const osg::Vec3d& v : verticesOf(*sphere))
        deformed.push_back(g->deform(v));
    expectBounds(*g, deformed);
    const osg::BoundingSphere bs = g->getBound();
    EXPECT_FALSE(sphereContains(bs, osg::Vec3d(0, 0, 0)));
    EXPECT_LT(bs.radius(), 0.5f);
}

TEST(NonLinearBoundTest, ContentOutsideTheDomainIsBounded)
{
    Rng rng(41);
    const osg::BoundingBoxd domain(osg::Vec3d(0, 0, 0), osg::Vec3d(1, 1, 1));
    for (int trial = 0; trial < 10; ++trial)
    {
        // A twist over the domain plus random control point noise; content reaches far out.
        osg::ref_ptr<DeformationGrid> g = sampledGrid(
            osg::Vec3i(3, 2, 4), domain, tmath::twist(toMath(domain), tmath::Axis::Z, 1.5));
        std::vector<osg::Vec3d> pts = g->getControlPoints();
        for (osg::Vec3d& p : pts)
            p += rng.vec(-0.1, 0.1);
        g->setControlPoints(pts);
        ASSERT_FALSE(g->isLinear());

        const osg::Vec3d lo = rng.vec(-3.0, 0.2), hi = osg::Vec3d(1, 1, 1) + rng.vec(-0.2, 3.0);
        osg::ref_ptr<osg::Geometry> block = makeBlock(osg::BoundingBoxd(lo, hi), 10);
        g->addChild(geodeOf(block.get()).get());

        std::vector<osg::Vec3d> deformed;
        std::size_t outsideDomain = 0;
        for (const osg::Vec3d& v : verticesOf(*block))
        {
            deformed.push_back(g->deform(v));
            outsideDomain += boxContains(domain, v) ? 0 : 1;
        }
        ASSERT_GT(outsideDomain, deformed.size() / 2);
        expectBounds(*g, deformed);

        // computeDeformedBound of boxes entirely outside the domain.
        for (int m = 0; m < 10; ++m)
        {
            const osg::Vec3d a = rng.vec(-4.0, 5.0);
            const osg::BoundingBoxd local(a, a + rng.vec(0.01, 2.0));
            const osg::BoundingBoxd image = g->computeDeformedBound(local);
            for (int s = 0; s < 50; ++s)
                EXPECT_TRUE(boxContains(image, g->deform(rng.inBox(local))));
        }
    }
}

namespace
{

// root MatrixTransform -> TrilinearTransform (outer) -> MatrixTransform (middle) ->
// DeformationGrid (inner) -> sphere, optionally with the same sphere also directly under outer.
struct NestedScene
{
    osg::ref_ptr<osg::Geometry> sphere;
    osg::ref_ptr<DeformationGrid> inner;
    osg::ref_ptr<osg::MatrixTransform> middle;
    osg::ref_ptr<TrilinearTransform> outer;
    osg::ref_ptr<osg::MatrixTransform> root;
    bool shared = false;

    NestedScene(Rng& rng, bool linearOuter, bool sharedChild) : shared(sharedChild)
    {
        const osg::BoundingBoxd innerDomain(osg::Vec3d(-1, -1, -1), osg::Vec3d(1, 1, 1));
        inner = sampledGrid(osg::Vec3i(8, 2, 2), innerDomain,
                            tmath::bend(toMath(innerDomain), tmath::Axis::X, 2.0));
        sphere = makeSphere(osg::Vec3(0.2f, 0, 0), 1.2f, 24, 12);
        osg::ref_ptr<osg::Geode> geode = geodeOf(sphere.get());
        inner->addChild(geode.get());

        middle = new osg::MatrixTransform(osg::Matrixd::rotate(0.7, osg::Vec3d(1, 2, 3)) *
                                          osg::Matrixd::scale(0.6, 0.7, 0.8) *
                                          osg::Matrixd::translate(1.5, 1.2, 1.4));
        middle->addChild(inner.get());

        outer = new TrilinearTransform;
        outer->setDomain(osg::BoundingBoxd(osg::Vec3d(0, 0, 0), osg::Vec3d(3, 3, 3)));
        osg::Vec3d c[8];
        if (linearOuter)
        {
            // A similarity: osg::Transform::computeBound, which a linear node shares with
            // osg::MatrixTransform, grows the sphere by the images of three axis radii only, a
            // true bound under rotation and uniform scale but not under shear.
            const osg::Matrixd m =
                osg::Matrixd::rotate(rng.uniform(0.0, Pi), rng.direction()) *
                osg::Matrixd::scale(osg::Vec3d(1, 1, 1) * rng.uniform(0.5, 2.0)) *
                osg::Matrixd::translate(rng.vec(-3.0, 3.0));
            for (unsigned int i = 0; i < 8; ++i)
                c[i] = domainCorner(outer->getDomain(), i) * m;
        }
        else
            for (unsigned int i = 0; i < 8; ++i)
                c[i] = domainCorner(outer->getDomain(), i) * 1.5 + rng.vec(-0.8, 0.8);
        outer->setCorners(c);
        outer->addChild(middle.get());
        if (sharedChild)
            outer->addChild(geode.get());

        root = new osg::MatrixTransform(osg::Matrixd::rotate(-0.4, osg::Vec3d(0, 1, 0)) *
                                        osg::Matrixd::translate(-3, 4, 2));
        root->addChild(outer.get());
    }

    // Exact nested evaluation on the CPU: inner, middle matrix, outer, root matrix.
    void check() const
    {
        std::vector<osg::Vec3d> innerImage, outerImage;
        const osg::Matrixd& mb = middle->getMatrix();
        for (const osg::Vec3d& v : verticesOf(*sphere))
        {
            innerImage.push_back(inner->deform(v));
            outerImage.push_back(outer->deform(inner->deform(v) * mb));
            if (shared)
                outerImage.push_back(outer->deform(v));
        }
        expectBounds(*inner, innerImage);
        expectBounds(*outer, outerImage);
        const osg::BoundingSphere bs = root->getBound();
        std::size_t out = 0;
        for (const osg::Vec3d& p : outerImage)
            out += sphereContains(bs, p * root->getMatrix()) ? 0 : 1;
        EXPECT_EQ(out, 0u) << "of " << outerImage.size() << " nested deformed vertices";
    }
};

} // namespace

TEST(NonLinearBoundTest, NestedDeformationsAreBounded)
{
    Rng rng(42);
    for (bool linearOuter : {false, true})
        for (bool shared : {false, true})
        {
            SCOPED_TRACE(std::string(linearOuter ? "linear" : "non-linear") + " outer, " +
                         (shared ? "shared child" : "no shared child"));
            NestedScene scene(rng, linearOuter, shared);
            ASSERT_FALSE(scene.inner->isLinear());
            ASSERT_EQ(scene.outer->isLinear(), linearOuter);
            scene.check();

            // A change of the outer node itself dirties its own bound and the root's.
            scene.outer->setCorner(7, scene.outer->getCorner(7) + osg::Vec3d(2, 2, 2));
            scene.check();
        }
}

// A non-linear DeformationNode measures its children with a ComputeBoundsVisitor; unless it
// also computes their own bounds, the nodes in between keep an uncomputed bound and
// osg::Node::dirtyBound() stops at them, leaving a stale bound above after a change below (a
// control point of a nested grid, a MatrixTransform's matrix, a geometry's vertices).
TEST(NonLinearBoundTest, ChangesBelowAnIntermediateNodeDirtyTheBound)
{
    Rng rng(43);
    NestedScene scene(rng, false, false);
    scene.check();
    {
        SCOPED_TRACE("inner grid changed");
        const osg::BoundingSphere before = scene.root->getBound();
        std::vector<osg::Vec3d> pts = scene.inner->getControlPoints();
        for (osg::Vec3d& p : pts)
            p = p * 1.8 + osg::Vec3d(0.5, 0, 0);
        scene.inner->setControlPoints(pts);
        EXPECT_GT(scene.root->getBound().radius(), before.radius());
        scene.check();
    }
    {
        SCOPED_TRACE("middle matrix changed");
        scene.middle->setMatrix(scene.middle->getMatrix() * osg::Matrixd::translate(-1, 0.5, 2));
        scene.check();
    }
    {
        SCOPED_TRACE("vertices changed");
        osg::Vec3Array* v = static_cast<osg::Vec3Array*>(scene.sphere->getVertexArray());
        for (osg::Vec3& p : *v)
            p = p * 1.5f + osg::Vec3(0.3f, 0.2f, 0.0f);
        v->dirty();
        scene.sphere->dirtyBound();
        scene.check();
    }
}
