// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The linear fast path: a parallelepiped TrilinearTransform and an affine DeformationGrid behave
// like an osg::MatrixTransform with the matrix that takes the domain corners to the cuboid's
// corners (derived here from the points, never read from the node).
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>

#include "NodeTestUtil.h"

#include <osg/ComputeBoundsVisitor>
#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osg/PositionAttitudeTransform>
#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>
#include <osgUtil/RenderStage>
#include <osgUtil/StateGraph>
#include <osgUtil/UpdateVisitor>

#include <gtest/gtest.h>

using namespace nodetest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::DeformationNode;
using osgTrilinear::TrilinearTransform;

namespace
{

// One random linear deformation node and the matrix it must act as.
struct LinearCase
{
    osg::ref_ptr<DeformationNode> node;
    osg::Matrixd expected;
};

LinearCase randomLinearTransform(Rng& rng)
{
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    const osg::BoundingBoxd d = rng.box();
    t->setDomain(d);
    osg::Vec3d c[8];
    randomParallelepiped(rng, c);
    t->setCorners(c);
    return {t, expectedAffine(c, d)};
}

LinearCase randomAffineGrid(Rng& rng)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    const osg::BoundingBoxd d = rng.box();
    g->setDomain(d);
    const osg::Vec3i n(1 + int(rng.uniform(0, 3.99)), 1 + int(rng.uniform(0, 3.99)),
                       1 + int(rng.uniform(0, 3.99)));
    g->setResolution(n.x(), n.y(), n.z());
    const osg::Matrixd a = randomAffine(rng);
    std::vector<osg::Vec3d> pts;
    for (int k = 0; k <= n.z(); ++k)
        for (int j = 0; j <= n.y(); ++j)
            for (int i = 0; i <= n.x(); ++i)
                pts.push_back(osg::Vec3d(d.xMin() + (d.xMax() - d.xMin()) * i / n.x(),
                                         d.yMin() + (d.yMax() - d.yMin()) * j / n.y(),
                                         d.zMin() + (d.zMax() - d.zMin()) * k / n.z()) *
                              a);
    g->setControlPoints(pts);
    return {g, a};
}

LinearCase randomCase(Rng& rng, int trial)
{
    return trial % 2 ? randomAffineGrid(rng) : randomLinearTransform(rng);
}

// root MatrixTransform -> PositionAttitudeTransform -> transform -> geode(geometry).
struct Scene
{
    osg::ref_ptr<osg::MatrixTransform> root;
    osg::ref_ptr<osg::Geode> child;
};

Scene makeScene(osg::Transform* transform, osg::Geometry* geom, const osg::Matrixd& rootMatrix)
{
    Scene s;
    s.root = new osg::MatrixTransform(rootMatrix);
    osg::ref_ptr<osg::PositionAttitudeTransform> pat = new osg::PositionAttitudeTransform;
    pat->setPosition(osg::Vec3d(1.0, -2.0, 0.5));
    pat->setAttitude(osg::Quat(0.8, osg::Vec3d(0.3, 1.0, -0.2)));
    pat->setScale(osg::Vec3d(1.5, 0.75, 1.2));
    pat->setPivotPoint(osg::Vec3d(0.2, 0.1, -0.3));
    s.root->addChild(pat.get());
    pat->addChild(transform);
    s.child = new osg::Geode;
    s.child->addDrawable(geom);
    transform->addChild(s.child.get());
    return s;
}

osg::ref_ptr<osg::Geometry> geometryFor(Rng& rng)
{
    return makeSphere(osg::Vec3(rng.vec(-1.0, 1.0)), float(rng.uniform(0.5, 2.0)), 20, 12);
}

osg::BoundingBox computeBounds(osg::Node* node)
{
    osg::ComputeBoundsVisitor cbv;
    node->accept(cbv);
    return cbv.getBoundingBox();
}

struct Hit
{
    osg::Vec3d world;
    const osg::Drawable* drawable;
    unsigned int primitive;
};

std::vector<Hit> intersect(osg::Node* root, const osg::Vec3d& start, const osg::Vec3d& end)
{
    osg::ref_ptr<osgUtil::LineSegmentIntersector> lsi =
        new osgUtil::LineSegmentIntersector(start, end);
    osgUtil::IntersectionVisitor iv(lsi.get());
    root->accept(iv);
    std::vector<Hit> hits;
    for (const osgUtil::LineSegmentIntersector::Intersection& i : lsi->getIntersections())
        hits.push_back({i.getWorldIntersectPoint(), i.drawable.get(), i.primitiveIndex});
    return hits;
}

