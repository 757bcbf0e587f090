// GL tests of the staged evaluation (the outermost non-linear deformation's own grid shared by
// every path below it, a per-path inner stage for nested ones): GPU read-back against the exact
// nested evaluation for depths 1-4, the cost of animating the shared grid and inner nodes, and
// the single-push cull step of every deformation class.
#include <osgTrilinear/Attachment>
#include <osgTrilinear/Capabilities>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Headless>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>
#include <support/TestScenes.h>
#include <support/VertexReadback.h>

#include "NodeTestUtil.h"

#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

using namespace osgTrilinear;
namespace m = osgTrilinear::math;

namespace
{

const int Side = 32; // read-back image side: Side * Side points

osg::ref_ptr<DeformationGrid> sampled(const m::Box& box, const m::IVec3& res, const m::Function& f)
{
    m::Grid g;
    EXPECT_TRUE(m::Grid::sample(res, box, f, g).ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    return node;
}

// A non-linear cuboid over box: its corners pushed about (a taper and a shear of one corner).
osg::ref_ptr<TrilinearTransform> bentCuboid(const osg::BoundingBoxd& box, double amount)
{
    osg::ref_ptr<TrilinearTransform> t = testsupport::bentCuboid(box, amount, 0.3);
    EXPECT_FALSE(t->isLinear());
    return t;
}

// A chain of nodes, root first; the leaf content goes below the last one.
struct Chain
{
    std::vector<osg::ref_ptr<osg::Group>> nodes;
    osg::BoundingBoxd leafBox; // where the leaf points are drawn from (local to the last node)

    osg::Group* root() const { return nodes.front().get(); }

    // The exact nested evaluation: each node's own map, innermost first.
    osg::Vec3d evaluate(osg::Vec3d x) const
    {
        for (auto it = nodes.rbegin(); it != nodes.rend(); ++it)
        {
            if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(it->get()))
                x = d->deform(x);
            else if (const osg::MatrixTransform* mt =
                         dynamic_cast<const osg::MatrixTransform*>(it->get()))
                x = x * mt->getMatrix();
        }
        return x;
    }

    void link()
    {
        for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
            nodes[i]->addChild(nodes[i + 1].get());
    }
};

const m::Box OuterBox(m::Vec3(-2.0, -2.0, -1.0), m::Vec3(2.0, 2.0, 1.0));
const osg::BoundingBoxd UnitBox(-1.0, -1.0, -0.5, 1.0, 1.0, 0.5);

osg::ref_ptr<osg::Group> outerGrid()
{
    return sampled(OuterBox, m::IVec3(8, 8, 2), m::bend(OuterBox, m::Axis::X, 0.9)).get();
}

osg::ref_ptr<osg::Group> matrix(const osg::Matrixd& mat)
{
    return new osg::MatrixTransform(mat);
}

// Depth = the number of non-linear deformations on the path.
Chain chainOfDepth(int depth)
{
    Chain c;
    const osg::Matrixd tilt =
        osg::Matrixd::rotate(0.3, osg::Vec3d(0, 0, 1)) * osg::Matrixd::translate(0.1, -0.1, 0.05);
    const m::Box innerBox(m::Vec3(-1.0, -1.0, -0.5), m::Vec3(1.0, 1.0, 0.5));
    c.nodes.push_back(outerGrid());
    if (depth >= 2)
    {
        c.nodes.push_back(matrix(tilt));
        c.nodes.push_back(bentCuboid(UnitBox, 1.0).get());
    }
    if (depth >= 3)
        c.nodes.push_back(
            sampled(innerBox, m::IVec3(4, 4, 2), m::twist(innerBox, m::Axis::Z, 0.8)).get());
    if (depth >= 4)
    {
        c.nodes.push_back(matrix(osg::Matrixd::scale(0.9, 0.9, 0.9)));
        c.nodes.push_back(bentCuboid(UnitBox, 0.6).get());
    }
    c.nodes.push_back(matrix(osg::Matrixd::translate(0.05, 0.0, 0.0))); // linear below the last
    c.leafBox = osg::BoundingBoxd(-0.9, -0.9, -0.45, 0.85, 0.9, 0.45);
    c.link();
    return c;
}

struct Readback
{
    osg::ref_ptr<osg::Camera> camera;
    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Vec3Array> points;
};

// Points inside the leaf box drawn by a program that writes the deformed eye position (identity
// view and projection: eye space = world space) into a float image.
Readback makeReadback(const Chain& chain, unsigned int seed,
                      DeformationNode::EvaluationMode mode = DeformationNode::PRECISE)
{
    Readback r;
    std::mt19937 rng(seed);
    const osg::BoundingBoxd& b = chain.leafBox;
    std::uniform_real_distribution<double> ux(b.xMin(), b.xMax()), uy(b.yMin(), b.yMax()),
        uz(b.zMin(), b.zMax());
    r.points = new osg::Vec3Array;
    for (int i = 0; i < Side * Side; ++i)
        r.points->push_back(osg::Vec3(ux(rng), uy(rng), uz(rng)));
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setVertexArray(r.points.get());
    g->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(r.points->size())));
    g->setCullingActive(false);
    g->getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(mode, testsupport::ReadbackValue::Position, Side).get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    chain.nodes.back()->addChild(geode.get());

    r.camera = testsupport::makeReadbackCamera(r.image, Side);
    r.camera->addChild(chain.root());
    return r;
}

