// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/headless/Headless>

#include "support/ImageCompare.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Group>
#include <osg/Material>
#include <osg/Notify>
#include <osg/ShapeDrawable>
#include <osgDB/ReadFile>
#include <osgUtil/LineSegmentIntersector>

#include <gtest/gtest.h>

#include <dlfcn.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace osgTrilinear;
using testsupport::pixelAt;
using testsupport::toUByte;
using ThreadingModel = osgViewer::ViewerBase::ThreadingModel;

namespace
{

const int Width = 160;
const int Height = 120;
const osg::Vec4 ClearColor(0.2f, 0.4f, 0.6f, 1.0f); // exact in 8 bits: 51, 102, 153
const osg::Vec4ub Background = toUByte(ClearColor);
const osg::Vec4ub Red(255, 0, 0, 255);

// The unlit triangle in the plane y = 0, facing the default camera at -y.
const osg::Vec3 TriangleVertices[3] = {
    {-1.0f, 0.0f, -1.0f}, {1.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 1.0f}};

osg::ref_ptr<osg::Geometry> createTriangle()
{
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array(3, TriangleVertices);
    geometry->setVertexArray(vertices.get());
    osg::ref_ptr<osg::Vec4Array> colors = new osg::Vec4Array;
    colors->push_back(osg::Vec4(1.0f, 0.0f, 0.0f, 1.0f));
    geometry->setColorArray(colors.get(), osg::Array::BIND_OVERALL);
    geometry->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, 3));
    geometry->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    geometry->getOrCreateStateSet()->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    return geometry;
}

// A lit green box to the right of the triangle.
const osg::Vec3 BoxCenter(2.2f, 0.0f, 0.0f);

osg::ref_ptr<osg::Node> createScene()
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(createTriangle().get());

    osg::ref_ptr<osg::ShapeDrawable> box = new osg::ShapeDrawable(new osg::Box(BoxCenter, 1.0f));
    osg::ref_ptr<osg::Material> material = new osg::Material;
    material->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.1f, 0.9f, 0.2f, 1.0f));
    material->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(0.0f, 0.2f, 0.0f, 1.0f));
    box->getOrCreateStateSet()->setAttributeAndModes(material.get());
    geode->addDrawable(box.get());
    return geode;
}

osg::Matrixd viewFrom(double x)
{
    return osg::Matrixd::lookAt(osg::Vec3d(x, -10.0, 0.0), osg::Vec3d(x, 0.0, 0.0),
                                osg::Vec3d(0.0, 0.0, 1.0));
}

RenderOptions options(ThreadingModel model = osgViewer::ViewerBase::SingleThreaded)
{
    RenderOptions o;
    o.width = Width;
    o.height = Height;
    o.threadingModel = model;
    o.clearColor = ClearColor;
    o.viewMatrix = viewFrom(0.0);
    return o;
}

// Window coordinates (pixels, origin bottom left) of a world point, as GL computes them.
osg::Vec3d project(const osg::Vec3d& p, const osg::Matrixd& view, const osg::Matrixd& projection)
{
    const osg::Vec3d ndc = p * view * projection; // osg divides by w
    return osg::Vec3d((ndc.x() + 1.0) * 0.5 * Width, (ndc.y() + 1.0) * 0.5 * Height,
                      (ndc.z() + 1.0) * 0.5);
}

osg::Matrixd perspective()
{
    return osg::Matrixd::perspective(30.0, double(Width) / Height, 1.0, 10000.0);
}

osg::Vec4ub pixelAtWindow(const osg::Image& image, const osg::Vec3d& window)
{
    return pixelAt(image, int(std::floor(window.x())), int(std::floor(window.y())));
}

// The red pixels: the triangle.
bool isRed(const osg::Vec4ub& p)
{
    return p == Red;
}

testsupport::PixelRect redBounds(const osg::Image& image)
{
    testsupport::PixelRect r;
    r.xMin = image.s();
    r.yMin = image.t();
    for (int y = 0; y < image.t(); ++y)
        for (int x = 0; x < image.s(); ++x)
            if (isRed(pixelAt(image, x, y)))
            {
                r.xMin = std::min(r.xMin, x);
                r.xMax = std::max(r.xMax, x);
                r.yMin = std::min(r.yMin, y);
                r.yMax = std::max(r.yMax, y);
            }
    return r;
}

