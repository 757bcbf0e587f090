// SPDX-License-Identifier: MIT
// GL tests of the deformation nodes: rendering through the vertex shader against exact CPU
// evaluation, the linear fast path, culling and near/far, threading models, uploads.
#include <osgTrilinear/Bake>
#include <osgTrilinear/Capabilities>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>
#include <support/TestScenes.h>

#include <osg/AutoTransform>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/PositionAttitudeTransform>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace osgTrilinear;
using testsupport::compareImages;
using testsupport::countNonBackground;

namespace
{

const osg::Vec4 Background(0.2f, 0.2f, 0.4f, 1.0f);
const osg::Vec4ub BackgroundUB(51, 51, 102, 255);

// A lat-long sphere with normals and one white colour.
osg::ref_ptr<osg::Geometry> makeSphere(const osg::Vec3& centre, float radius, int slices,
                                       int stacks)
{
    osg::ref_ptr<osg::Geometry> g = testsupport::makeSphere(centre, radius, slices, stacks);
    osg::ref_ptr<osg::Vec4Array> colours = new osg::Vec4Array;
    colours->push_back(osg::Vec4(1, 1, 1, 1));
    g->setColorArray(colours.get(), osg::Array::BIND_OVERALL);
    return g;
}

osg::ref_ptr<osg::Geode> geodeWith(osg::Geometry* g, const osg::Vec4& diffuse)
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g);
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setDiffuse(osg::Material::FRONT_AND_BACK, diffuse);
    m->setAmbient(osg::Material::FRONT_AND_BACK, diffuse * 0.3f);
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1.0f));
    m->setShininess(osg::Material::FRONT_AND_BACK, 32.0f);
    geode->getOrCreateStateSet()->setAttributeAndModes(m.get());
    return geode;
}

osg::ref_ptr<DeformationGrid> sampledGrid(const osgTrilinear::math::Box& box,
                                          const osgTrilinear::math::IVec3& res,
                                          const osgTrilinear::math::Function& f)
{
    osgTrilinear::math::Grid g;
    EXPECT_TRUE(osgTrilinear::math::Grid::sample(res, box, f, g).ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    return node;
}

// A copy of the geometry with each vertex mapped by f and each normal by f's Jacobian (the DIRECT
// method, by central differences): the CPU reference of a deformed drawable.
using PointMap = std::function<osg::Vec3d(const osg::Vec3d&)>;
osg::ref_ptr<osg::Geometry> deformOnCpu(const osg::Geometry& source, const PointMap& f)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry(source, osg::CopyOp::DEEP_COPY_ARRAYS);
    osg::Vec3Array* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
    osg::Vec3Array* n = static_cast<osg::Vec3Array*>(g->getNormalArray());
    const double h = 1e-5;
    for (std::size_t i = 0; i < v->size(); ++i)
    {
        const osg::Vec3d x((*v)[i]);
        osg::Vec3d jn;
        for (int a = 0; a < 3; ++a)
        {
            osg::Vec3d dx;
            dx[a] = h;
            jn += (f(x + dx) - f(x - dx)) * (double((*n)[i][a]) / (2.0 * h));
        }
        (*v)[i] = osg::Vec3(f(x));
        jn.normalize();
        (*n)[i] = osg::Vec3(jn);
    }
    g->dirtyBound();
    return g;
}

RenderOptions fixedView(int w = 256, int h = 192)
{
    RenderOptions o;
    o.width = w;
    o.height = h;
    o.computeNearFar = false;
    o.zNear = 0.5;
    o.zFar = 100.0;
    o.viewMatrix = osg::Matrixd::lookAt(osg::Vec3d(0.0, -9.0, 5.0), osg::Vec3d(0.0, 0.0, 0.0),
                                        osg::Vec3d(0, 0, 1));
    return o;
}