// The largest distance between the GPU's and the exact nested positions (in eye space: through
// the read-back camera's view matrix, in double), over the diagonal of the exact positions' box.
double relativeReadbackError(const Chain& chain, const Readback& r)
{
    osg::BoundingBoxd box;
    double worst = 0.0;
    const osg::Matrixd view = r.camera->getViewMatrix();
    for (int i = 0; i < Side * Side; ++i)
    {
        const osg::Vec3d expected = chain.evaluate(osg::Vec3d((*r.points)[i])) * view;
        const osg::Vec3d got = testsupport::readbackAt(*r.image, i);
        box.expandBy(expected);
        worst = std::max(worst, (got - expected).length());
    }
    return worst / box.radius() / 2.0;
}

RenderOptions smallView()
{
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    return o;
}

// Two frames (the second with every path's stages in place), then the relative error; 1 when no
// context could be made (so that the test fails).
double renderAndCompare(const Chain& chain, const Readback& r)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(smallView());
    EXPECT_TRUE(viewer->valid());
    if (!viewer->valid())
        return 1.0;
    viewer->setSceneData(r.camera.get());
    viewer->renderFrame();
    viewer->renderFrame();
    return relativeReadbackError(chain, r);
}

} // namespace

class StagedReadbackGLTest : public ::testing::TestWithParam<int>
{
};

