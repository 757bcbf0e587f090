// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The threading contract (issue 14, point 4), written to run under ThreadSanitizer (.ci/run's
// build-tsan/) as well as in the plain builds:
//
// - every osgViewer threading model, with a second camera so that the two cull threads of
//   CullThreadPerCameraDrawThreadPerContext share the deformation nodes and the nodekit's
//   per-path state; the deformations are animated by update callbacks, as OSG requires of edits,
//   and the frames run back to back through osgViewer::Viewer::frame(), so that the draw of one
//   frame overlaps the update and cull of the next where the model allows it;
// - an application thread that computes control points and hands them to an update callback
//   (the pattern the DeformationNode header documents), against the same scene set directly;
// - the oracle of each: the single-threaded picture of the same final state.

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>

#include "support/ImageCompare.h"
#include "support/TestScenes.h"

#include <osg/AutoTransform>
#include <osg/Geode>
#include <osg/LOD>
#include <osg/MatrixTransform>
#include <osgUtil/CullVisitor>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

using osgTrilinear::DeformationGrid;
using osgTrilinear::FrameCapture;
using osgTrilinear::HeadlessViewer;
using osgTrilinear::RenderOptions;
using osgTrilinear::TrilinearTransform;
using osgViewer::ViewerBase;

namespace
{

const osg::BoundingBoxd Domain(-1.2, -1.2, -1.2, 1.2, 1.2, 1.2);

// The outer grid's control points at animation phase t: a bend along x that changes with t.
std::vector<osg::Vec3d> outerPoints(double t)
{
    std::vector<osg::Vec3d> points;
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 4; ++i)
            {
                const osg::Vec3d q(Domain.xMin() + 2.4 * i / 4.0, Domain.yMin() + 1.2 * j,
                                   Domain.zMin() + 1.2 * k);
                points.push_back(q + osg::Vec3d(0.0, 0.0, 0.5 * std::sin(q.x() * 1.3 + t)));
            }
    return points;
}

// The inner cuboid's corner 7 at phase t (the others stay at the domain's corners).
osg::Vec3d innerCorner(double t)
{
    return osg::Vec3d(0.5 + 0.2 * std::cos(t), 0.5, 0.5 + 0.2 * std::sin(t));
}

// Two deformed paths to one sphere: below the outer grid directly, and through a shifted
// MatrixTransform and a non-linear cuboid nested in it.
struct Scene
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<DeformationGrid> outer = new DeformationGrid;
    osg::ref_ptr<TrilinearTransform> inner = new TrilinearTransform;

    Scene()
    {
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(testsupport::makeLatLongSphere(0.45f, 24, 12).get());
        outer->setDomain(Domain);
        outer->setResolution(4, 2, 2);
        outer->setDataVariance(osg::Object::DYNAMIC);
        inner->setDomain(osg::BoundingBoxd(-0.5, -0.5, -0.5, 0.5, 0.5, 0.5));
        inner->setDataVariance(osg::Object::DYNAMIC);
        osg::ref_ptr<osg::MatrixTransform> shift =
            new osg::MatrixTransform(osg::Matrix::translate(0.6, 0.0, 0.0));
        outer->addChild(geode.get());
        outer->addChild(shift.get());
        shift->addChild(inner.get());
        inner->addChild(geode.get());
        root->addChild(outer.get());
        apply(0.0);
    }

    void apply(double t)
    {
        outer->setControlPoints(outerPoints(t));
        inner->setCorner(7, innerCorner(t));
    }
};

// Animates the scene from the frame number, in the update traversal.
class Animate : public osg::NodeCallback
{
public:
    explicit Animate(Scene& scene) : _scene(scene) {}
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        if (nv->getFrameStamp())
            _scene.apply(phase(nv->getFrameStamp()->getFrameNumber()));
        traverse(node, nv);
    }
    static double phase(unsigned int frame) { return 0.25 * frame; }

private:
    Scene& _scene;
};

RenderOptions options(ViewerBase::ThreadingModel model)
{
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.threadingModel = model;
    o.viewMatrix = osg::Matrixd::lookAt(osg::Vec3d(0.3, -6.0, 1.0), osg::Vec3d(0.3, 0.0, 0.0),
                                        osg::Vec3d(0.0, 0.0, 1.0));
    o.computeNearFar = false;
    return o;
}