osg::ref_ptr<osg::Image> render(osg::Node* scene, const RenderOptions& o, int frames = 2)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    viewer->setSceneData(scene);
    FrameCapture capture;
    for (int i = 0; i < frames; ++i)
        capture = viewer->renderFrame();
    EXPECT_TRUE(capture.drawn);
    return capture.color;
}

// The nested scene of the issue: grid under cuboid under MatrixTransform under grid, with a
// shared child (the same geode under the inner grid and under a second MatrixTransform).
struct NestedScene
{
    osg::ref_ptr<osg::Group> root;
    osg::ref_ptr<osg::Geometry> geometry;
    osg::ref_ptr<DeformationGrid> outer, inner;
    osg::ref_ptr<TrilinearTransform> cuboid;
    osg::ref_ptr<osg::MatrixTransform> between, side;

    NestedScene()
    {
        namespace m = osgTrilinear::math;
        geometry = makeSphere(osg::Vec3(0, 0, 0), 0.8f, 48, 24);
        osg::ref_ptr<osg::Geode> geode =
            geodeWith(geometry.get(), osg::Vec4(0.9f, 0.6f, 0.2f, 1.0f));

        const m::Box innerBox(m::Vec3(-1.0), m::Vec3(1.0));
        inner = sampledGrid(innerBox, m::IVec3(4, 4, 6), m::twist(innerBox, m::Axis::Z, 1.2));
        inner->addChild(geode.get());

        cuboid = new TrilinearTransform;
        cuboid->setDomain(osg::BoundingBoxd(-1.5, -1.5, -1.5, 1.5, 1.5, 1.5));
        for (unsigned int i = 0; i < 8; ++i)
        {
            osg::Vec3d c((i & 1) ? 1.5 : -1.5, (i & 2) ? 1.5 : -1.5, (i & 4) ? 1.5 : -1.5);
            if (i & 4)
                c = osg::Vec3d(c.x() * 0.6, c.y() * 0.6, c.z()); // tapers the top
            if (i == 7)
                c += osg::Vec3d(0.3, 0.0, 0.2);
            cuboid->setCorner(i, c);
        }
        cuboid->addChild(inner.get());

        between = new osg::MatrixTransform(osg::Matrixd::rotate(0.4, osg::Vec3d(1, 0, 0)) *
                                           osg::Matrixd::translate(-1.2, 0.0, 0.2));
        between->addChild(cuboid.get());

        side = new osg::MatrixTransform(osg::Matrixd::translate(1.8, 0.0, 0.0));
        side->addChild(geode.get());

        const m::Box outerBox(m::Vec3(-4.0, -2.5, -2.5), m::Vec3(4.0, 2.5, 2.5));
        outer = sampledGrid(outerBox, m::IVec3(16, 2, 2), m::bend(outerBox, m::Axis::X, 1.0));
        outer->addChild(between.get());
        outer->addChild(side.get());

        root = new osg::Group;
        root->addChild(outer.get());
    }

    // Exact nested evaluation of a local vertex of the geode on each of its two paths.
    osg::Vec3d viaInner(const osg::Vec3d& x) const
    {
        return outer->deform(cuboid->deform(inner->deform(x)) * between->getMatrix());
    }
    osg::Vec3d viaSide(const osg::Vec3d& x) const { return outer->deform(x * side->getMatrix()); }

    // The same scene, deformed on the CPU and drawn as plain OSG geometry.
    osg::ref_ptr<osg::Group> reference() const
    {
        osg::ref_ptr<osg::Group> g = new osg::Group;
        const osg::Vec4 diffuse(0.9f, 0.6f, 0.2f, 1.0f);
        g->addChild(geodeWith(
            deformOnCpu(*geometry, [this](const osg::Vec3d& x) { return viaInner(x); }).get(),
            diffuse));
        g->addChild(geodeWith(
            deformOnCpu(*geometry, [this](const osg::Vec3d& x) { return viaSide(x); }).get(),
            diffuse));
        return g;
    }
};

} // namespace

