// SPDX-License-Identifier: MIT
// The border rules and the strength on the GPU (issue 32): deformed vertex positions read back
// from the vertex shader against the bake (the nodekit's exact CPU evaluation, the oracle of the
// GL tests) for every border rule x cubic interpolation x strength, on random grids displaced far
// beyond their undeformed bounds, with points far outside the domain; and the picture of a lit
// sphere under such a grid against the baked copy drawn by plain OpenSceneGraph.
#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>

#include <support/ImageCompare.h>
#include <support/TestScenes.h>
#include <support/VertexReadback.h>

#include <osg/Geode>
#include <osg/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace osgTrilinear;

namespace
{

const int Side = 48;

const DeformationGrid::BorderRule Rules[3] = {DeformationGrid::LINEAR, DeformationGrid::CLAMPED,
                                              DeformationGrid::ZERO};
const char* const RuleNames[3] = {"linear", "clamped", "zero"};

// A random grid of 2-5 cells per axis whose points move up to `reach` times the domain's size.
osg::ref_ptr<DeformationGrid> randomGrid(std::mt19937& rng, DeformationGrid::Interpolation kind,
                                         DeformationGrid::BorderRule rule, double strength,
                                         double reach)
{
    std::uniform_int_distribution<int> cells(2, 5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    const osg::BoundingBoxd domain(-1.0, -0.5, -0.75, 1.0, 1.5, 0.25);
    EXPECT_TRUE(g->setDomain(domain));
    EXPECT_TRUE(g->setResolution(cells(rng), cells(rng), cells(rng)));
    std::vector<osg::Vec3d> pts = g->getControlPoints();
    for (osg::Vec3d& p : pts)
        p += osg::Vec3d(2.0 * u(rng), 2.0 * u(rng), 1.0 * u(rng)) * reach;
    EXPECT_TRUE(g->setControlPoints(pts));
    EXPECT_TRUE(g->setInterpolation(kind));
    EXPECT_TRUE(g->setBorderRule(rule));
    EXPECT_TRUE(g->setStrength(strength));
    return g;
}

struct Agreement
{
    double gpuVsBake = 0.0;    // in the domain: max |GPU - bake| / domain diagonal
    double gpuVsCpu = 0.0;     // in the domain: max |GPU - deform()| / domain diagonal
    double outside = 0.0;      // beyond the domain: max |GPU - bake| / domain diagonal
    double outsideRatio = 0.0; // beyond: max |GPU - bake| / the float rounding bound (below)
    int compared = 0, comparedOutside = 0;
};

// The sum of the absolute cubic weights at t along one axis (DESIGN.md section 3a's formulas):
// beyond the domain the boundary cell's cubic continues, its weights grow like |t|^3 and cancel,
// and a float evaluation's rounding grows with them.
double absoluteWeights(DeformationGrid::Interpolation kind, double t)
{
    const double t2 = t * t, t3 = t2 * t;
    if (kind == DeformationGrid::CATMULL_ROM)
        return 0.5 * (std::abs(-t + 2 * t2 - t3) + std::abs(2 - 5 * t2 + 3 * t3) +
                      std::abs(t + 4 * t2 - 3 * t3) + std::abs(-t2 + t3));
    return (std::abs((1 - t) * (1 - t) * (1 - t)) + std::abs(4 - 6 * t2 + 3 * t3) +
            std::abs(1 + 3 * t + 3 * t2 - 3 * t3) + std::abs(t3)) /
           6.0;
}

// A bound of float rounding in the GPU's sum of 64 weighted taps at q: a few float epsilons
// (1.2e-7) times the product of the per-axis absolute weight sums times the largest tap
// (relative to the domain centre, as the texture holds it), plus the goal's 1e-5 of the diagonal.
double roundingBound(const DeformationGrid& node, const osg::Vec3d& q)
{
    const math::Grid& g = node.getGrid();
    const math::Vec3 u = g.domain().toUnit(math::Vec3(q.x(), q.y(), q.z()));
    double product = 1.0;
    for (int a = 0; a < 3; ++a)
    {
        const int n = g.resolution()[a];
        const double s = u[a] * n, c = std::min(std::max(std::floor(s), 0.0), double(n - 1));
        product *= absoluteWeights(node.getInterpolation(), s - c);
    }
    double largest = 0.0;
    const math::Vec3 centre = g.domain().center();
    for (int k = -1; k <= g.resolution().z + 1; ++k)
        for (int j = -1; j <= g.resolution().y + 1; ++j)
            for (int i = -1; i <= g.resolution().x + 1; ++i)
                largest = std::max(largest, glm::length(g.extendedPoint(i, j, k) - centre));
    return 1e-5 * g.domain().diagonal() + 8.0 * 1.2e-7 * product * largest;
}

// The points read back through the nodekit's vertex shader against the bake of the same node.
// inside: compare only the points in the domain (HARDWARE B-spline clamps outside it).
Agreement readBack(DeformationGrid& node, DeformationNode::EvaluationMode mode, bool inside,
                   std::mt19937& rng, const std::function<void()>& changeAfterFirstDraw = {})
{
    node.setEvaluationMode(mode);
    const osg::BoundingBoxd d = node.getDomain();
    // Points in the domain widened by half its size on every side, and its corners.
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int c = 0; c < 8; ++c)
        v->push_back(osg::Vec3(d.corner(c)));
    while (int(v->size()) < Side * Side)
        v->push_back(osg::Vec3(d.xMin() + u(rng) * (d.xMax() - d.xMin()),
                               d.yMin() + u(rng) * (d.yMax() - d.yMin()),
                               d.zMin() + u(rng) * (d.zMax() - d.zMin())));
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setVertexArray(v.get());
    geometry->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(v->size())));
    geometry->setCullingActive(false);
    geometry->getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(mode, testsupport::ReadbackValue::Position, Side).get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geometry.get());
    node.removeChildren(0, node.getNumChildren());
    node.addChild(geode.get());

    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Camera> camera = testsupport::makeReadbackCamera(image, Side);
    camera->addChild(&node);
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    viewer->setSceneData(camera.get());
    viewer->renderFrame();
    viewer->renderFrame();
    if (changeAfterFirstDraw)
    {
        changeAfterFirstDraw();
        viewer->renderFrame();
        viewer->renderFrame();
    }

    // The bake of the same node: its vertex array in the same order (float, in the parent space).
    osg::ref_ptr<osg::Node> baked = bakeDeformations(node);
    const osg::Geometry* bakedGeometry =
        baked->asGroup()->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
    const osg::Vec3Array* bv = static_cast<const osg::Vec3Array*>(bakedGeometry->getVertexArray());
    EXPECT_EQ(bv->size(), v->size());

    Agreement a;
    const double diag = (d._max - d._min).length();
    const float* data = reinterpret_cast<const float*>(image->data());
    for (std::size_t i = 0; i < v->size() && i < bv->size(); ++i)
    {
        const osg::Vec3d q((*v)[i]);
        const osg::Vec3d got(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
        const double e = (got - osg::Vec3d((*bv)[i])).length();
        if (d.contains(q))
        {
            a.gpuVsBake = std::max(a.gpuVsBake, e / diag);
            a.gpuVsCpu = std::max(a.gpuVsCpu, (got - node.deform(q)).length() / diag);
            ++a.compared;
        }
        else if (!inside)
        {
            a.outside = std::max(a.outside, e / diag);
            a.outsideRatio = std::max(a.outsideRatio, e / roundingBound(node, q));
            ++a.comparedOutside;
        }
    }
    return a;
}

} // namespace