// A viewer with a second camera (a slave on the same context, drawn after the master over the
// whole viewport with another view, clearing depth only), so that
// CullThreadPerCameraDrawThreadPerContext culls the scene in two threads at once; the capture
// moves to the slave, so that the image holds both cameras' pictures.
osg::ref_ptr<HeadlessViewer> makeViewer(ViewerBase::ThreadingModel model, osg::Node* scene)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options(model));
    if (!viewer->valid())
        return viewer;
    viewer->addSlaveCamera(osg::Matrixd::rotate(0.6, 0.0, 0.0, 1.0) *
                           osg::Matrixd::translate(-0.7, 0.4, 0.0));
    viewer->setSceneData(scene);
    return viewer;
}

// The single-threaded picture of the scene at phase t, from a scene of its own.
osg::ref_ptr<osg::Image> reference(double t)
{
    Scene scene;
    scene.apply(t);
    osg::ref_ptr<HeadlessViewer> viewer = makeViewer(ViewerBase::SingleThreaded, scene.root.get());
    if (!viewer->valid())
        return nullptr;
    viewer->renderFrame(); // the programs are built in the first frame's draw
    return viewer->renderFrame().color;
}

} // namespace

class ThreadingModelGLTest : public ::testing::TestWithParam<ViewerBase::ThreadingModel>
{
};

TEST_P(ThreadingModelGLTest, AnimatedInUpdateCallbacksDrawsTheSingleThreadedPicture)
{
    Scene scene;
    scene.root->setUpdateCallback(new Animate(scene));
    osg::ref_ptr<HeadlessViewer> viewer = makeViewer(GetParam(), scene.root.get());
    ASSERT_TRUE(viewer->valid());
    // Back to back: frame() does not wait for the draw, so the models overlap what they may.
    for (int n = 0; n < 24; ++n)
        viewer->getViewer()->frame();
    const FrameCapture last = viewer->renderFrame();
    ASSERT_TRUE(last.drawn && last.color);
    osg::ref_ptr<osg::Image> expected = reference(Animate::phase(last.frameNumber));
    ASSERT_TRUE(expected);
    EXPECT_TRUE(testsupport::imagesMatch(*expected, *last.color, 1, 0.0,
                                         "threading_model" + std::to_string(int(GetParam()))))
        << "frame " << last.frameNumber;
    // The animation is visible: the picture of another phase differs.
    osg::ref_ptr<osg::Image> other = reference(Animate::phase(last.frameNumber) + 1.5);
    ASSERT_TRUE(other);
    EXPECT_GT(testsupport::compareImages(*other, *last.color, 8).pixelsOverThreshold, 20u);
}

INSTANTIATE_TEST_SUITE_P(Models, ThreadingModelGLTest,
                         ::testing::Values(ViewerBase::SingleThreaded,
                                           ViewerBase::CullDrawThreadPerContext,
                                           ViewerBase::DrawThreadPerContext,
                                           ViewerBase::CullThreadPerCameraDrawThreadPerContext),
                         [](const ::testing::TestParamInfo<ViewerBase::ThreadingModel>& info)
                         {
                             switch (info.param)
                             {
                             case ViewerBase::SingleThreaded:
                                 return std::string("SingleThreaded");
                             case ViewerBase::CullDrawThreadPerContext:
                                 return std::string("CullDrawThreadPerContext");
                             case ViewerBase::DrawThreadPerContext:
                                 return std::string("DrawThreadPerContext");
                             default:
                                 return std::string("CullThreadPerCameraDrawThreadPerContext");
                             }
                         });