TEST(DeformationGLTest, NestedDeformationsMatchExactCpuEvaluation)
{
    NestedScene scene;
    ASSERT_FALSE(scene.outer->isLinear());
    ASSERT_FALSE(scene.cuboid->isLinear());
    ASSERT_FALSE(scene.inner->isLinear());
    const RenderOptions o = fixedView();
    osg::ref_ptr<osg::Image> gpu = render(scene.root.get(), o);
    osg::ref_ptr<osg::Group> ref = scene.reference();
    osg::ref_ptr<osg::Image> cpu = render(ref.get(), o);
    ASSERT_TRUE(gpu && cpu);
    EXPECT_GT(countNonBackground(*gpu, BackgroundUB, 8), 2500u);
    const testsupport::ImageDifference d = compareImages(*cpu, *gpu, 32, false);
    ASSERT_TRUE(d.comparable);
    std::printf("nested: mean %.3f, %.4f of the pixels over 32, max %d\n", d.meanAbsDifference,
                d.fractionOverThreshold, d.maxChannelDifference);
    // Measured on llvmpipe: mean 0.018 levels, 0.01% of the pixels over 32 levels (silhouette
    // pixels, where the composed grid's sampling error moves an edge by a fraction of a pixel).
    EXPECT_LT(d.meanAbsDifference, 1.0);
    EXPECT_LT(d.fractionOverThreshold, 0.01);
    EXPECT_TRUE(testsupport::imagesMatch(*cpu, *gpu, 255, 0.0, "nested")); // writes both for review
    testsupport::writeTestImage(*gpu, "nested_gpu");
    testsupport::writeTestImage(*cpu, "nested_cpu");
}

TEST(DeformationGLTest, LinearFastPathIsPixelIdenticalToMatrixTransformAndAddsNoState)
{
    osg::ref_ptr<osg::Geometry> sphere = makeSphere(osg::Vec3(0.5f, 0.5f, 0.5f), 0.5f, 32, 16);
    osg::ref_ptr<osg::Geode> geode = geodeWith(sphere.get(), osg::Vec4(0.3f, 0.8f, 0.4f, 1.0f));
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    // A sheared, scaled, moved parallelepiped over the unit cube.
    const osg::Vec3d o(-1.0, 0.5, -0.5), ex(2.0, 0.3, 0.0), ey(-0.4, 1.5, 0.2), ez(0.1, 0.2, 1.8);
    for (unsigned int i = 0; i < 8; ++i)
        t->setCorner(i, o + ex * double(i & 1) + ey * double((i >> 1) & 1) +
                            ez * double((i >> 2) & 1));
    ASSERT_TRUE(t->isLinear());
    t->addChild(geode.get());
    // The matrix with the same columns (row-vector convention: rows are the images of the axes).
    osg::ref_ptr<osg::MatrixTransform> mt =
        new osg::MatrixTransform(osg::Matrixd(ex.x(), ex.y(), ex.z(), 0, ey.x(), ey.y(), ey.z(), 0,
                                              ez.x(), ez.y(), ez.z(), 0, o.x(), o.y(), o.z(), 1));
    mt->addChild(geode.get());

    const RenderOptions opts = fixedView();
    resetDeformationStatistics();
    osg::ref_ptr<osg::Image> a = render(t.get(), opts);
    EXPECT_EQ(getDeformationStatistics().compositions, 0u);
    EXPECT_EQ(getDeformationStatistics().uploads, 0u);
    osg::ref_ptr<osg::Image> b = render(mt.get(), opts);
    ASSERT_TRUE(a && b);
    EXPECT_GT(countNonBackground(*b, BackgroundUB, 8), 2000u);
    EXPECT_TRUE(testsupport::imagesMatch(*b, *a, 0, 0.0, "linear"));
    EXPECT_EQ(t->getStateSet(), nullptr);
}