TEST(BorderStrengthGLTest, GpuPositionsMatchTheBakeForEveryRuleInterpolationAndStrength)
{
    std::mt19937 rng(32);
    std::printf("%-13s %-8s %-8s %5s  %-10s %-10s %-10s %-8s (max error / domain diagonal: in "
                "the domain; beyond it, up to half its size; beyond, over the float rounding "
                "bound)\n",
                "interp", "rule", "mode", "s", "gpu-bake", "gpu-deform", "beyond", "/bound");
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
        for (int r = 0; r < 3; ++r)
            for (double s : {0.0, 0.35, 1.0})
                for (DeformationNode::EvaluationMode mode :
                     {DeformationNode::PRECISE, DeformationNode::HARDWARE})
                {
                    // Points moved by up to twice the domain: far beyond the undeformed bounds.
                    osg::ref_ptr<DeformationGrid> g = randomGrid(rng, kind, Rules[r], s, 1.0);
                    const bool inside =
                        mode == DeformationNode::HARDWARE && kind == DeformationGrid::CUBIC_BSPLINE;
                    const Agreement a = readBack(*g, mode, inside, rng);
                    std::printf("%-13s %-8s %-8s %5.2f  %-10.3g %-10.3g %-10.3g %-8.3g\n",
                                kind == DeformationGrid::CATMULL_ROM ? "catmull-rom" : "b-spline",
                                RuleNames[r],
                                mode == DeformationNode::PRECISE ? "PRECISE" : "HARDWARE", s,
                                a.gpuVsBake, a.gpuVsCpu, a.outside, a.outsideRatio);
                    EXPECT_GT(a.compared, Side * Side / 10);
                    EXPECT_LE(a.gpuVsBake, 1e-5) << RuleNames[r] << " s " << s;
                    EXPECT_LE(a.gpuVsCpu, 1e-5) << RuleNames[r] << " s " << s;
                    if (!inside)
                    {
                        EXPECT_GT(a.comparedOutside, Side * Side / 2);
                        EXPECT_LE(a.outsideRatio, 1.0) << RuleNames[r] << " s " << s;
                    }
                }
}