namespace
{

// An application's transform that turns about z to the view point, with osg's class names (no
// META_Node, as an application's subclass often has): nothing in its class tells the nodekit
// that its matrix follows the camera.
class TurnToViewPoint : public osg::Transform
{
public:
    TurnToViewPoint(const osg::Vec3d& position, bool follows)
        : _position(position), _follows(follows)
    {
    }
    bool computeLocalToWorldMatrix(osg::Matrix& m, osg::NodeVisitor* nv) const override
    {
        m.preMult(local(nv));
        return true;
    }
    bool computeWorldToLocalMatrix(osg::Matrix& m, osg::NodeVisitor* nv) const override
    {
        m.postMult(osg::Matrix::inverse(local(nv)));
        return true;
    }

private:
    osg::Matrix local(osg::NodeVisitor* nv) const
    {
        // (The view point: below a deformation the cull visitor's eye point is its domain's
        // centre, its view point the undeformed eye.)
        const osg::Vec3d d = nv && _follows ? osg::Vec3d(nv->getViewPoint()) - _position
                                            : osg::Vec3d(0.0, -1.0, 0.0);
        // (Three times the angle: the turn shows in the pictures.)
        return osg::Matrix::rotate(3.0 * std::atan2(d.x(), -d.y()), 0.0, 0.0, 1.0) *
               osg::Matrix::translate(_position);
    }
    osg::Vec3d _position;
    bool _follows;
};

// The same turn pushed by an application's cull callback on a plain osg::Group.
class TurnInCull : public osg::NodeCallback
{
public:
    TurnInCull(const osg::Vec3d& position, bool follows) : _position(position), _follows(follows) {}
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        osgUtil::CullVisitor* cv = nv->asCullVisitor();
        if (!cv)
        {
            traverse(node, nv);
            return;
        }
        const osg::Vec3d d =
            _follows ? osg::Vec3d(cv->getViewPoint()) - _position : osg::Vec3d(0.0, -1.0, 0.0);
        osg::ref_ptr<osg::RefMatrix> m =
            new osg::RefMatrix(osg::Matrix::rotate(3.0 * std::atan2(d.x(), -d.y()), 0.0, 0.0, 1.0) *
                               osg::Matrix::translate(_position) * *cv->getModelViewMatrix());
        cv->pushModelViewMatrix(m.get(), osg::Transform::RELATIVE_RF);
        traverse(node, nv);
        cv->popModelViewMatrix();
    }

private:
    osg::Vec3d _position;
    bool _follows;
};

// A nested deformation below an osg::AutoTransform that turns to the screen: between the two
// deformations the matrix differs per camera, so that the nested path's inner stage does too.
// With an osg::LOD in its place (between: a group that follows no camera) the paths are shared;
// with ownClass a TurnToViewPoint (facing: it follows the view point), or with inCull a group
// with a TurnInCull callback, and a third deformation nested below.
osg::ref_ptr<osg::Group> screenFacingScene(bool facing, bool lod = false, bool ownClass = false,
                                           bool inCull = false)
{
    Scene scene;
    scene.inner->setCorner(7, osg::Vec3d(0.9, 0.5, 0.8));
    osg::ref_ptr<osg::Group> between;
    if (inCull)
    {
        between = new osg::Group;
        between->setCullCallback(new TurnInCull(osg::Vec3d(0.6, 0.0, 0.0), facing));
        ownClass = true;
    }
    else if (ownClass)
        between = new TurnToViewPoint(osg::Vec3d(0.6, 0.0, 0.0), facing);
    else if (lod)
    {
        osg::ref_ptr<osg::LOD> range = new osg::LOD;
        range->setRange(0, 0.0f, 1e6f);
        between = range;
    }
    else
    {
        osg::ref_ptr<osg::AutoTransform> turn = new osg::AutoTransform;
        turn->setAutoRotateMode(facing ? osg::AutoTransform::ROTATE_TO_SCREEN
                                       : osg::AutoTransform::NO_ROTATION);
        turn->setPosition(osg::Vec3d(0.6, 0.0, 0.0));
        between = turn;
    }
    osg::ref_ptr<osg::Node> inner = scene.inner;
    osg::Group* shift = scene.outer->getChild(1)->asGroup();
    shift->removeChild(inner.get());
    scene.outer->removeChild(shift);
    scene.outer->addChild(between.get());
    between->addChild(inner.get());
    if (ownClass)
    {
        // A third deformation below the nested one: its steps read the nested path's stage
        // without that path's lock.
        osg::ref_ptr<TrilinearTransform> deeper = new TrilinearTransform;
        deeper->setDomain(osg::BoundingBoxd(-0.5, -0.5, -0.5, 0.5, 0.5, 0.5));
        deeper->setCorner(6, osg::Vec3d(-0.6, 0.6, 0.4));
        osg::ref_ptr<osg::Node> geode = scene.inner->getChild(0);
        scene.inner->removeChild(geode.get());
        scene.inner->addChild(deeper.get());
        deeper->addChild(geode.get());
    }
    return scene.root;
}

