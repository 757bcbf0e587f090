// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// HeadlessViewer frames at chosen simulation times: renderFrame(time) and
// RenderOptions::frameTimeStep give the update traversal the time asked for, whatever the clock
// says, so that an animated scene renders the same frames however fast (or slowly) it draws.
#include <osgTrilinear/headless/Headless>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Notify>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

using namespace osgTrilinear;
using ThreadingModel = osgViewer::ViewerBase::ThreadingModel;

namespace
{

/** Moves its transform along x by the frame's simulation time, and records the times it saw. */
class Slide : public osg::NodeCallback
{
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        const double t = nv->getFrameStamp()->getSimulationTime();
        times.push_back(t);
        static_cast<osg::MatrixTransform*>(node)->setMatrix(
            osg::Matrix::translate(std::fmod(t, 2.0) - 1.0, 0.0, 0.0));
        traverse(node, nv);
    }
    std::vector<double> times;
};

struct Scene
{
    osg::ref_ptr<osg::MatrixTransform> root;
    osg::ref_ptr<Slide> slide;
};

/** An unlit red square that slides with the simulation time. */
Scene makeScene()
{
    osg::ref_ptr<osg::Geometry> square = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    v->push_back(osg::Vec3(-0.5f, 0.0f, -0.5f));
    v->push_back(osg::Vec3(0.5f, 0.0f, -0.5f));
    v->push_back(osg::Vec3(0.5f, 0.0f, 0.5f));
    v->push_back(osg::Vec3(-0.5f, 0.0f, 0.5f));
    square->setVertexArray(v.get());
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(osg::Vec4(1.0f, 0.0f, 0.0f, 1.0f));
    square->setColorArray(c.get(), osg::Array::BIND_OVERALL);
    square->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    square->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    square->getOrCreateStateSet()->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(square.get());

    Scene s;
    s.root = new osg::MatrixTransform;
    s.root->setDataVariance(osg::Object::DYNAMIC);
    s.root->addChild(geode.get());
    s.slide = new Slide;
    s.root->setUpdateCallback(s.slide.get());
    return s;
}

RenderOptions options(ThreadingModel model = osgViewer::ViewerBase::SingleThreaded)
{
    RenderOptions o;
    o.width = 96;
    o.height = 64;
    o.threadingModel = model;
    // A fixed view: the home view would follow the square's first position.
    o.viewMatrix = osg::Matrixd::lookAt(osg::Vec3d(0.0, -6.0, 0.0), osg::Vec3d(0.0, 0.0, 0.0),
                                        osg::Vec3d(0.0, 0.0, 1.0));
    return o;
}

bool sameImage(const osg::Image* a, const osg::Image* b)
{
    return a && b && a->getTotalSizeInBytes() == b->getTotalSizeInBytes() &&
           std::memcmp(a->data(), b->data(), a->getTotalSizeInBytes()) == 0;
}

/** Every osg::notify warning while alive. */
class WarningCapture : public osg::NotifyHandler
{
public:
    void notify(osg::NotifySeverity severity, const char* message) override
    {
        if (severity <= osg::WARN)
            text += message;
    }
    std::string text;
};

struct ScopedWarnings
{
    ScopedWarnings() : capture(new WarningCapture) { osg::setNotifyHandler(capture.get()); }
    ~ScopedWarnings() { osg::setNotifyHandler(new osg::StandardNotifyHandler); }
    osg::ref_ptr<WarningCapture> capture;
};

const ThreadingModel Models[] = {osgViewer::ViewerBase::SingleThreaded,
                                 osgViewer::ViewerBase::DrawThreadPerContext,
                                 osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext};

} // namespace

TEST(FrameTimeGLTest, FixedTimeStepTimesEveryFrameWhateverTheRenderSpeed)
{
    for (ThreadingModel model : Models)
    {
        std::vector<std::vector<osg::ref_ptr<osg::Image>>> runs;
        for (int run = 0; run < 2; ++run)
        {
            RenderOptions o = options(model);
            o.frameTimeStep = 0.25;
            osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
            ASSERT_TRUE(viewer->valid());
            Scene scene = makeScene();
            viewer->setSceneData(scene.root.get());
            // The second run waits between frames: the clock moves on, the frames must not.
            const std::vector<FrameCapture> frames = viewer->renderFrames(
                5,
                [run](unsigned int, HeadlessViewer&)
                {
                    if (run == 1)
                        std::this_thread::sleep_for(std::chrono::milliseconds(120));
                });
            ASSERT_EQ(frames.size(), 5u) << model;
            ASSERT_EQ(scene.slide->times.size(), 5u) << model;
            std::vector<osg::ref_ptr<osg::Image>> images;
            for (unsigned int i = 0; i < 5; ++i)
            {
                EXPECT_EQ(scene.slide->times[i], 0.25 * i) << model << " frame " << i;
                EXPECT_EQ(frames[i].simulationTime, 0.25 * i) << model << " frame " << i;
                if (i > 0)
                    EXPECT_EQ(frames[i].frameNumber, frames[i - 1].frameNumber + 1) << model;
                images.push_back(frames[i].color);
            }
            EXPECT_EQ(viewer->getFramesRendered(), 5u);
            runs.push_back(images);
        }
        for (unsigned int i = 0; i < 5; ++i)
        {
            EXPECT_TRUE(sameImage(runs[0][i].get(), runs[1][i].get()))
                << model << ": frame " << i << " depends on the render speed";
            if (i > 0) // the square moved: the frames differ from each other
                EXPECT_FALSE(sameImage(runs[0][i].get(), runs[0][i - 1].get())) << model << i;
        }
    }
}