unsigned int countRed(const osg::Image& image)
{
    unsigned int n = 0;
    for (int y = 0; y < image.t(); ++y)
        for (int x = 0; x < image.s(); ++x)
            n += isRed(pixelAt(image, x, y)) ? 1u : 0u;
    return n;
}

// The rasterized triangle's bounds: pixel centres inside the projected corners' box, and at most
// 3 pixels inside it (the sharp corners cover no pixel centre right at the vertex).
void expectBoundsOfTriangle(const testsupport::PixelRect& red, const osg::Vec3d w[3])
{
    ASSERT_FALSE(red.empty());
    const double xMin = std::min({w[0].x(), w[1].x(), w[2].x()});
    const double xMax = std::max({w[0].x(), w[1].x(), w[2].x()});
    const double yMin = std::min({w[0].y(), w[1].y(), w[2].y()});
    const double yMax = std::max({w[0].y(), w[1].y(), w[2].y()});
    EXPECT_GE(red.xMin + 0.5, xMin);
    EXPECT_LE(red.xMin + 0.5, xMin + 3.0);
    EXPECT_LE(red.xMax + 0.5, xMax);
    EXPECT_GE(red.xMax + 0.5, xMax - 3.0);
    EXPECT_GE(red.yMin + 0.5, yMin);
    EXPECT_LE(red.yMin + 0.5, yMin + 3.0);
    EXPECT_LE(red.yMax + 0.5, yMax);
    EXPECT_GE(red.yMax + 0.5, yMax - 3.0);
}

osg::ref_ptr<osg::Image> renderScene(ThreadingModel model)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options(model));
    if (!viewer->valid())
        return nullptr;
    viewer->setSceneData(createScene().get());
    return viewer->renderFrame().color;
}

const char* modelName(ThreadingModel model)
{
    switch (model)
    {
    case osgViewer::ViewerBase::SingleThreaded:
        return "SingleThreaded";
    case osgViewer::ViewerBase::CullDrawThreadPerContext:
        return "CullDrawThreadPerContext";
    case osgViewer::ViewerBase::DrawThreadPerContext:
        return "DrawThreadPerContext";
    case osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext:
        return "CullThreadPerCameraDrawThreadPerContext";
    default:
        return "Other";
    }
}

} // namespace

std::string libraryOf(void* symbol)
{
    Dl_info info;
    return symbol && dladdr(symbol, &info) && info.dli_fname ? info.dli_fname : "";
}

bool contains(const std::string& s, const char* part)
{
    return s.find(part) != std::string::npos;
}

TEST(HeadlessGLTest, GLCallsLeadToTheChosenBackend)
{
    // The backend follows OSGTRILINEAR_HEADLESS (ctest runs this binary with each value).
    bool ok = false;
    const HeadlessContext::Backend backend = HeadlessContext::getProcessBackend(&ok);
    ASSERT_TRUE(ok);
    const char* asked = std::getenv("OSGTRILINEAR_HEADLESS");
    if (asked && std::string(asked) == "egl")
        EXPECT_EQ(backend, HeadlessContext::EGL);
    if (asked && std::string(asked) == "osmesa")
        EXPECT_EQ(backend, HeadlessContext::OSMESA);

    // OSG binds GL calls by name in the global scope: that must be the entry library (linked
    // first), and its entry points must lead to the backend's own library.
    EXPECT_TRUE(contains(libraryOf(dlsym(RTLD_DEFAULT, "glGetString")), "libosgTrilinearGL"))
        << libraryOf(dlsym(RTLD_DEFAULT, "glGetString"));
    EXPECT_TRUE(contains(libraryOf(dlsym(RTLD_DEFAULT, "glDrawArrays")), "libosgTrilinearGL"));
    const std::string target = HeadlessContext::getGLLibrary();
    std::printf("backend %s, GL calls lead to %s\n", HeadlessContext::getBackendName(backend),
                target.c_str());
    if (backend == HeadlessContext::OSMESA)
        EXPECT_TRUE(contains(target, "libOSMesa")) << target;
    else
        EXPECT_TRUE(contains(target, "libOpenGL") || contains(target, "libGL.so")) << target;

    // And a context of that backend renders through them.
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options());
    ASSERT_TRUE(viewer->valid());
    EXPECT_EQ(viewer->getContext()->getBackend(), backend);
    std::printf("%s\n", viewer->getContext()->describe().c_str());
    EXPECT_EQ(viewer->getContext()->getColorBuffer() != nullptr,
              backend == HeadlessContext::OSMESA);
}

