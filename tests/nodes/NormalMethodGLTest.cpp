// SPDX-License-Identifier: MIT
// The normal methods of docs/DESIGN.md section 5, read back from the GPU: DIRECT n' = J n and
// TANGENT_SPACE n' = cof(J) n against the math core's analytic Jacobian, orthogonality, and
// continuity across a cell border.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/headless/Headless>

#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>

#include <support/VertexReadback.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace osgTrilinear;

namespace
{

const int Size = 32; // points are read back into a Size x Size float image

// A coarse non-linear grid: a random perturbation of a 3x2x2 lattice (cell borders at x = 1/3,
// 2/3).
osg::ref_ptr<DeformationGrid> coarseGrid()
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setResolution(3, 2, 2);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> d(-0.06, 0.06);
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 3; ++i)
                g->setControlPoint(
                    i, j, k, g->getControlPoint(i, j, k) + osg::Vec3d(d(rng), d(rng), d(rng)));
    EXPECT_FALSE(g->isLinear());
    return g;
}

// The GPU's deformed normals of the given points (object coordinates) and normals.
// The points go under grid; the camera draws root (grid itself when null).
std::vector<osg::Vec3d> gpuNormals(DeformationGrid* grid, const std::vector<osg::Vec3d>& points,
                                   const std::vector<osg::Vec3d>& normals,
                                   osg::Node* root = nullptr)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array, n = new osg::Vec3Array;
    for (std::size_t i = 0; i < points.size(); ++i)
    {
        v->push_back(osg::Vec3(points[i]));
        n->push_back(osg::Vec3(normals[i]));
    }
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setVertexArray(v.get());
    geometry->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    geometry->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(v->size())));
    geometry->getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(DeformationNode::PRECISE,
                                         testsupport::ReadbackValue::Normal, Size)
            .get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geometry.get());
    grid->removeChildren(0, grid->getNumChildren());
    grid->addChild(geode.get());

    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Camera> camera = testsupport::makeReadbackCamera(image, Size);
    camera->addChild(root ? root : grid);

    RenderOptions o;
    o.width = o.height = 16;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    viewer->setSceneData(camera.get());
    viewer->renderFrame();
    viewer->renderFrame();
    std::vector<osg::Vec3d> result(points.size());
    const float* data = reinterpret_cast<const float*>(image->data());
    for (std::size_t i = 0; i < points.size(); ++i)
        result[i] = osg::Vec3d(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
    return result;
}

// The Jacobian's columns at q from the math core (eye space = world space here).
void jacobianColumns(const DeformationGrid& grid, const osg::Vec3d& q, osg::Vec3d c[3])
{
    const osgTrilinear::math::Mat3 j =
        grid.getGrid().jacobian(osgTrilinear::math::Vec3(q.x(), q.y(), q.z()));
    for (int a = 0; a < 3; ++a)
        c[a] = osg::Vec3d(j[a].x, j[a].y, j[a].z);
}

osg::Vec3d normalized(osg::Vec3d v)
{
    v.normalize();
    return v;
}

} // namespace

TEST(NormalMethodGLTest, DirectAndTangentSpaceMatchTheirFormulas)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.02, 0.98);
    std::vector<osg::Vec3d> points, normals;
    for (int i = 0; i < 400; ++i)
    {
        points.emplace_back(u(rng), u(rng), u(rng));
        normals.push_back(normalized(osg::Vec3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)));
    }
    osg::ref_ptr<DeformationGrid> grid = coarseGrid();
    for (DeformationNode::NormalMethod method :
         {DeformationNode::DIRECT, DeformationNode::TANGENT_SPACE})
    {
        grid->setNormalMethod(method);
        const std::vector<osg::Vec3d> got = gpuNormals(grid.get(), points, normals);
        double worst = 0.0;
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            osg::Vec3d c[3];
            jacobianColumns(*grid, points[i], c);
            const osg::Vec3d& n = normals[i];
            // DIRECT: J n. TANGENT_SPACE: det(J) J^-T n, whose columns are c1 x c2, c2 x c0, c0 x
            // c1.
            const osg::Vec3d expected =
                method == DeformationNode::DIRECT
                    ? normalized(c[0] * n.x() + c[1] * n.y() + c[2] * n.z())
                    : normalized((c[1] ^ c[2]) * n.x() + (c[2] ^ c[0]) * n.y() +
                                 (c[0] ^ c[1]) * n.z());
            worst = std::max(worst, (got[i] - expected).length());
        }
        std::printf("method %d: max |n_gpu - n_cpu| = %.3g\n", int(method), worst);
        EXPECT_LT(worst, 1e-4) << "method " << int(method);
    }
}

TEST(NormalMethodGLTest, TangentSpaceIsOrthogonalToTheDeformedSurfaceDirectIsNot)
{
    // Points of the plane z = 0.4 with normal +z; its tangents are x and y.
    std::vector<osg::Vec3d> points, normals;
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0.02, 0.98);
    for (int i = 0; i < 200; ++i)
    {
        points.emplace_back(u(rng), u(rng), 0.4);
        normals.emplace_back(0.0, 0.0, 1.0);
    }
    osg::ref_ptr<DeformationGrid> grid = coarseGrid();
    double worst[2] = {0.0, 0.0};
    int index = 0;
    for (DeformationNode::NormalMethod method :
         {DeformationNode::TANGENT_SPACE, DeformationNode::DIRECT})
    {
        grid->setNormalMethod(method);
        const std::vector<osg::Vec3d> got = gpuNormals(grid.get(), points, normals);
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            osg::Vec3d c[3];
            jacobianColumns(*grid, points[i], c); // deformed tangents: J x = c0, J y = c1
            worst[index] = std::max({worst[index], std::abs(got[i] * normalized(c[0])),
                                     std::abs(got[i] * normalized(c[1]))});
        }
        ++index;
    }
    std::printf("max |n . t|: TANGENT_SPACE %.3g, DIRECT %.3g\n", worst[0], worst[1]);
    EXPECT_LT(worst[0], 1e-5);
    EXPECT_GT(worst[1], 1e-3); // DIRECT is not exactly orthogonal on this grid
}