TEST(DeformationGLTest, StaticSceneUploadsOnceAnimatedSceneEachFrame)
{
    NestedScene scene;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(fixedView(96, 72));
    viewer->setSceneData(scene.root.get());
    resetDeformationStatistics();
    viewer->renderFrame();
    const DeformationStatistics first = getDeformationStatistics();
    // Three non-linear paths: the outer grid (one node path for both of its children) is the
    // outer stage (its own texture, no composition); the cuboid's inner stage is eight points in a
    // uniform (a composition, no texture); the inner grid's inner stage is a texture of its own.
    EXPECT_EQ(first.uploads, 2u);
    EXPECT_EQ(first.compositions, 2u);
    for (int i = 0; i < 100; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().uploads, first.uploads);
    EXPECT_EQ(getDeformationStatistics().compositions, first.compositions);

    // Moving a control point of the inner grid recomposes the inner path only, in the next frame.
    const osg::Vec3d p = scene.inner->getControlPoint(4, 2, 3);
    FrameCapture before = viewer->renderFrame();
    for (int i = 0; i < 10; ++i)
    {
        resetDeformationStatistics();
        scene.inner->setControlPoint(4, 2, 3, p + osg::Vec3d(0.05 * (i + 1), 0.0, 0.0));
        viewer->renderFrame();
        EXPECT_EQ(getDeformationStatistics().uploads, 1u) << "frame " << i;
        EXPECT_EQ(getDeformationStatistics().compositions, 1u) << "frame " << i;
    }
    FrameCapture after = viewer->renderFrame();
    ASSERT_TRUE(before.color && after.color);
    EXPECT_GT(compareImages(*before.color, *after.color, 8, false).pixelsOverThreshold, 0u);
}

TEST(DeformationGLTest, ThreadingModelsRenderTheSameImage)
{
    NestedScene scene;
    RenderOptions o = fixedView(160, 120);
    osg::ref_ptr<osg::Image> reference = render(scene.root.get(), o, 3);
    ASSERT_TRUE(reference);
    for (osgViewer::ViewerBase::ThreadingModel model :
         {osgViewer::ViewerBase::CullDrawThreadPerContext,
          osgViewer::ViewerBase::DrawThreadPerContext,
          osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext})
    {
        o.threadingModel = model;
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
        viewer->setSceneData(scene.root.get());
        for (int frame = 0; frame < 6; ++frame)
        {
            // Animate in the threaded models: each frame moves a control point, then puts it back,
            // so every second frame must equal the reference.
            const osg::Vec3d p = scene.outer->getControlPoint(12, 1, 1);
            if (frame % 2)
                scene.outer->setControlPoint(12, 1, 1, p + osg::Vec3d(0.0, 0.0, 0.6));
            FrameCapture c = viewer->renderFrame();
            if (frame % 2)
                scene.outer->setControlPoint(12, 1, 1, p);
            ASSERT_TRUE(c.drawn && c.color);
            if (frame % 2 == 0)
                EXPECT_TRUE(testsupport::imagesMatch(*reference, *c.color, 1, 0.0, "threading"))
                    << "model " << int(model) << " frame " << frame;
            else
                EXPECT_GT(compareImages(*reference, *c.color, 8, false).pixelsOverThreshold, 0u)
                    << "model " << int(model) << " frame " << frame;
        }
    }
}

namespace
{

// A geometry far from the view that a grid maps to the origin (and the reverse).
osg::ref_ptr<DeformationGrid> moveGrid(const osg::Vec3d& from, const osg::Vec3d& to)
{
    namespace m = osgTrilinear::math;
    const m::Box box(m::Vec3(from.x() - 1, from.y() - 1, from.z() - 1),
                     m::Vec3(from.x() + 1, from.y() + 1, from.z() + 1));
    const m::Vec3 shift(to.x() - from.x(), to.y() - from.y(), to.z() - from.z());
    const m::Function bendThenMove = [shift, f = m::bend(box, m::Axis::X, 0.5)](const m::Vec3& q)
    { return f(q) + shift; };
    return sampledGrid(box, m::IVec3(4, 2, 2), bendThenMove);
}

struct CountCull : public osg::NodeCallback
{
    int count = 0;
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        ++count;
        traverse(node, nv);
    }
};

} // namespace