TEST_P(StagedReadbackGLTest, MatchesTheExactNestedEvaluation)
{
    const int depth = GetParam();
    Chain chain = chainOfDepth(depth);
    Readback r = makeReadback(chain, 11u + unsigned(depth));
    const double error = renderAndCompare(chain, r);
    std::printf("depth %d: max position error %.3g of the diagonal\n", depth, error);
    // Depths 1 and 2 are exact (the outer grid; one cuboid composed with the linear transforms
    // between). Deeper paths compose the inner deformations with math::compose, whose error is
    // held to 1e-3 of the composed grid's diagonal (ComposeOptions), here measured on the GPU.
    EXPECT_LE(error, depth <= 2 ? 1e-5 : 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Depths, StagedReadbackGLTest, ::testing::Values(1, 2, 3, 4));

TEST(StagedEvaluationGLTest, HardwareOuterStageWithAnInnerStage)
{
    // HARDWARE filters the outer grid (one fetch); the inner stage stays exact. Every point's
    // image lies inside the outer domain, where the filtered fetch does not clamp.
    Chain chain = chainOfDepth(3);
    static_cast<DeformationNode*>(chain.nodes.front().get())
        ->setEvaluationMode(DeformationNode::HARDWARE);
    Readback r = makeReadback(chain, 3u, DeformationNode::HARDWARE);
    const double error = renderAndCompare(chain, r);
    std::printf("HARDWARE, depth 3: max position error %.3g of the diagonal\n", error);
    // Real GPUs filter with about 8 bits of weight precision (docs): 1e-2 holds there.
    EXPECT_LE(error, 1e-2);
}

TEST(StagedEvaluationGLTest, ReadbackSeesABrokenInnerStage)
{
    // The oracle can fail: the same chain with its cuboid moved after the exact reference was
    // taken differs far beyond the tolerance.
    Chain chain = chainOfDepth(2);
    Readback r = makeReadback(chain, 5u);
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(smallView());
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(r.camera.get());
    viewer->renderFrame();
    Chain reference = chainOfDepth(2);
    static_cast<TrilinearTransform*>(chain.nodes[2].get())->setCorner(7, osg::Vec3d(1.5, 1.2, 0.9));
    viewer->renderFrame();
    EXPECT_GT(relativeReadbackError(reference, r), 1e-2);
}

TEST(StagedEvaluationGLTest, CubicGridsAsOuterAndAsInnerStage)
{
    // A cubic grid as the outer stage is evaluated exactly (with a cuboid as inner stage: depth
    // 2, exact); below a trilinear outer grid it is refined into trilinear cells within the
    // composition's tolerance (1e-3 of the inner grid's diagonal), measured here on the GPU.
    const m::Box innerBox(m::Vec3(-1.0, -1.0, -0.5), m::Vec3(1.0, 1.0, 0.5));
    const osg::Matrixd tilt =
        osg::Matrixd::rotate(0.3, osg::Vec3d(0, 0, 1)) * osg::Matrixd::translate(0.1, -0.1, 0.05);
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
    {
        Chain outer;
        outer.nodes = {outerGrid(), matrix(tilt), bentCuboid(UnitBox, 1.0).get()};
        static_cast<DeformationGrid*>(outer.nodes[0].get())->setInterpolation(kind);
        outer.leafBox = osg::BoundingBoxd(-0.9, -0.9, -0.45, 0.85, 0.9, 0.45);
        outer.link();
        Readback r = makeReadback(outer, 21u);
        const double outerError = renderAndCompare(outer, r);

        Chain inner;
        osg::ref_ptr<DeformationGrid> twisted =
            sampled(innerBox, m::IVec3(3, 3, 2), m::twist(innerBox, m::Axis::Z, 1.2));
        twisted->setInterpolation(kind);
        inner.nodes = {outerGrid(), matrix(tilt), twisted.get()};
        inner.leafBox = osg::BoundingBoxd(-0.9, -0.9, -0.45, 0.9, 0.9, 0.45);
        inner.link();
        Readback ri = makeReadback(inner, 22u);
        const double innerError = renderAndCompare(inner, ri);
        std::printf("%s: outer stage error %.3g, refined inner stage error %.3g of the diagonal\n",
                    kind == DeformationGrid::CATMULL_ROM ? "catmull-rom" : "b-spline", outerError,
                    innerError);
        EXPECT_LE(outerError, 1e-5);
        EXPECT_LE(innerError, 1e-3);
    }
}

namespace
{

// Spheres each below its own non-linear cuboid, all below one grid (the paper's helix layout).
struct ManyCuboids
{
    osg::ref_ptr<DeformationGrid> shared;
    std::vector<osg::ref_ptr<TrilinearTransform>> cuboids;

    explicit ManyCuboids(int count)
    {
        shared = static_cast<DeformationGrid*>(outerGrid().get());
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        for (int i = 0; i < 30; ++i)
            v->push_back(osg::Vec3(std::cos(i * 0.2) * 0.8, std::sin(i * 0.2) * 0.8, 0.1 * i / 30));
        g->setVertexArray(v.get());
        g->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_STRIP, 0, GLsizei(v->size())));
        geode->addDrawable(g.get());
        for (int i = 0; i < count; ++i)
        {
            const double x = -1.5 + 3.0 * (i % 8) / 7.0, y = -1.5 + 3.0 * (i / 8) / 7.0;
            osg::ref_ptr<osg::MatrixTransform> place = new osg::MatrixTransform(
                osg::Matrixd::scale(0.15, 0.15, 0.15) * osg::Matrixd::translate(x, y, 0.0));
            osg::ref_ptr<TrilinearTransform> t = bentCuboid(UnitBox, 0.5 + 0.01 * i);
            t->addChild(geode.get());
            place->addChild(t.get());
            shared->addChild(place.get());
            cuboids.push_back(t);
        }
    }
};

} // namespace