TEST(NormalMethodGLTest, DirectIsContinuousAcrossACellBorderTangentSpaceJumps)
{
    // Pairs of points just either side of the cell border x = 1/3 on the plane z = 0.4.
    std::vector<osg::Vec3d> points, normals;
    const double e = 1e-5;
    for (int i = 0; i < 50; ++i)
    {
        const double y = 0.05 + 0.9 * i / 49.0;
        points.emplace_back(1.0 / 3.0 - e, y, 0.4);
        points.emplace_back(1.0 / 3.0 + e, y, 0.4);
        // A surface normal along z: DIRECT gives J's z column, tangential to the border face and
        // so continuous; TANGENT_SPACE gives J's x column crossed with its y column, and the x
        // column jumps across the face.
        normals.emplace_back(0.0, 0.0, 1.0);
        normals.emplace_back(0.0, 0.0, 1.0);
    }
    osg::ref_ptr<DeformationGrid> grid = coarseGrid();
    double jump[2] = {0.0, 0.0};
    int index = 0;
    for (DeformationNode::NormalMethod method :
         {DeformationNode::DIRECT, DeformationNode::TANGENT_SPACE})
    {
        grid->setNormalMethod(method);
        const std::vector<osg::Vec3d> got = gpuNormals(grid.get(), points, normals);
        for (std::size_t i = 0; i < points.size(); i += 2)
            jump[index] = std::max(jump[index], (got[i] - got[i + 1]).length());
        ++index;
    }
    std::printf("largest jump across the border: DIRECT %.3g, TANGENT_SPACE %.3g\n", jump[0],
                jump[1]);
    EXPECT_LT(jump[0], 1e-3);
    EXPECT_GT(jump[1], 1e-2);
}

TEST(NormalMethodGLTest, MethodIsInheritedFromTheNearestNodeThatSetsOne)
{
    // The inner grid sets nothing; a linear node above it sets TANGENT_SPACE, which it inherits.
    osg::ref_ptr<DeformationGrid> grid = coarseGrid();
    ASSERT_EQ(grid->getNormalMethod(), DeformationNode::INHERIT_NORMAL_METHOD);
    osg::ref_ptr<DeformationGrid> outer = new DeformationGrid;
    ASSERT_TRUE(outer->isLinear());
    outer->addChild(grid.get());
    // A second point far away keeps the bound above the small-feature culling size.
    const std::vector<osg::Vec3d> points{{1.0 / 3.0 + 1e-5, 0.5, 0.4}, {0.9, 0.9, 0.9}},
        normals{{0, 0, 1}, {0, 0, 1}};
    const std::vector<osg::Vec3d> direct = gpuNormals(grid.get(), points, normals, outer.get());
    outer->setNormalMethod(DeformationNode::TANGENT_SPACE);
    const std::vector<osg::Vec3d> inherited = gpuNormals(grid.get(), points, normals, outer.get());
    grid->setNormalMethod(DeformationNode::TANGENT_SPACE);
    const std::vector<osg::Vec3d> own = gpuNormals(grid.get(), points, normals, outer.get());
    EXPECT_LT((inherited[0] - own[0]).length(), 1e-6);
    EXPECT_GT((inherited[0] - direct[0]).length(), 1e-3);
}

TEST(NormalMethodGLTest, CubicGridsHaveNoTangentSpaceSeams)
{
    // The border pairs of the test above, TANGENT_SPACE, on the same control points interpolated
    // three ways: the trilinear normal jumps, the cubic ones (C1: J is continuous) do not.
    std::vector<osg::Vec3d> points, normals;
    const double e = 1e-5;
    for (int i = 0; i < 50; ++i)
    {
        const double y = 0.05 + 0.9 * i / 49.0;
        for (double x : {1.0 / 3.0, 2.0 / 3.0})
        {
            points.emplace_back(x - e, y, 0.4);
            points.emplace_back(x + e, y, 0.4);
            normals.emplace_back(0.0, 0.0, 1.0);
            normals.emplace_back(0.0, 0.0, 1.0);
        }
    }
    osg::ref_ptr<DeformationGrid> grid = coarseGrid();
    grid->setNormalMethod(DeformationNode::TANGENT_SPACE);
    double jump[3] = {0.0, 0.0, 0.0};
    for (DeformationGrid::Interpolation kind :
         {DeformationGrid::TRILINEAR, DeformationGrid::CATMULL_ROM, DeformationGrid::CUBIC_BSPLINE})
    {
        grid->setInterpolation(kind);
        const std::vector<osg::Vec3d> got = gpuNormals(grid.get(), points, normals);
        for (std::size_t i = 0; i < points.size(); i += 2)
        {
            jump[kind] = std::max(jump[kind], (got[i] - got[i + 1]).length());
            // The GPU normal is the CPU's cofactor normal of the cubic Jacobian.
            osg::Vec3d c[3];
            jacobianColumns(*grid, points[i], c);
            EXPECT_LT((got[i] - normalized(c[0] ^ c[1])).length(), 1e-4);
        }
    }
    std::printf("TANGENT_SPACE normal jump across cell borders: trilinear %.3g, catmull-rom %.3g, "
                "b-spline %.3g\n",
                jump[0], jump[1], jump[2]);
    EXPECT_GT(jump[0], 1e-2);
    EXPECT_LE(jump[1], 1e-4);
    EXPECT_LE(jump[2], 1e-4);
}