TEST(DeformationGLTest, CullingUsesDeformedBounds)
{
    const RenderOptions o = fixedView(128, 96);
    const osg::Vec3d far(60.0, 0.0, 0.0),
        behind(0.0, -20.0, 12.0); // outside the view / behind the eye

    for (const osg::Vec3d& rest : {far, behind})
    {
        osg::ref_ptr<osg::Geode> geode =
            geodeWith(makeSphere(osg::Vec3(rest), 0.7f, 24, 12).get(), osg::Vec4(1, 1, 1, 1));
        // Sanity: undeformed it is not visible.
        osg::ref_ptr<osg::Image> plain = render(geode.get(), o);
        EXPECT_EQ(countNonBackground(*plain, BackgroundUB, 8), 0u);
        // Deformed into the view it is drawn.
        osg::ref_ptr<DeformationGrid> in = moveGrid(rest, osg::Vec3d(0, 0, 0));
        ASSERT_FALSE(in->isLinear());
        in->addChild(geode.get());
        osg::ref_ptr<osg::Image> drawn = render(in.get(), o);
        EXPECT_GT(countNonBackground(*drawn, BackgroundUB, 8), 300u);
    }

    // Deformed out of the view: culled, its subtree never traversed by cull.
    osg::ref_ptr<osg::Geode> geode =
        geodeWith(makeSphere(osg::Vec3(0, 0, 0), 0.7f, 24, 12).get(), osg::Vec4(1, 1, 1, 1));
    osg::ref_ptr<DeformationGrid> out = moveGrid(osg::Vec3d(0, 0, 0), far);
    out->addChild(geode.get());
    osg::ref_ptr<CountCull> counter = new CountCull;
    out->setCullCallback(counter.get());
    osg::ref_ptr<osg::Image> culled = render(out.get(), o);
    EXPECT_EQ(countNonBackground(*culled, BackgroundUB, 8), 0u);
    EXPECT_EQ(counter->count, 0);
}

TEST(DeformationGLTest, NearFarFitsDeformedContent)
{
    // Rest content is a thin slab near the eye's depth; the deformation stretches it through a
    // deep range. With near/far computed by the viewer nothing may be clipped: the image equals
    // the CPU-deformed reference rendered with computed near/far too.
    namespace m = osgTrilinear::math;
    osg::ref_ptr<osg::Geometry> sphere = makeSphere(osg::Vec3(0, 0, 0), 1.0f, 32, 16);
    const m::Box box(m::Vec3(-1.0), m::Vec3(1.0));
    const m::Function stretch = [](const m::Vec3& q)
    { return m::Vec3(q.x + 0.3 * q.y * q.z, q.y * 6.0, q.z + 0.3 * q.x * q.y); };
    osg::ref_ptr<DeformationGrid> grid = sampledGrid(box, m::IVec3(2, 2, 2), stretch);
    ASSERT_FALSE(grid->isLinear());
    grid->addChild(geodeWith(sphere.get(), osg::Vec4(0.8f, 0.8f, 0.8f, 1.0f)).get());
    RenderOptions o = fixedView(160, 120);
    o.computeNearFar = true;
    o.viewMatrix =
        osg::Matrixd::lookAt(osg::Vec3d(0.5, -12.0, 2.0), osg::Vec3d(0, 0, 0), osg::Vec3d(0, 0, 1));
    osg::ref_ptr<osg::Image> gpu = render(grid.get(), o);
    osg::ref_ptr<osg::Geode> ref = geodeWith(
        deformOnCpu(*sphere, [&grid](const osg::Vec3d& x) { return grid->deform(x); }).get(),
        osg::Vec4(0.8f, 0.8f, 0.8f, 1.0f));
    osg::ref_ptr<osg::Image> cpu = render(ref.get(), o);
    const unsigned int gpuPixels = countNonBackground(*gpu, BackgroundUB, 8);
    const unsigned int cpuPixels = countNonBackground(*cpu, BackgroundUB, 8);
    EXPECT_GT(cpuPixels, 1000u);
    EXPECT_NEAR(double(gpuPixels), double(cpuPixels), 0.01 * cpuPixels);
}