// The paths the nodekit keeps for screenFacingScene(true, lod) while a viewer with one or two
// cameras draws it (the scene and its paths go before the next count).
unsigned int pathsKept(bool lod, bool twoCameras)
{
    const unsigned int before = osgTrilinear::getDeformationStatistics().cachedPaths;
    osg::ref_ptr<osg::Group> scene = screenFacingScene(true, lod);
    osg::ref_ptr<HeadlessViewer> viewer;
    if (twoCameras)
        viewer = makeViewer(ViewerBase::SingleThreaded, scene.get());
    else
        viewer = new HeadlessViewer(options(ViewerBase::SingleThreaded));
    if (!viewer->valid())
        return 0;
    if (!twoCameras)
        viewer->setSceneData(scene.get());
    for (int n = 0; n < 3; ++n)
        viewer->renderFrame();
    return osgTrilinear::getDeformationStatistics().cachedPaths - before;
}

// The picture after a few frames; compositions: those of the frames after the first ones (each
// view's inner stage is composed once, not again at each cull).
osg::ref_ptr<osg::Image> screenFacingPicture(ViewerBase::ThreadingModel model, bool facing,
                                             unsigned int* compositions = nullptr,
                                             bool ownClass = false, bool inCull = false)
{
    osg::ref_ptr<osg::Group> root = screenFacingScene(facing, false, ownClass, inCull);
    osg::ref_ptr<HeadlessViewer> viewer = makeViewer(model, root.get());
    if (!viewer->valid())
        return nullptr;
    for (int n = 0; n < 3; ++n)
        viewer->getViewer()->frame();
    viewer->renderFrame(); // (the draws of the frames before are done)
    osgTrilinear::resetDeformationStatistics();
    for (int n = 0; n < 3; ++n)
        viewer->getViewer()->frame();
    osg::ref_ptr<osg::Image> picture = viewer->renderFrame().color;
    if (compositions)
        *compositions = osgTrilinear::getDeformationStatistics().compositions;
    return picture;
}

} // namespace

TEST_P(ThreadingModelGLTest, AnAutoTransformBetweenTwoDeformationsFollowsEachCamera)
{
    osg::ref_ptr<osg::Image> expected = screenFacingPicture(ViewerBase::SingleThreaded, true);
    unsigned int compositions = ~0u;
    osg::ref_ptr<osg::Image> actual = screenFacingPicture(GetParam(), true, &compositions);
    ASSERT_TRUE(expected && actual);
    EXPECT_EQ(compositions, 0u) << "the inner stage is composed again while nothing changes";
    EXPECT_TRUE(testsupport::imagesMatch(*expected, *actual, 1, 0.0,
                                         "threading_facing" + std::to_string(int(GetParam()))));
    // The turn to each camera is visible: without it the picture differs.
    osg::ref_ptr<osg::Image> unturned = screenFacingPicture(ViewerBase::SingleThreaded, false);
    ASSERT_TRUE(unturned);
    EXPECT_GT(testsupport::compareImages(*unturned, *expected, 8).pixelsOverThreshold, 20u);
}

// The same with an application's transform that turns to the view point under osg's class
// names: the subgraph watch takes it for a fixed transform, so the cameras first share the
// nested path. The second camera's cull found that path's stage composed in the same frame from
// another matrix: composing it again would rewrite what the first camera's nested steps read
// without the path's lock (its inner grid) and its draw reads (the cuboid uniform). It takes a
// path of its own instead, and the node keeps its nested paths per view from then on. Before,
// each camera composed the shared stage again at each cull (16 compositions in 3 steady frames,
// the pictures of the draw-thread models drawn with the other camera's stage, and under
// ThreadSanitizer a race of the cull's rewrite of the shared inner grid texture with the draw
// thread, osg::TextureObjectSet::orphan from composeInnerStage, DrawThreadPerContext).
TEST_P(ThreadingModelGLTest, AnApplicationTransformThatFollowsTheCameraBetweenTwoDeformations)
{
    osg::ref_ptr<osg::Image> expected =
        screenFacingPicture(ViewerBase::SingleThreaded, true, nullptr, true);
    unsigned int compositions = ~0u;
    osg::ref_ptr<osg::Image> actual = screenFacingPicture(GetParam(), true, &compositions, true);
    ASSERT_TRUE(expected && actual);
    EXPECT_EQ(compositions, 0u) << "the inner stage is composed again while nothing changes";
    EXPECT_TRUE(testsupport::imagesMatch(*expected, *actual, 1, 0.0,
                                         "threading_own_turn" + std::to_string(int(GetParam()))));
    // The turn to the view point is visible: without it the picture differs.
    osg::ref_ptr<osg::Image> unturned =
        screenFacingPicture(ViewerBase::SingleThreaded, false, nullptr, true);
    ASSERT_TRUE(unturned);
    EXPECT_GT(testsupport::compareImages(*unturned, *expected, 8).pixelsOverThreshold, 20u);
}

