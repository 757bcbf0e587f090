// SPDX-License-Identifier: MIT
// Reads the deformed vertex positions back from the GPU (one point per vertex into a float
// render target) and compares them with the exact CPU evaluation.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <support/VertexReadback.h>

#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace osgTrilinear;

namespace
{

const int Width = 64, Height = 64;

struct Readback
{
    osg::ref_ptr<osg::Camera> camera;
    osg::ref_ptr<osg::Image> image;
};

Readback makeReadback(osg::Node* scene)
{
    Readback r;
    r.camera = testsupport::makeReadbackCamera(r.image, Width);
    r.camera->addChild(scene);
    return r;
}

// drawnBefore: the grid is first drawn with that interpolation, then changed to kind.
double readbackError(DeformationNode::EvaluationMode mode, double& size,
                     DeformationGrid::Interpolation kind = DeformationGrid::TRILINEAR,
                     DeformationGrid::Interpolation drawnBefore = DeformationGrid::TRILINEAR)
{
    namespace m = osgTrilinear::math;
    const m::Box box(m::Vec3(-1.0, -1.0, -0.5), m::Vec3(1.0, 1.0, 0.5));
    m::Grid g;
    EXPECT_TRUE(m::Grid::sample(m::IVec3(8, 8, 4), box, m::twist(box, m::Axis::Z, 1.0), g).ok());
    m::Grid bent;
    EXPECT_TRUE(m::Grid::sample(m::IVec3(8, 8, 4), box, m::bend(box, m::Axis::X, 0.8), bent).ok());
    // A non-linear grid made of both, as control points (exactly what the GPU holds).
    std::vector<m::Vec3> pts(g.pointCount());
    for (std::size_t i = 0; i < pts.size(); ++i)
        pts[i] = bent.evaluate(g.points()[i]);
    EXPECT_TRUE(g.setPoints(pts).ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    node->setInterpolation(drawnBefore);
    node->setEvaluationMode(mode);
    size = glm::length(box.size());

    // Points inside the domain, and some outside it (PRECISE extrapolates).
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-1.2, 1.2), uz(-0.6, 0.6);
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int i = 0; i < Width * Height; ++i)
        v->push_back(osg::Vec3(ux(rng), ux(rng), uz(rng)));
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setVertexArray(v.get());
    geometry->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(v->size())));
    geometry->setCullingActive(false);
    geometry->getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(mode, testsupport::ReadbackValue::Position, Width).get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geometry.get());
    node->addChild(geode.get());

    Readback r = makeReadback(node.get());
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    viewer->setSceneData(r.camera.get());
    viewer->renderFrame();
    viewer->renderFrame();
    if (kind != drawnBefore)
    {
        node->setInterpolation(kind);
        viewer->renderFrame();
        viewer->renderFrame();
    }

    // HARDWARE B-spline clamps outside the domain; HARDWARE Catmull-Rom takes the exact path.
    const bool inside = mode == DeformationNode::PRECISE || kind == DeformationGrid::CATMULL_ROM;
    double worst = 0.0;
    int compared = 0;
    const float* data = reinterpret_cast<const float*>(r.image->data());
    for (int i = 0; i < Width * Height; ++i)
    {
        const osg::Vec3d q((*v)[i]);
        // HARDWARE clamps outside the domain: compare it inside only.
        if (!inside && !node->getDomain().contains(q))
            continue;
        const osg::Vec3d expected = node->deform(q);
        const osg::Vec3d got(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
        worst = std::max(worst, (got - expected).length());
        ++compared;
    }
    EXPECT_GT(compared, Width * Height / 3);
    return worst;
}

} // namespace

TEST(PositionReadbackGLTest, PreciseModeMatchesCpuWithinOneHundredThousandthOfTheDomain)
{
    double size = 0.0;
    const double error = readbackError(DeformationNode::PRECISE, size);
    std::printf("PRECISE: max position error %.3g (%.3g of the domain diagonal)\n", error,
                error / size);
    EXPECT_LE(error, 1e-5 * size);
}

TEST(PositionReadbackGLTest, HardwareModeErrorIsReported)
{
    double size = 0.0;
    const double error = readbackError(DeformationNode::HARDWARE, size);
    std::printf(
        "HARDWARE: max position error %.3g (%.3g of the domain diagonal) on this renderer\n", error,
        error / size);
    // llvmpipe filters with full float weights; real GPUs with about 8 bits (docs/PLATFORM.md).
    EXPECT_LE(error, 1e-2 * size);
}

// Cubic grids (docs/DESIGN.md section 3a): the same grid under Catmull-Rom and the B-spline, the
// GPU against the CPU's cubic evaluation, inside the domain and beyond it (PRECISE extrapolates
// with the boundary cell's cubic).
TEST(PositionReadbackGLTest, CubicGridsMatchTheCpuInBothModes)
{
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
        for (DeformationNode::EvaluationMode mode :
             {DeformationNode::PRECISE, DeformationNode::HARDWARE})
        {
            double size = 0.0;
            const double error = readbackError(mode, size, kind);
            std::printf("%s %s: max position error %.3g of the domain diagonal\n",
                        kind == DeformationGrid::CATMULL_ROM ? "catmull-rom" : "b-spline",
                        mode == DeformationNode::PRECISE ? "PRECISE" : "HARDWARE", error / size);
            // HARDWARE B-spline: eight filtered fetches, exact with llvmpipe's float weights.
            EXPECT_LE(error, 1e-5 * size);
        }
}

// The program is specialised to the grid's interpolation (OSGTRILINEAR_INTERPOLATION): a grid
// drawn with one interpolation and then changed to another is drawn by the new one's program
// (every define value once in each mode; each change compiles a program variant).
TEST(PositionReadbackGLTest, ChangedInterpolationIsDrawnByItsProgram)
{
    struct Change
    {
        DeformationGrid::Interpolation before, after;
        DeformationNode::EvaluationMode mode;
    };
    const Change changes[4] = {
        {DeformationGrid::TRILINEAR, DeformationGrid::CUBIC_BSPLINE, DeformationNode::PRECISE},
        {DeformationGrid::CUBIC_BSPLINE, DeformationGrid::CATMULL_ROM, DeformationNode::HARDWARE},
        {DeformationGrid::CATMULL_ROM, DeformationGrid::TRILINEAR, DeformationNode::PRECISE},
        {DeformationGrid::TRILINEAR, DeformationGrid::CUBIC_BSPLINE, DeformationNode::HARDWARE}};
    for (const Change& c : changes)
    {
        double size = 0.0;
        const double error = readbackError(c.mode, size, c.after, c.before);
        EXPECT_LE(error, 1e-5 * size)
            << "interpolation " << c.before << " then " << c.after << ", mode " << c.mode;
    }
}