// A grid first drawn with the linear rule at full strength, then given another rule and a
// strength: the texture's ghost layer and the blended points follow (no stale upload).
TEST(BorderStrengthGLTest, ChangedRuleAndStrengthAreDrawn)
{
    std::mt19937 rng(7);
    for (int r = 1; r < 3; ++r)
    {
        osg::ref_ptr<DeformationGrid> g =
            randomGrid(rng, DeformationGrid::CATMULL_ROM, DeformationGrid::LINEAR, 1.0, 0.6);
        const Agreement a = readBack(*g, DeformationNode::PRECISE, false, rng,
                                     [&]()
                                     {
                                         ASSERT_TRUE(g->setBorderRule(Rules[r]));
                                         ASSERT_TRUE(g->setStrength(0.6));
                                     });
        EXPECT_EQ(g->getBorderRule(), Rules[r]);
        EXPECT_LE(a.gpuVsBake, 1e-5) << RuleNames[r];
        EXPECT_LE(a.gpuVsCpu, 1e-5) << RuleNames[r];
        EXPECT_LE(a.outsideRatio, 1.0) << RuleNames[r];
    }
}

// The picture: a lit sphere under a CLAMPED and a ZERO B-spline and Catmull-Rom grid at a strength,
// drawn by the nodekit, against its bake drawn by plain OpenSceneGraph.
TEST(BorderStrengthGLTest, PictureMatchesTheBakedCopy)
{
    std::mt19937 rng(3);
    const osg::Vec4 background(0.2f, 0.2f, 0.4f, 1.0f);
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
        for (int r = 1; r < 3; ++r)
        {
            osg::ref_ptr<DeformationGrid> g = randomGrid(rng, kind, Rules[r], 0.7, 0.25);
            osg::ref_ptr<osg::Geode> geode = new osg::Geode;
            geode->addDrawable(
                testsupport::makeSphere(osg::Vec3(0.0f, 0.5f, -0.25f), 0.9f, 64, 32));
            g->addChild(geode.get());
            osg::ref_ptr<osg::Node> baked = bakeDeformations(*g);
            // The same grid under the linear ghosts: its picture must differ (so that a GPU
            // that ignored the rule fails the comparison above it).
            osg::ref_ptr<DeformationGrid> linear = new DeformationGrid(*g);
            ASSERT_TRUE(linear->setBorderRule(DeformationGrid::LINEAR));
            osg::ref_ptr<osg::Node> bakedLinear = bakeDeformations(*linear);
            const osg::BoundingSphere bs = baked->getBound();
            RenderOptions o;
            o.width = 160;
            o.height = 120;
            o.computeNearFar = false;
            o.zNear = 0.1;
            o.zFar = 100.0;
            const osg::Vec3d centre(bs.center());
            o.viewMatrix = osg::Matrixd::lookAt(centre + osg::Vec3d(0.0, -3.0, 1.5) * bs.radius(),
                                                centre, osg::Vec3d(0, 0, 1));
            osg::ref_ptr<osg::Image> images[3];
            osg::Node* scenes[3] = {g.get(), baked.get(), bakedLinear.get()};
            resetDeformationStatistics();
            for (int n = 0; n < 3; ++n)
            {
                osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
                ASSERT_TRUE(viewer->valid());
                viewer->setSceneData(scenes[n]);
                viewer->getCamera()->setClearColor(background);
                FrameCapture frame;
                for (int f = 0; f < 2; ++f)
                    frame = viewer->renderFrame();
                ASSERT_TRUE(frame.drawn && frame.color);
                images[n] = frame.color;
                if (n == 0) // drawn by the vertex shader from the grid's texture
                    EXPECT_GE(getDeformationStatistics().uploads, 1u);
            }
            EXPECT_GT(
                testsupport::countNonBackground(*images[0], testsupport::toUByte(background), 8),
                1500u);
            const testsupport::ImageDifference d =
                testsupport::compareImages(*images[1], *images[0], 32, false);
            std::printf("picture %s %s: mean %.3f levels, %.4f of the pixels over 32\n",
                        kind == DeformationGrid::CATMULL_ROM ? "catmull-rom" : "b-spline",
                        RuleNames[r], d.meanAbsDifference, d.fractionOverThreshold);
            EXPECT_TRUE(testsupport::imagesMatch(*images[1], *images[0], 32, 0.005,
                                                 std::string("border_") + RuleNames[r]));
            const testsupport::ImageDifference other =
                testsupport::compareImages(*images[2], *images[0], 32, false);
            std::printf("  against the linear rule's bake: %.4f of the pixels over 32\n",
                        other.fractionOverThreshold);
            EXPECT_GT(other.fractionOverThreshold, 0.01);
        }
}