TEST(StagedEvaluationGLTest, AnimatingTheSharedGridIsOneUploadAndNoComposition)
{
    ManyCuboids scene(64);
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(smallView());
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(scene.shared.get());
    resetDeformationStatistics();
    viewer->renderFrame();
    // The first frame: the shared grid's texture, and one inner stage per cuboid (uniforms only).
    EXPECT_EQ(getDeformationStatistics().uploads, 1u);
    EXPECT_EQ(getDeformationStatistics().compositions, 64u);
    EXPECT_GE(getDeformationStatistics().cachedPaths, 65u);
    const osg::Vec3d p = scene.shared->getControlPoint(3, 4, 1);
    for (int i = 0; i < 5; ++i)
    {
        resetDeformationStatistics();
        scene.shared->setControlPoint(3, 4, 1, p + osg::Vec3d(0.0, 0.0, 0.05 * (i + 1)));
        viewer->renderFrame();
        EXPECT_EQ(getDeformationStatistics().uploads, 1u) << "frame " << i;
        EXPECT_EQ(getDeformationStatistics().compositions, 0u) << "frame " << i;
    }
    // An inner edit recomposes its own path only.
    resetDeformationStatistics();
    scene.cuboids[10]->setCorner(7, osg::Vec3d(1.2, 1.1, 0.7));
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().compositions, 1u);
    EXPECT_EQ(getDeformationStatistics().uploads, 0u);
}

namespace
{

// Counts the nodes that take CullVisitor's osg::Transform step (a model-view push of their own,
// then DeformationNode::traverse pushes again): deformations must take their own step instead.
class TransformCountingCullVisitor : public osgUtil::CullVisitor
{
public:
    TransformCountingCullVisitor() = default;
    TransformCountingCullVisitor(const TransformCountingCullVisitor& cv) : osgUtil::CullVisitor(cv)
    {
    }
    osgUtil::CullVisitor* clone() const override { return new TransformCountingCullVisitor(*this); }

    void apply(osg::Transform& node) override
    {
        if (dynamic_cast<DeformationNode*>(&node))
            ++deformations;
        else
            ++others;
        osgUtil::CullVisitor::apply(node);
    }

    static int deformations, others;
};
int TransformCountingCullVisitor::deformations = 0;
int TransformCountingCullVisitor::others = 0;

} // namespace

TEST(StagedEvaluationGLTest, EveryDeformationClassTakesTheSinglePushCullStep)
{
    osg::ref_ptr<osgUtil::CullVisitor> saved = osgUtil::CullVisitor::prototype();
    osgUtil::CullVisitor::prototype() = new TransformCountingCullVisitor;
    TransformCountingCullVisitor::deformations = TransformCountingCullVisitor::others = 0;
    {
        // One of each class, non-linear, nested in each other with a matrix in between.
        osg::ref_ptr<osg::Group> grid = outerGrid();
        osg::ref_ptr<Attachment> attachment = new Attachment; // no host: its grid is set directly
        attachment->setResolution(2, 1, 1);
        attachment->setDomain(UnitBox);
        attachment->setControlPoint(1, 1, 1, osg::Vec3d(0.2, 1.3, 0.8));
        ASSERT_FALSE(attachment->isLinear());
        osg::ref_ptr<TrilinearTransform> cuboid = bentCuboid(UnitBox, 1.0);
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform;
        grid->addChild(mt.get());
        mt->addChild(attachment.get());
        attachment->addChild(cuboid.get());
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        v->push_back(osg::Vec3(-0.5, -0.5, 0));
        v->push_back(osg::Vec3(0.5, -0.5, 0));
        v->push_back(osg::Vec3(0, 0.5, 0));
        g->setVertexArray(v.get());
        g->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, 3));
        geode->addDrawable(g.get());
        cuboid->addChild(geode.get());

        RenderOptions o = smallView();
        o.computeNearFar = false;
        o.viewMatrix =
            osg::Matrixd::lookAt(osg::Vec3d(0, -8, 3), osg::Vec3d(), osg::Vec3d(0, 0, 1));
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
        ASSERT_TRUE(viewer->valid());
        viewer->setSceneData(grid.get());
        viewer->renderFrame();
        viewer->renderFrame();
    }
    osgUtil::CullVisitor::prototype() = saved;
    EXPECT_GE(TransformCountingCullVisitor::others, 2) << "the counting visitor was not used";
    EXPECT_EQ(TransformCountingCullVisitor::deformations, 0);
}