TEST(HeadlessGLTest, ReportsGL30OrLater)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options());
    ASSERT_TRUE(viewer->valid());
    const GLInfo info = viewer->getGLInfo();
    std::printf("GL_VERSION %s\nGL_RENDERER %s\nGL_VENDOR %s\nGLSL %s\n", info.version.c_str(),
                info.renderer.c_str(), info.vendor.c_str(), info.glslVersion.c_str());
    EXPECT_TRUE(info.atLeast(3, 0)) << info.version;
    EXPECT_FALSE(info.renderer.empty());
    EXPECT_TRUE(info.glslMajorVersion > 1 ||
                (info.glslMajorVersion == 1 && info.glslMinorVersion >= 30))
        << info.glslVersion;

    // OSG's own view of the context after a frame: extensions set up, same version.
    viewer->setSceneData(createScene().get());
    ASSERT_TRUE(viewer->renderFrame().drawn);
    const unsigned int id = viewer->getContext()->getState()->getContextID();
    const osg::GLExtensions* extensions = osg::GLExtensions::Get(id, false);
    ASSERT_NE(extensions, nullptr);
    EXPECT_GE(extensions->glVersion, 3.0f);
    EXPECT_TRUE(extensions->isGlslSupported);
}

TEST(HeadlessGLTest, TriangleAppearsWhereProjected)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options());
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(createScene().get());
    const FrameCapture frame = viewer->renderFrame();
    ASSERT_TRUE(frame.color.valid());
    const osg::Image& image = *frame.color;
    EXPECT_EQ(image.s(), Width);
    EXPECT_EQ(image.t(), Height);
    EXPECT_EQ(image.getPixelFormat(), GLenum(GL_RGBA));
    EXPECT_EQ(image.getDataType(), GLenum(GL_UNSIGNED_BYTE));

    const osg::Matrixd view = viewFrom(0.0), projection = perspective();
    osg::Vec3d w[3];
    for (int i = 0; i < 3; ++i)
        w[i] = project(TriangleVertices[i], view, projection);
    const osg::Vec3d centroid = (w[0] + w[1] + w[2]) / 3.0;

    // Inside the triangle: exactly its colour (unlit); points towards each corner too.
    EXPECT_EQ(pixelAtWindow(image, centroid), Red);
    for (int i = 0; i < 3; ++i)
        EXPECT_EQ(pixelAtWindow(image, centroid + (w[i] - centroid) * 0.8), Red) << "corner " << i;
    // Outside it, inside its bounding box: background.
    EXPECT_EQ(pixelAtWindow(image, project(osg::Vec3d(0.8, 0.0, 0.8), view, projection)),
              Background);
    EXPECT_EQ(pixelAt(image, 0, 0), Background);
    EXPECT_EQ(pixelAt(image, Width - 1, Height - 1), Background);

    // The red area is the projected triangle's, up to its rasterized border.
    const double area = 0.5 * std::fabs((w[1].x() - w[0].x()) * (w[2].y() - w[0].y()) -
                                        (w[2].x() - w[0].x()) * (w[1].y() - w[0].y()));
    const double perimeter =
        (w[1] - w[0]).length() + (w[2] - w[1]).length() + (w[0] - w[2]).length();
    EXPECT_NEAR(double(countRed(image)), area, 0.5 * perimeter);
    expectBoundsOfTriangle(redBounds(image), w);

    // The lit box: green-dominated, not background, where its centre projects.
    const osg::Vec4ub box = pixelAtWindow(image, project(BoxCenter, view, projection));
    EXPECT_GT(box.g(), 40);
    EXPECT_GT(box.g(), box.r());
    EXPECT_GT(box.g(), box.b());
}