// A cubic grid with a border rule and a strength nested below another non-linear deformation:
// the inner stage composes it (refined into trilinear cells within the composition tolerance,
// DESIGN.md section 4); the GPU follows the nested bake within that tolerance, and the rule
// moves the result by more than it (the same nesting under the linear rule is farther).
TEST(BorderStrengthGLTest, NestedCubicGridKeepsItsRuleAndStrength)
{
    std::mt19937 rng(11);
    for (int r = 1; r < 3; ++r)
    {
        osg::ref_ptr<DeformationGrid> outer =
            randomGrid(rng, DeformationGrid::TRILINEAR, DeformationGrid::LINEAR, 1.0, 0.15);
        osg::ref_ptr<DeformationGrid> inner =
            randomGrid(rng, DeformationGrid::CATMULL_ROM, Rules[r], 0.8, 0.15);
        const osg::BoundingBoxd d = inner->getDomain();
        std::uniform_real_distribution<double> u(0.0, 1.0);
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        for (int c = 0; c < 8; ++c)
            v->push_back(osg::Vec3(d.corner(c)));
        while (int(v->size()) < Side * Side)
            v->push_back(osg::Vec3(d.xMin() + u(rng) * (d.xMax() - d.xMin()),
                                   d.yMin() + u(rng) * (d.yMax() - d.yMin()),
                                   d.zMin() + u(rng) * (d.zMax() - d.zMin())));
        osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
        geometry->setVertexArray(v.get());
        geometry->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(v->size())));
        geometry->setCullingActive(false);
        geometry->getOrCreateStateSet()->setAttributeAndModes(
            testsupport::makeReadbackProgram(DeformationNode::PRECISE,
                                             testsupport::ReadbackValue::Position, Side)
                .get());
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(geometry.get());
        inner->addChild(geode.get());
        outer->addChild(inner.get());
        osg::ref_ptr<osg::Image> image;
        osg::ref_ptr<osg::Camera> camera = testsupport::makeReadbackCamera(image, Side);
        camera->addChild(outer.get());
        RenderOptions o;
        o.width = 32;
        o.height = 32;
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
        ASSERT_TRUE(viewer->valid());
        viewer->setSceneData(camera.get());
        viewer->renderFrame();
        viewer->renderFrame();

        osg::ref_ptr<DeformationGrid> innerLinear = new DeformationGrid(*inner);
        ASSERT_TRUE(innerLinear->setBorderRule(DeformationGrid::LINEAR));
        const double diag = (d._max - d._min).length();
        const float* data = reinterpret_cast<const float*>(image->data());
        double worst = 0.0, ruleEffect = 0.0;
        for (std::size_t i = 0; i < v->size(); ++i)
        {
            const osg::Vec3d q((*v)[i]);
            const osg::Vec3d exact = outer->deform(inner->deform(q));
            const osg::Vec3d got(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
            worst = std::max(worst, (got - exact).length() / diag);
            ruleEffect = std::max(ruleEffect,
                                  (outer->deform(innerLinear->deform(q)) - exact).length() / diag);
        }
        std::printf("nested catmull-rom %s at 0.8 below a trilinear grid: GPU vs exact %.3g of "
                    "the diagonal (the linear rule would move it by %.3g)\n",
                    RuleNames[r], worst, ruleEffect);
        // The default composition tolerance: 1e-3 of the composed grid's size.
        EXPECT_LE(worst, 2e-3);
        EXPECT_GT(ruleEffect, 5.0 * worst);
    }
}