// Culls a scene without a GL context; returns the model-view matrix of each drawn leaf and
// whether any StateSet was pushed (a state graph below the root).
struct CullResult
{
    std::vector<osg::Matrixd> modelViews;
    bool extraState = false;
};

void collectLeaves(osgUtil::RenderBin* bin, CullResult& out)
{
    for (osgUtil::StateGraph* sg : bin->getStateGraphList())
    {
        if (sg->getStateSet() != nullptr)
            out.extraState = true;
        for (const osg::ref_ptr<osgUtil::RenderLeaf>& leaf : sg->_leaves)
            out.modelViews.push_back(*leaf->_modelview);
    }
    for (auto& entry : bin->getRenderBinList())
        collectLeaves(entry.second.get(), out);
}

CullResult cull(osg::Node* root)
{
    osg::ref_ptr<osgUtil::CullVisitor> cv = new osgUtil::CullVisitor;
    osg::ref_ptr<osgUtil::StateGraph> stateGraph = new osgUtil::StateGraph;
    osg::ref_ptr<osgUtil::RenderStage> stage = new osgUtil::RenderStage;
    osg::ref_ptr<osg::Viewport> viewport = new osg::Viewport(0, 0, 640, 480);
    stage->setViewport(viewport.get());
    cv->setStateGraph(stateGraph.get());
    cv->setRenderStage(stage.get());
    cv->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    cv->setCullingMode(osg::CullSettings::NO_CULLING);
    cv->pushViewport(viewport.get());
    osg::ref_ptr<osg::RefMatrix> proj =
        new osg::RefMatrix(osg::Matrixd::perspective(40.0, 640.0 / 480.0, 0.1, 1000.0));
    osg::ref_ptr<osg::RefMatrix> view = new osg::RefMatrix(
        osg::Matrixd::lookAt(osg::Vec3d(3, -40, 10), osg::Vec3d(0, 0, 0), osg::Vec3d(0, 0, 1)));
    cv->pushProjectionMatrix(proj.get());
    cv->pushModelViewMatrix(view.get(), osg::Transform::ABSOLUTE_RF);
    root->accept(*cv);
    cv->popModelViewMatrix();
    cv->popProjectionMatrix();
    cv->popViewport();

    CullResult out;
    collectLeaves(stage.get(), out);
    for (const auto& child : stateGraph->_children)
        if (child.second->getStateSet() != nullptr)
            out.extraState = true;
    return out;
}

} // namespace

TEST(LinearPathTest, NodesAreLinearWithTheExpectedMatrix)
{
    Rng rng(51);
    for (int trial = 0; trial < 100; ++trial)
    {
        const LinearCase c = randomCase(rng, trial);
        ASSERT_TRUE(c.node->isLinear()) << "trial " << trial;
        const double scale = 1.0 + maxAbs(c.expected);

        osg::Matrix m;
        EXPECT_TRUE(c.node->computeLocalToWorldMatrix(m, nullptr));
        EXPECT_LT(maxDiff(m, c.expected), 1e-10 * scale) << "trial " << trial;

        // RELATIVE_RF accumulates onto what is above, like MatrixTransform.
        const osg::Matrixd above = randomAffine(rng);
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(c.expected);
        osg::Matrix fromNode = above, fromMatrixTransform = above;
        c.node->computeLocalToWorldMatrix(fromNode, nullptr);
        mt->computeLocalToWorldMatrix(fromMatrixTransform, nullptr);
        EXPECT_LT(maxDiff(fromNode, fromMatrixTransform), 1e-9 * scale * (1.0 + maxAbs(above)));

        osg::Matrix inverseNode = above, inverseMatrixTransform = above;
        EXPECT_TRUE(c.node->computeWorldToLocalMatrix(inverseNode, nullptr));
        mt->computeWorldToLocalMatrix(inverseMatrixTransform, nullptr);
        EXPECT_LT(maxDiff(inverseNode, inverseMatrixTransform),
                  1e-8 * (1.0 + maxAbs(inverseMatrixTransform)));

        // The deformation of a point is the matrix.
        for (int n = 0; n < 5; ++n)
        {
            const osg::Vec3d q = rng.vec(-5.0, 5.0);
            EXPECT_LT((c.node->deform(q) - q * c.expected).length(),
                      1e-10 * scale * (1.0 + q.length()));
        }
    }
}