TEST(HeadlessGLTest, HomePositionFramesTheScene)
{
    RenderOptions o = options();
    o.viewMatrix.reset();
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(createTriangle().get());
    osg::ref_ptr<osg::Image> image = viewer->renderFrame().color;
    ASSERT_TRUE(image.valid());

    // The bounding sphere (radius sqrt 2) fits the 30 degree field of view: the triangle, 2 high
    // in a plane through the centre, covers cos(15 deg) / sqrt(2) of the height, centred.
    const testsupport::PixelRect r = testsupport::nonBackgroundBounds(*image, Background, 1);
    ASSERT_FALSE(r.empty());
    const double expectedHeight = std::cos(osg::DegreesToRadians(15.0)) / std::sqrt(2.0) * Height;
    EXPECT_NEAR(r.height(), expectedHeight, 2.0);
    EXPECT_NEAR(0.5 * (r.xMin + r.xMax + 1), 0.5 * Width, 1.0);
    EXPECT_NEAR(0.5 * (r.yMin + r.yMax + 1), 0.5 * Height, 1.0);
}

TEST(HeadlessGLTest, EmptySceneIsClearColour)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options());
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(new osg::Group);
    osg::ref_ptr<osg::Image> image = viewer->renderFrame().color;
    ASSERT_TRUE(image.valid());
    EXPECT_EQ(testsupport::countNonBackground(*image, Background, 0), 0u);
    EXPECT_EQ(pixelAt(*image, Width / 2, Height / 2), Background);
}

TEST(HeadlessGLTest, DepthCaptureMatchesProjection)
{
    RenderOptions o = options();
    o.captureDepth = true;
    o.computeNearFar = false;
    o.zNear = 1.0;
    o.zFar = 100.0;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(createTriangle().get());
    const FrameCapture frame = viewer->renderFrame();
    ASSERT_TRUE(frame.color.valid());
    ASSERT_TRUE(frame.depth.valid());
    EXPECT_EQ(frame.depth->getPixelFormat(), GLenum(GL_DEPTH_COMPONENT));
    EXPECT_EQ(frame.depth->getDataType(), GLenum(GL_FLOAT));

    const osg::Vec3d c =
        project(osg::Vec3d(0.0, 0.0, -1.0 / 3.0), viewFrom(0.0),
                osg::Matrixd::perspective(30.0, double(Width) / Height, 1.0, 100.0));
    const auto depthAt = [&](int x, int y)
    { return *reinterpret_cast<const float*>(frame.depth->data(x, y)); };
    EXPECT_NEAR(depthAt(int(c.x()), int(c.y())), c.z(), 1e-4);
    EXPECT_FLOAT_EQ(depthAt(0, 0), 1.0f);
}

TEST(HeadlessGLTest, PNGRoundTrip)
{
    osg::ref_ptr<osg::Image> image = renderScene(osgViewer::ViewerBase::SingleThreaded);
    ASSERT_TRUE(image.valid());
    const std::string path = testsupport::testOutputPath("roundtrip");
    ASSERT_TRUE(writePNG(image.get(), path));
    osg::ref_ptr<osg::Image> back = osgDB::readRefImageFile(path);
    ASSERT_TRUE(back.valid());
    EXPECT_EQ(back->s(), Width);
    EXPECT_EQ(back->t(), Height);
    // Bottom row first after the round trip too: the lossless PNG gives the same pixels.
    EXPECT_TRUE(testsupport::imagesMatch(*image, *back, 0, 0.0, "roundtrip"));
    std::remove(path.c_str());

    EXPECT_FALSE(writePNG(nullptr, path));
    EXPECT_TRUE(renderToPNG(createScene().get(), path, options()));
    EXPECT_TRUE(osgDB::readRefImageFile(path).valid());
    std::remove(path.c_str());
}

// Issue 33: OSG's png plugin fails without a message; writePNG gives the system's reason.
TEST(HeadlessGLTest, WritePNGFailureGivesTheSystemsReason)
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(4, 4, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    std::memset(image->data(), 200, image->getTotalSizeInBytes());
    struct Capture : osg::NotifyHandler
    {
        void notify(osg::NotifySeverity, const char* message) override { text += message; }
        std::string text;
    };
    osg::ref_ptr<Capture> capture = new Capture;
    osg::setNotifyHandler(capture.get());
    const std::string missing = testsupport::testOutputPath("no-such-folder") + "/x/frame.png";
    const bool written = writePNG(image.get(), missing);
    osg::setNotifyHandler(new osg::StandardNotifyHandler);
    EXPECT_FALSE(written);
    EXPECT_NE(capture->text.find("cannot write " + missing + ": " + std::strerror(ENOENT)),
              std::string::npos)
        << capture->text;
}