TEST(DeformationGLTest, CpuPathMatchesTheExactReferenceAndFollowsChanges)
{
    NestedScene scene;
    const RenderOptions o = fixedView();
    osg::ref_ptr<osg::Group> ref = scene.reference();
    osg::ref_ptr<osg::Image> cpuReference = render(ref.get(), o);

    setCpuDeformationForced(true);
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    viewer->setSceneData(scene.root.get());
    viewer->renderFrame();
    FrameCapture baked = viewer->renderFrame();
    // The CPU path bakes with the exact nested evaluation, like the reference.
    EXPECT_TRUE(testsupport::imagesMatch(*cpuReference, *baked.color, 2, 0.001, "cpu_path"));

    // A moved control point is baked again for the next frame.
    const osg::Vec3d p = scene.outer->getControlPoint(12, 1, 1);
    scene.outer->setControlPoint(12, 1, 1, p + osg::Vec3d(0.0, 0.0, 0.6));
    FrameCapture moved = viewer->renderFrame();
    setCpuDeformationForced(false);
    EXPECT_GT(compareImages(*baked.color, *moved.color, 8, false).pixelsOverThreshold, 50u);

    // And the GPU path shows the same moved state.
    osg::ref_ptr<osg::Image> gpu = render(scene.root.get(), o);
    EXPECT_TRUE(testsupport::imagesMatch(*moved.color, *gpu, 32, 0.005, "cpu_vs_gpu_moved"));
}

TEST(DeformationGLTest, GpuPathIsSupportedOnThisContext)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(fixedView(32, 32));
    viewer->setSceneData(new osg::Group);
    viewer->renderFrame();
    const unsigned int id = viewer->getCamera()->getGraphicsContext()->getState()->getContextID();
    EXPECT_TRUE(isGpuPathSupported(id));
    EXPECT_FALSE(isGpuPathSupported(id + 1000)); // a context that does not exist
}

namespace
{

// A pre-render camera with its own view drawing a subgraph into an RGBA8 image.
osg::ref_ptr<osg::Camera> imageCamera(const osg::Matrixd& view, osg::Node* child, osg::Image* image,
                                      int w, int h)
{
    image->allocateImage(w, h, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    osg::ref_ptr<osg::Camera> camera = new osg::Camera;
    camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    camera->setViewMatrix(view);
    camera->setProjectionMatrixAsPerspective(35.0, double(w) / h, 0.5, 100.0);
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    camera->setRenderOrder(osg::Camera::PRE_RENDER);
    camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    camera->setViewport(0, 0, w, h);
    camera->setClearColor(Background);
    camera->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    camera->attach(osg::Camera::COLOR_BUFFER, image);
    camera->addChild(child);
    return camera;
}

} // namespace

TEST(DeformationGLTest, SeveralCamerasSeeTheSameDeformationFromTheirOwnViews)
{
    // One deformed subgraph shared by two cameras and by a PositionAttitudeTransform path under an
    // AutoTransform: each path gets its own model-view matrices.
    NestedScene scene;
    osg::ref_ptr<osg::PositionAttitudeTransform> pat = new osg::PositionAttitudeTransform;
    pat->setPosition(osg::Vec3d(0.0, 0.0, -1.5));
    pat->setAttitude(osg::Quat(0.3, osg::Vec3d(0, 0, 1)));
    pat->setScale(osg::Vec3d(0.7, 0.7, 0.7));
    pat->addChild(scene.outer.get());
    osg::ref_ptr<osg::AutoTransform> autoTransform = new osg::AutoTransform;
    autoTransform->setPosition(osg::Vec3d(0.3, 0.0, 0.0));
    autoTransform->addChild(pat.get());

    osg::ref_ptr<osg::Group> gpuContent = new osg::Group;
    gpuContent->addChild(autoTransform.get());
    // The reference: the same transforms above a CPU-baked copy of the deformation.
    osg::ref_ptr<osg::PositionAttitudeTransform> refPat = new osg::PositionAttitudeTransform(*pat);
    refPat->removeChildren(0, refPat->getNumChildren());
    refPat->addChild(bakeDeformations(*scene.outer).get());
    osg::ref_ptr<osg::AutoTransform> refAuto = new osg::AutoTransform(*autoTransform);
    refAuto->removeChildren(0, refAuto->getNumChildren());
    refAuto->addChild(refPat.get());
    // GL_NORMALIZE under the scaled transform, for both: without it the fixed pipeline (and the
    // default program, which follows it) lights with normals scaled by the inverse scale.
    refAuto->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
    gpuContent->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);