namespace
{

// Simulation and geospatial worlds: content far from the origin, seen by a camera at the same
// place. The vertices stay small (OpenSceneGraph's way: a MatrixTransform at the offset carries
// them there in double precision); the deformations' domains and control points are large.
osg::Vec3d worldOffset(double offset)
{
    return osg::Vec3d(offset, 0.3 * offset, -0.2 * offset);
}

m::Box shifted(const m::Box& b, const osg::Vec3d& o)
{
    const m::Vec3 d(o.x(), o.y(), o.z());
    return m::Box(b.min + d, b.max + d);
}

osg::BoundingBoxd shifted(const osg::BoundingBoxd& b, const osg::Vec3d& o)
{
    return osg::BoundingBoxd(b._min + o, b._max + o);
}

enum class FarCase
{
    GridAtOffset,  ///< domain and control points at the offset
    NestedCuboid,  ///< that grid with a non-linear cuboid (also at the offset) below it
    BelowTransform ///< a grid at the origin below a MatrixTransform to the offset
};

Chain farChain(FarCase c, double offset)
{
    const osg::Vec3d o = worldOffset(offset);
    Chain chain;
    if (c == FarCase::BelowTransform)
    {
        chain.nodes.push_back(matrix(osg::Matrixd::translate(o)));
        chain.nodes.push_back(outerGrid());
    }
    else
    {
        const m::Box box = shifted(OuterBox, o);
        chain.nodes.push_back(sampled(box, m::IVec3(8, 8, 2), m::bend(box, m::Axis::X, 0.9)).get());
        if (c == FarCase::NestedCuboid)
        {
            // bentCuboid() bends relative to the origin: build it there, then move its domain
            // and corners to the offset.
            osg::ref_ptr<TrilinearTransform> t = bentCuboid(UnitBox, 1.0);
            osg::Vec3d corners[8];
            for (unsigned int i = 0; i < 8; ++i)
                corners[i] = t->getCorner(i) + o;
            t->setDomain(shifted(UnitBox, o));
            t->setCorners(corners);
            chain.nodes.push_back(t.get());
        }
        chain.nodes.push_back(matrix(osg::Matrixd::translate(o)));
    }
    chain.leafBox = osg::BoundingBoxd(-0.9, -0.9, -0.45, 0.85, 0.9, 0.45);
    chain.link();
    return chain;
}

double farError(FarCase c, double offset,
                DeformationNode::EvaluationMode mode = DeformationNode::PRECISE)
{
    Chain chain = farChain(c, offset);
    static_cast<DeformationNode*>(chain.nodes[c == FarCase::BelowTransform ? 1 : 0].get())
        ->setEvaluationMode(mode);
    Readback r = makeReadback(chain, 21u, mode);
    r.camera->setViewMatrix(osg::Matrixd::translate(-worldOffset(offset)));
    return renderAndCompare(chain, r);
}

} // namespace

class LargeCoordinatesGLTest : public ::testing::TestWithParam<double>
{
};

TEST_P(LargeCoordinatesGLTest, PositionsStayPreciseFarFromTheOrigin)
{
    const double offset = GetParam();
    const double grid = farError(FarCase::GridAtOffset, offset);
    const double nested = farError(FarCase::NestedCuboid, offset);
    const double below = farError(FarCase::BelowTransform, offset);
    const double hardware = farError(FarCase::NestedCuboid, offset, DeformationNode::HARDWARE);
    std::printf("offset %.3g: error / diagonal: grid at the offset %.3g, nested cuboid %.3g, "
                "below a MatrixTransform %.3g, nested cuboid in HARDWARE mode %.3g\n",
                offset, grid, nested, below, hardware);
    EXPECT_LE(grid, 1e-5);
    EXPECT_LE(nested, 1e-5);
    EXPECT_LE(below, 1e-5);
    // llvmpipe filters with float weights; real GPUs with about 8 bits (1e-2 holds there).
    EXPECT_LE(hardware, 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Offsets, LargeCoordinatesGLTest,
                         ::testing::Values(0.0, 1e3, 1e5, 1e6, 6.4e6, 1e8));

namespace
{

// The nested case drawn lit by the default program, seen from a camera at the offset (near/far
// computed from the deformed bound), on the GPU path or on the CPU path.
osg::ref_ptr<osg::Image> renderFar(double offset, bool cpu)
{
    Chain chain = farChain(FarCase::NestedCuboid, offset);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(nodetest::makeSphere(osg::Vec3(0, 0, 0), 0.8f, 32, 16).get());
    osg::ref_ptr<osg::Material> material = new osg::Material;
    material->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.9f, 0.6f, 0.2f, 1.0f));
    material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.5f, 0.5f, 0.5f, 1.0f));
    material->setShininess(osg::Material::FRONT_AND_BACK, 24.0f);
    geode->getOrCreateStateSet()->setAttributeAndModes(material.get());
    chain.nodes.back()->addChild(geode.get());
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    const osg::Vec3d at = worldOffset(offset);
    o.viewMatrix = osg::Matrixd::lookAt(at + osg::Vec3d(0.5, -6.0, 3.0), at, osg::Vec3d(0, 0, 1));
    setCpuDeformationForced(cpu);
    osg::ref_ptr<osg::Image> image = renderToImage(chain.root(), o);
    setCpuDeformationForced(false);
    return image;
}

} // namespace