TEST(FrameTimeGLTest, RenderFrameAtATimeGivesThatTimeAndItsPicture)
{
    for (ThreadingModel model : Models)
    {
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options(model));
        ASSERT_TRUE(viewer->valid());
        Scene scene = makeScene();
        viewer->setSceneData(scene.root.get());
        // Any order, backwards too: each frame is at the time asked for.
        const double times[] = {1.5, 0.25, 0.25, 7.0};
        std::vector<FrameCapture> frames;
        for (double t : times)
            frames.push_back(viewer->renderFrame(t));
        ASSERT_EQ(scene.slide->times.size(), 4u);
        for (unsigned int i = 0; i < 4; ++i)
        {
            ASSERT_TRUE(frames[i].drawn) << model;
            EXPECT_EQ(scene.slide->times[i], times[i]) << model;
            EXPECT_EQ(frames[i].simulationTime, times[i]) << model;
        }
        EXPECT_EQ(frames[1].frameNumber, frames[0].frameNumber + 1) << model;
        EXPECT_EQ(frames[3].frameNumber, frames[0].frameNumber + 3) << model;
        EXPECT_TRUE(sameImage(frames[1].color.get(), frames[2].color.get())) << model;
        EXPECT_FALSE(sameImage(frames[0].color.get(), frames[1].color.get())) << model;

        // Another viewer at the same time draws the same picture (1.5 s: 0.5 right of centre).
        osg::ref_ptr<HeadlessViewer> other = new HeadlessViewer(options(model));
        Scene again = makeScene();
        other->setSceneData(again.root.get());
        EXPECT_TRUE(sameImage(other->renderFrame(1.5).color.get(), frames[0].color.get())) << model;
    }
}

/** Records the frame numbers the update traversal saw. */
class FrameNumbers : public osg::NodeCallback
{
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        numbers.push_back(nv->getFrameStamp()->getFrameNumber());
        traverse(node, nv);
    }
    std::vector<unsigned int> numbers;
};

TEST(FrameTimeGLTest, RenderFrameAtATimeAndFrameNumber)
{
    for (ThreadingModel model : Models)
    {
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options(model));
        ASSERT_TRUE(viewer->valid());
        Scene scene = makeScene();
        osg::ref_ptr<FrameNumbers> numbers = new FrameNumbers;
        scene.root->addUpdateCallback(numbers.get());
        viewer->setSceneData(scene.root.get());

        const FrameCapture a = viewer->renderFrame(0.5, 10);
        const FrameCapture b = viewer->renderFrame(1.5, 250);
        const FrameCapture c = viewer->renderFrame(1.75); // counts on from 250
        ASSERT_TRUE(a.drawn && b.drawn && c.drawn) << model;
        EXPECT_EQ(a.frameNumber, 10u) << model;
        EXPECT_EQ(b.frameNumber, 250u) << model;
        EXPECT_EQ(c.frameNumber, 251u) << model;
        EXPECT_EQ(b.simulationTime, 1.5) << model;
        ASSERT_EQ(numbers->numbers.size(), 3u) << model;
        EXPECT_EQ(numbers->numbers[0], 10u) << model;
        EXPECT_EQ(numbers->numbers[1], 250u) << model;

        // Backwards, or the same number again: refused, said, nothing rendered.
        ScopedWarnings warnings;
        EXPECT_FALSE(viewer->renderFrame(2.0, 251).drawn) << model;
        EXPECT_FALSE(viewer->renderFrame(2.0, 5).drawn) << model;
        EXPECT_NE(warnings.capture->text.find("frame number 5 is not above the last frame's 251"),
                  std::string::npos)
            << warnings.capture->text;
        EXPECT_EQ(numbers->numbers.size(), 3u) << model;
        EXPECT_FALSE(viewer->renderFrame(std::numeric_limits<double>::infinity(), 300).drawn);
        const FrameCapture d = viewer->renderFrame(2.0, 252);
        EXPECT_TRUE(d.drawn) << model;
        EXPECT_EQ(d.frameNumber, 252u) << model;
    }
}

TEST(FrameTimeGLTest, WithoutATimeTheFramesFollowTheClock)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options());
    ASSERT_TRUE(viewer->valid());
    Scene scene = makeScene();
    viewer->setSceneData(scene.root.get());
    viewer->renderFrame();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const FrameCapture later = viewer->renderFrame();
    ASSERT_EQ(scene.slide->times.size(), 2u);
    EXPECT_GE(scene.slide->times[1] - scene.slide->times[0], 0.04);
    EXPECT_EQ(later.simulationTime, scene.slide->times[1]);
}

TEST(FrameTimeGLTest, BadTimesAreRefusedAndSaySo)
{
    ScopedWarnings warnings;
    RenderOptions o = options();
    o.frameTimeStep = -0.5;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    ASSERT_TRUE(viewer->valid());
    EXPECT_FALSE(viewer->getOptions().frameTimeStep.has_value());
    EXPECT_NE(warnings.capture->text.find("frameTimeStep -0.5 is not a finite time above 0"),
              std::string::npos)
        << warnings.capture->text;

    Scene scene = makeScene();
    viewer->setSceneData(scene.root.get());
    warnings.capture->text.clear();
    const FrameCapture nan = viewer->renderFrame(std::numeric_limits<double>::quiet_NaN());
    EXPECT_FALSE(nan.drawn);
    EXPECT_TRUE(scene.slide->times.empty()); // no update traversal ran
    EXPECT_EQ(viewer->getFramesRendered(), 0u);
    EXPECT_NE(warnings.capture->text.find("is not finite; no frame rendered"), std::string::npos)
        << warnings.capture->text;
    // The viewer still renders.
    EXPECT_TRUE(viewer->renderFrame(0.5).drawn);
    EXPECT_EQ(viewer->getFramesRendered(), 1u);
}