    const osg::Matrixd views[2] = {
        osg::Matrixd::lookAt(osg::Vec3d(0.0, -9.0, 5.0), osg::Vec3d(0, 0, 0), osg::Vec3d(0, 0, 1)),
        osg::Matrixd::lookAt(osg::Vec3d(7.0, 4.0, -3.0), osg::Vec3d(0, 0, -0.5),
                             osg::Vec3d(0, 0, 1))};
    osg::ref_ptr<osg::Image> gpu[2] = {new osg::Image, new osg::Image};
    osg::ref_ptr<osg::Image> cpu[2] = {new osg::Image, new osg::Image};
    osg::ref_ptr<osg::Group> root = new osg::Group;
    for (int i = 0; i < 2; ++i)
    {
        root->addChild(imageCamera(views[i], gpuContent.get(), gpu[i].get(), 160, 120).get());
        root->addChild(imageCamera(views[i], refAuto.get(), cpu[i].get(), 160, 120).get());
    }
    RenderOptions o = fixedView(32, 32);
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    viewer->setSceneData(root.get());
    viewer->renderFrame();
    viewer->renderFrame();
    for (int i = 0; i < 2; ++i)
    {
        EXPECT_GT(countNonBackground(*gpu[i], BackgroundUB, 8), 300u) << "camera " << i;
        EXPECT_TRUE(
            testsupport::imagesMatch(*cpu[i], *gpu[i], 32, 0.005, "camera" + std::to_string(i)));
    }
    EXPECT_GT(compareImages(*gpu[0], *gpu[1], 8, false).fractionOverThreshold, 0.02);
}

TEST(DeformationGLTest, AnOuterDeformationThatTurnsLinearLeavesItsNestedOnesOutermost)
{
    // The outer grid renders non-linear, then becomes the identity (linear): the nested cuboid's
    // path turns outermost and must get an outermost StateSet (model-view matrix, lighting).
    NestedScene scene;
    const RenderOptions o = fixedView(96, 72);
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    viewer->setSceneData(scene.root.get());
    viewer->renderFrame();
    scene.outer->resetToIdentity();
    ASSERT_TRUE(scene.outer->isLinear());
    FrameCapture frame = viewer->renderFrame();
    ASSERT_TRUE(frame.drawn && frame.color);
    // Now the same as the scene whose outer deformation is the identity from the start.
    osg::ref_ptr<osg::Node> baked = bakeDeformations(*scene.root);
    osg::ref_ptr<osg::Image> reference = render(baked.get(), o);
    EXPECT_TRUE(testsupport::imagesMatch(*reference, *frame.color, 32, 0.01, "outer_linear"));
    // And back to non-linear.
    scene.outer->setControlPoint(12, 1, 1,
                                 scene.outer->getControlPoint(12, 1, 1) + osg::Vec3d(0, 0, 0.5));
    ASSERT_FALSE(scene.outer->isLinear());
    frame = viewer->renderFrame();
    EXPECT_TRUE(frame.drawn);
}