TEST(LargeCoordinatesImageGLTest, ImagesFarFromTheOriginMatchTheOriginCase)
{
    for (bool cpu : {false, true})
    {
        osg::ref_ptr<osg::Image> origin = renderFar(0.0, cpu);
        ASSERT_TRUE(origin);
        const osg::Vec4ub background(51, 51, 102, 255);
        EXPECT_GT(testsupport::countNonBackground(*origin, background, 8), 500u);
        for (double offset : {1e5, 6.4e6, 1e8})
        {
            osg::ref_ptr<osg::Image> far = renderFar(offset, cpu);
            ASSERT_TRUE(far);
            const testsupport::ImageDifference d = testsupport::compareImages(*origin, *far, 8);
            std::printf("%s, offset %.3g: %.4f of the pixels differ by more than 8, mean "
                        "difference %.3f\n",
                        cpu ? "CPU path" : "GPU path", offset, d.fractionOverThreshold,
                        d.meanAbsDifference);
            EXPECT_LE(d.fractionOverThreshold, 0.01) << offset;
            EXPECT_LE(d.meanAbsDifference, 0.02 * 255.0) << offset;
        }
    }
}

TEST(LargeCoordinatesPickingGLTest, HitsLieOnTheDeformedTrianglesFarFromTheOrigin)
{
    for (double offset : {0.0, 6.4e6, 1e8})
    {
        Chain chain = farChain(FarCase::NestedCuboid, offset);
        osg::ref_ptr<osg::Geometry> sphere = nodetest::makeSphere(osg::Vec3(), 0.8f, 32, 16);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(sphere.get());
        chain.nodes.back()->addChild(geode.get());
        // A segment through the middle of the deformed content, along y.
        const osg::Vec3d centre = chain.evaluate(osg::Vec3d());
        osg::ref_ptr<osgUtil::LineSegmentIntersector> picker = new osgUtil::LineSegmentIntersector(
            centre - osg::Vec3d(0.0, 10.0, 0.0), centre + osg::Vec3d(0.0, 10.0, 0.0));
        osgUtil::IntersectionVisitor iv(picker.get());
        chain.root()->accept(iv);
        ASSERT_TRUE(picker->containsIntersections()) << offset;
        const osgUtil::LineSegmentIntersector::Intersection& hit =
            *picker->getIntersections().begin();
        EXPECT_EQ(hit.drawable.get(), sphere.get()) << "hits report the original drawable";
        ASSERT_EQ(hit.indexList.size(), 3u);
        // The hit against the same triangle of the exact nested evaluation (in double).
        const osg::Vec3Array* v = static_cast<const osg::Vec3Array*>(sphere->getVertexArray());
        osg::Vec3d onTriangle;
        for (int i = 0; i < 3; ++i)
            onTriangle += chain.evaluate(osg::Vec3d((*v)[hit.indexList[i]])) * hit.ratioList[i];
        const double error = (hit.getWorldIntersectPoint() - onTriangle).length();
        std::printf("offset %.3g: picked point %.3g from the exact deformed triangle\n", offset,
                    error);
        EXPECT_LE(error, 1e-5) << offset;
    }
}