// The same with the turn pushed by a cull callback of a plain group.
TEST_P(ThreadingModelGLTest, AnApplicationCullCallbackThatTurnsBetweenTwoDeformations)
{
    osg::ref_ptr<osg::Image> expected =
        screenFacingPicture(ViewerBase::SingleThreaded, true, nullptr, true, true);
    unsigned int compositions = ~0u;
    osg::ref_ptr<osg::Image> actual =
        screenFacingPicture(GetParam(), true, &compositions, true, true);
    ASSERT_TRUE(expected && actual);
    EXPECT_EQ(compositions, 0u) << "the inner stage is composed again while nothing changes";
    EXPECT_TRUE(testsupport::imagesMatch(*expected, *actual, 1, 0.0,
                                         "threading_cull_turn" + std::to_string(int(GetParam()))));
    osg::ref_ptr<osg::Image> unturned =
        screenFacingPicture(ViewerBase::SingleThreaded, false, nullptr, true, true);
    ASSERT_TRUE(unturned);
    EXPECT_GT(testsupport::compareImages(*unturned, *expected, 8).pixelsOverThreshold, 20u);
}

// Per view only where the matrix between follows the camera: below the AutoTransform the second
// camera keeps a nested path of its own, below an LOD the cameras share it.
TEST(ThreadingGLTest, NestedPathsArePerViewOnlyBelowTransformsThatFollowTheCamera)
{
    const unsigned int turningOne = pathsKept(false, false);
    EXPECT_GT(turningOne, 0u);
    EXPECT_EQ(pathsKept(false, true), turningOne + 1);
    const unsigned int lodOne = pathsKept(true, false);
    EXPECT_GT(lodOne, 0u);
    EXPECT_EQ(pathsKept(true, true), lodOne);
}

namespace
{

// What an application thread hands to the scene: the newest phase, taken by an update callback
// (the documented pattern: the nodes are edited in the update traversal only).
class Mailbox : public osg::NodeCallback
{
public:
    explicit Mailbox(Scene& scene) : _scene(scene) {}
    void post(double t, std::vector<osg::Vec3d> points, osg::Vec3d corner)
    {
        std::lock_guard<std::mutex> lock(_mutex);
        _t = t;
        _points = std::move(points);
        _corner = corner;
        _fresh = true;
    }
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        {
            std::lock_guard<std::mutex> lock(_mutex);
            if (_fresh)
            {
                _scene.outer->setControlPoints(_points);
                _scene.inner->setCorner(7, _corner);
                _applied = _t;
                _fresh = false;
            }
        }
        traverse(node, nv);
    }
    double applied()
    {
        std::lock_guard<std::mutex> lock(_mutex);
        return _applied;
    }

private:
    Scene& _scene;
    std::mutex _mutex;
    double _t = 0.0, _applied = -1.0;
    std::vector<osg::Vec3d> _points;
    osg::Vec3d _corner;
    bool _fresh = false;
};

} // namespace

TEST(ThreadingGLTest, AnApplicationThreadEditsThroughAnUpdateCallback)
{
    Scene scene;
    osg::ref_ptr<Mailbox> mailbox = new Mailbox(scene);
    scene.root->setUpdateCallback(mailbox.get());
    osg::ref_ptr<HeadlessViewer> viewer =
        makeViewer(ViewerBase::CullThreadPerCameraDrawThreadPerContext, scene.root.get());
    ASSERT_TRUE(viewer->valid());

    std::atomic<bool> stop{false};
    std::thread worker(
        [&]
        {
            for (int n = 0; !stop.load(); ++n)
            {
                const double t = 0.1 * (n % 60);
                mailbox->post(t, outerPoints(t), innerCorner(t));
                std::this_thread::yield();
            }
        });
    for (int n = 0; n < 20; ++n)
        viewer->getViewer()->frame();
    stop = true;
    worker.join();
    // The final state, posted once more after the worker stopped, then drawn.
    const double t = 2.75;
    mailbox->post(t, outerPoints(t), innerCorner(t));
    const FrameCapture last = viewer->renderFrame();
    ASSERT_TRUE(last.drawn && last.color);
    EXPECT_EQ(mailbox->applied(), t);
    osg::ref_ptr<osg::Image> expected = reference(t);
    ASSERT_TRUE(expected);
    EXPECT_TRUE(testsupport::imagesMatch(*expected, *last.color, 1, 0.0, "threading_mailbox"));
}