TEST(LinearPathTest, AbsoluteReferenceFrameReplacesTheMatrix)
{
    Rng rng(52);
    const LinearCase c = randomLinearTransform(rng);
    c.node->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(c.expected);
    mt->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    osg::Matrix a = randomAffine(rng), b = a;
    c.node->computeLocalToWorldMatrix(a, nullptr);
    mt->computeLocalToWorldMatrix(b, nullptr);
    EXPECT_LT(maxDiff(a, b), 1e-10 * (1.0 + maxAbs(b)));
}

TEST(LinearPathTest, SceneQueriesMatchMatrixTransform)
{
    Rng rng(53);
    for (int trial = 0; trial < 40; ++trial)
    {
        SCOPED_TRACE("trial " + std::to_string(trial));
        const LinearCase c = randomCase(rng, trial);
        ASSERT_TRUE(c.node->isLinear());
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(c.expected);
        osg::ref_ptr<osg::Geometry> geom = geometryFor(rng);
        const osg::Matrixd rootMatrix = randomAffine(rng);
        Scene a = makeScene(c.node.get(), geom.get(), rootMatrix);
        Scene b = makeScene(mt.get(), geom.get(), rootMatrix);

        // World matrices of the child.
        const osg::MatrixList wa = a.child->getWorldMatrices();
        const osg::MatrixList wb = b.child->getWorldMatrices();
        ASSERT_EQ(wa.size(), 1u);
        ASSERT_EQ(wb.size(), 1u);
        const double scale = 1.0 + maxAbs(wb[0]);
        EXPECT_LT(maxDiff(wa[0], wb[0]), 1e-9 * scale);

        // ComputeBoundsVisitor boxes (float) and bounding spheres (float).
        const osg::BoundingBox ba = computeBounds(a.root.get());
        const osg::BoundingBox bb = computeBounds(b.root.get());
        ASSERT_TRUE(bb.valid());
        const double tol = 1e-5 * (1.0 + bb.radius() + bb.center().length());
        EXPECT_LT((ba._min - bb._min).length(), tol);
        EXPECT_LT((ba._max - bb._max).length(), tol);
        const osg::BoundingSphere sa = a.root->getBound();
        const osg::BoundingSphere sb = b.root->getBound();
        EXPECT_LT((sa.center() - sb.center()).length(), tol);
        EXPECT_NEAR(sa.radius(), sb.radius(), tol);
        const osg::BoundingSphere na = c.node->getBound(), nb = mt->getBound();
        EXPECT_LT((na.center() - nb.center()).length(), tol);
        EXPECT_NEAR(na.radius(), nb.radius(), tol);

        // Intersections: segments from outside the bound through a point inside the (convex)
        // transformed sphere, half-way between a world vertex and the world centre; each one
        // crosses the surface twice.
        const std::vector<osg::Vec3d> verts = verticesOf(*geom);
        const osg::Vec3d centre = osg::Vec3d(geom->getBound().center()) * wb[0];
        std::size_t total = 0;
        for (int s = 0; s < 20; ++s)
        {
            const osg::Vec3d vertex = verts[std::size_t(rng.uniform(0.0, double(verts.size())))];
            const osg::Vec3d target = (vertex * wb[0] + centre) * 0.5;
            const osg::Vec3d start = target + rng.direction() * (3.0 * bb.radius());
            const osg::Vec3d end = target * 2.0 - start;
            const std::vector<Hit> ha = intersect(a.root.get(), start, end);
            const std::vector<Hit> hb = intersect(b.root.get(), start, end);
            ASSERT_EQ(ha.size(), hb.size()) << "segment " << s;
            for (std::size_t h = 0; h < ha.size(); ++h)
            {
                EXPECT_LT((ha[h].world - hb[h].world).length(), 1e-6 * (1.0 + bb.radius()));
                EXPECT_EQ(ha[h].drawable, hb[h].drawable);
                EXPECT_EQ(ha[h].drawable, geom.get());
                EXPECT_EQ(ha[h].primitive, hb[h].primitive);
            }
            total += ha.size();
        }
        EXPECT_GE(total, 2u * 20u); // the segments do cross the content
    }
}