TEST(HeadlessGLTest, InvalidSizeFailsWithoutCrash)
{
    RenderOptions o = options();
    o.width = 0;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_FALSE(viewer->valid());
    EXPECT_EQ(viewer->getContext(), nullptr);
    EXPECT_FALSE(viewer->getGLInfo().valid());
    viewer->setSceneData(createScene().get());
    EXPECT_FALSE(viewer->renderFrame().drawn);
    EXPECT_TRUE(viewer->renderFrames(3).empty());
    EXPECT_FALSE(renderToImage(createScene().get(), o).valid());
}

TEST(HeadlessGLTest, ViewerAnswersIntersections)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options());
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(createScene().get());
    ASSERT_TRUE(viewer->renderFrame().drawn);

    const osg::Vec3d c = project(osg::Vec3d(0.0, 0.0, -1.0 / 3.0), viewFrom(0.0), perspective());
    osgUtil::LineSegmentIntersector::Intersections hits;
    ASSERT_TRUE(viewer->getViewer()->computeIntersections(
        viewer->getCamera(), osgUtil::Intersector::WINDOW, float(c.x()), float(c.y()), hits));
    const osg::Vec3d hit = hits.begin()->getWorldIntersectPoint();
    EXPECT_NEAR(hit.x(), 0.0, 0.05);
    EXPECT_NEAR(hit.y(), 0.0, 1e-6);
    EXPECT_NEAR(hit.z(), -1.0 / 3.0, 0.05);
}

// Every threading model: the same image, and each frame's capture is that frame.
class HeadlessThreadingGLTest : public ::testing::TestWithParam<ThreadingModel>
{
};

TEST_P(HeadlessThreadingGLTest, RendersLikeSingleThreaded)
{
    osg::ref_ptr<osg::Image> reference = renderScene(osgViewer::ViewerBase::SingleThreaded);
    ASSERT_TRUE(reference.valid());
    ASSERT_GT(countRed(*reference), 100u);

    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options(GetParam()));
    ASSERT_TRUE(viewer->valid());
    EXPECT_EQ(viewer->getViewer()->getThreadingModel(), GetParam());
    viewer->setSceneData(createScene().get());
    const std::vector<FrameCapture> frames = viewer->renderFrames(3);
    ASSERT_EQ(frames.size(), 3u);
    for (std::size_t i = 0; i < frames.size(); ++i)
    {
        ASSERT_TRUE(frames[i].color.valid()) << "frame " << i;
        EXPECT_TRUE(testsupport::imagesMatch(*reference, *frames[i].color, 1, 0.0,
                                             "frame" + std::to_string(i)));
    }
}

TEST_P(HeadlessThreadingGLTest, MovingCameraCapturesEachFrame)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options(GetParam()));
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(createScene().get());

    const unsigned int count = 6;
    const auto cameraX = [](unsigned int i) { return -1.0 + 0.5 * i; };
    const std::vector<FrameCapture> frames = viewer->renderFrames(
        count, [&](unsigned int i, HeadlessViewer& v) { v.setViewMatrix(viewFrom(cameraX(i))); });
    ASSERT_EQ(frames.size(), count);

    for (unsigned int i = 0; i < count; ++i)
    {
        ASSERT_TRUE(frames[i].color.valid()) << "frame " << i;
        if (i > 0)
        {
            EXPECT_EQ(frames[i].frameNumber, frames[i - 1].frameNumber + 1);
        }
        // The triangle moves left as the camera moves right, by the projected amount.
        const osg::Matrixd view = viewFrom(cameraX(i));
        osg::Vec3d w[3];
        for (int k = 0; k < 3; ++k)
            w[k] = project(TriangleVertices[k], view, perspective());
        SCOPED_TRACE("frame " + std::to_string(i));
        expectBoundsOfTriangle(redBounds(*frames[i].color), w);
    }
}

INSTANTIATE_TEST_SUITE_P(
    AllModels, HeadlessThreadingGLTest,
    ::testing::Values(osgViewer::ViewerBase::SingleThreaded,
                      osgViewer::ViewerBase::CullDrawThreadPerContext,
                      osgViewer::ViewerBase::DrawThreadPerContext,
                      osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext),
    [](const ::testing::TestParamInfo<ThreadingModel>& info)
    { return std::string(modelName(info.param)); });