TEST(LinearPathTest, CullMatchesMatrixTransformAndAddsNoState)
{
    Rng rng(54);
    for (int trial = 0; trial < 10; ++trial)
    {
        SCOPED_TRACE("trial " + std::to_string(trial));
        const LinearCase c = randomCase(rng, trial);
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(c.expected);
        osg::ref_ptr<osg::Geometry> geom = geometryFor(rng);
        const osg::Matrixd rootMatrix = osg::Matrixd::rotate(0.3, osg::Vec3d(0, 0, 1));
        Scene a = makeScene(c.node.get(), geom.get(), rootMatrix);
        Scene b = makeScene(mt.get(), geom.get(), rootMatrix);

        const CullResult ra = cull(a.root.get());
        const CullResult rb = cull(b.root.get());
        ASSERT_EQ(rb.modelViews.size(), 1u);
        ASSERT_EQ(ra.modelViews.size(), rb.modelViews.size());
        EXPECT_LT(maxDiff(ra.modelViews[0], rb.modelViews[0]),
                  1e-9 * (1.0 + maxAbs(rb.modelViews[0])));
        EXPECT_FALSE(ra.extraState);
        EXPECT_EQ(c.node->getStateSet(), nullptr);
        EXPECT_EQ(a.child->getStateSet(), nullptr);
        EXPECT_EQ(geom->getStateSet(), nullptr);
    }
}

TEST(LinearPathTest, TraversalsAddNoStateSet)
{
    Rng rng(55);
    for (int trial = 0; trial < 10; ++trial)
    {
        const LinearCase c = randomCase(rng, trial);
        osg::ref_ptr<osg::Geometry> geom = geometryFor(rng);
        Scene a = makeScene(c.node.get(), geom.get(), randomAffine(rng));

        osg::NodeVisitor all(osg::NodeVisitor::TRAVERSE_ALL_CHILDREN);
        a.root->accept(all);
        osgUtil::UpdateVisitor update;
        a.root->accept(update);
        computeBounds(a.root.get());
        a.root->getBound();
        a.child->getWorldMatrices();
        intersect(a.root.get(), osg::Vec3d(-100, -100, -100), osg::Vec3d(100, 100, 100));

        EXPECT_EQ(c.node->getStateSet(), nullptr);
        EXPECT_EQ(a.child->getStateSet(), nullptr);
        EXPECT_EQ(geom->getStateSet(), nullptr);
        EXPECT_EQ(a.root->getStateSet(), nullptr);
    }
}

TEST(LinearPathTest, NestedLinearNodesComposeLikeMatrices)
{
    Rng rng(56);
    for (int trial = 0; trial < 20; ++trial)
    {
        // grid -> transform -> geode against MatrixTransform -> MatrixTransform -> geode.
        const LinearCase outer = randomAffineGrid(rng);
        const LinearCase inner = randomLinearTransform(rng);
        osg::ref_ptr<osg::Geometry> geom = geometryFor(rng);
        osg::ref_ptr<osg::Geode> ga = new osg::Geode, gb = new osg::Geode;
        ga->addDrawable(geom.get());
        gb->addDrawable(geom.get());
        outer.node->addChild(inner.node.get());
        inner.node->addChild(ga.get());
        osg::ref_ptr<osg::MatrixTransform> mo = new osg::MatrixTransform(outer.expected);
        osg::ref_ptr<osg::MatrixTransform> mi = new osg::MatrixTransform(inner.expected);
        mo->addChild(mi.get());
        mi->addChild(gb.get());

        const osg::Matrixd wa = ga->getWorldMatrices()[0];
        const osg::Matrixd wb = gb->getWorldMatrices()[0];
        EXPECT_LT(maxDiff(wa, wb), 1e-9 * (1.0 + maxAbs(wb)));
        const osg::BoundingSphere sa = outer.node->getBound(), sb = mo->getBound();
        const double tol = 1e-5 * (1.0 + sb.radius() + sb.center().length());
        EXPECT_LT((sa.center() - sb.center()).length(), tol);
        EXPECT_NEAR(sa.radius(), sb.radius(), tol);
        // Every vertex, deformed on the CPU through both nodes, is where the matrices put it (the
        // bound itself is OSG's, compared above: under shear it need not hold every vertex).
        for (const osg::Vec3d& v : verticesOf(*geom))
        {
            const osg::Vec3d p = outer.node->deform(inner.node->deform(v));
            EXPECT_LT((p - v * wb).length(), 1e-9 * (1.0 + p.length()));
        }
    }
}
