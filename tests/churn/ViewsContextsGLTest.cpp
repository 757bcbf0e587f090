// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Views and contexts (issue 14, point 3): a CompositeViewer with four views on two headless
// contexts draws one scene with nested non-linear deformations (per-context GL state: the grid
// textures, the default program); views come and go at run time, a context is closed and a new
// one opened under the same context ID, and the GL objects go with their nodes.
//
// The oracle of every view is the CPU bake of the scene (osgTrilinear::bakeDeformations, the
// exact nested evaluation into plain geometry) drawn by plain OSG in a viewer of its own with the
// same camera: no deformation node, grid texture or nodekit program takes part in it, so a stale
// texture or program name, or per-view state taken from another view, shows as a difference.
// The GL objects are counted by OSG (the texture object manager of the context) and by GL itself
// (glIsProgram / glIsTexture over the names in use), not against fixed numbers: before and after.
#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/HeadlessContext>
#include <osgTrilinear/math/Deformations>

#include "support/DropInOracle.h"
#include "support/ImageCompare.h"
#include "support/TestScenes.h"

#include <osg/ContextData>
#include <osg/GLExtensions>
#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osg/Switch>
#include <osg/Texture>
#include <osgViewer/CompositeViewer>

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

using namespace osgTrilinear;
using namespace testsupport;

namespace
{

const int Side = 64; // each view's viewport; a context holds two side by side

// The views' eyes (all look at the model's centre).
const osg::Vec3d Eyes[] = {osg::Vec3d(1.5, -5.5, 2.5), osg::Vec3d(-5.0, -2.0, 2.0),
                           osg::Vec3d(4.0, 3.0, 3.0),  osg::Vec3d(0.5, 5.5, -1.5),
                           osg::Vec3d(-3.0, 4.0, 4.0), osg::Vec3d(5.5, -1.0, -1.0),
                           osg::Vec3d(-1.0, -5.5, 1.0)};
const int NumEyes = int(sizeof(Eyes) / sizeof(Eyes[0]));
const int UnlitEye = NumEyes - 1; // the view from it has no headlight

OracleView viewFrom(int eye)
{
    OracleView v;
    v.width = v.height = Side;
    v.eye = Eyes[eye];
    v.center = osg::Vec3d(0.3, 0.0, 0.3);
    v.frames = 1;
    v.headlight = eye != UnlitEye;
    return v;
}

// A sphere below an outer grid (bend and twist), a smaller one below a nested twisted grid in it
// (GL state per context: the outer grid texture on unit 7, the nested path's inner grid texture
// on unit 15, the PRECISE default program), and beside them a small sphere below a grid in
// HARDWARE mode (its own texture, the other default program).
struct Scene
{
    osg::ref_ptr<osg::Switch> root;
    osg::ref_ptr<DeformationGrid> outer, hardware;
};

Scene makeScene()
{
    namespace m = osgTrilinear::math;
    osg::ref_ptr<osg::Geode> big = new osg::Geode, small = new osg::Geode;
    big->addDrawable(makeLatLongSphere(1.0f, 24, 12).get());
    small->addDrawable(makeLatLongSphere(0.35f, 16, 8).get());
    const m::Box box(m::Vec3(-0.45), m::Vec3(0.45));
    m::Grid g;
    m::Grid::sample(m::IVec3(2, 2, 2), box, m::twist(box, m::Axis::X, 0.8), g);
    osg::ref_ptr<DeformationGrid> nested = new DeformationGrid;
    nested->setGrid(g);
    nested->addChild(small.get());
    osg::ref_ptr<osg::MatrixTransform> place =
        new osg::MatrixTransform(osg::Matrixd::translate(0.9, 0.0, 0.9));
    place->addChild(nested.get());
    osg::ref_ptr<osg::Group> model = new osg::Group;
    model->addChild(big.get());
    model->addChild(place.get());
    Scene s;
    OracleScene bounds;
    bounds.model = model;
    s.outer = makeRealDeformation(modelBox(bounds));
    s.outer->addChild(model.get());
    osg::ref_ptr<osg::Geode> aside = new osg::Geode;
    aside->addDrawable(makeLatLongSphere(0.3f, 12, 6).get());
    osg::ref_ptr<osg::MatrixTransform> asidePlace =
        new osg::MatrixTransform(osg::Matrixd::translate(-0.8, -0.6, -0.9));
    asidePlace->addChild(aside.get());
    bounds.model = asidePlace;
    s.hardware = makeRealDeformation(modelBox(bounds));
    s.hardware->setEvaluationMode(DeformationNode::HARDWARE);
    s.hardware->addChild(asidePlace.get());
    s.root = new osg::Switch;
    s.root->addChild(s.outer.get());
    s.root->addChild(s.hardware.get());
    return s;
}

// The oracle pictures of the scene from every eye.
std::vector<OracleRender> bakeOracles(const Scene& scene)
{
    osg::ref_ptr<osg::Group> baked = new osg::Group;
    baked->addChild(bakeDeformations(*scene.root).get());
    std::vector<OracleRender> oracles;
    for (int e = 0; e < NumEyes; ++e)
        oracles.push_back(renderOracleView(baked.get(), viewFrom(e)));
    return oracles;
}

// What GL itself says is alive in the current context: the program and texture names among the
// first MaxName (names are small integers on Mesa and the usual drivers).
struct GLCensus
{
    unsigned int programs = 0, textures = 0;
};

GLCensus takeGLCensus()
{
    using IsName = GLboolean(GL_APIENTRY*)(GLuint);
    static IsName isProgram = reinterpret_cast<IsName>(osg::getGLExtensionFuncPtr("glIsProgram"));
    static IsName isTexture = reinterpret_cast<IsName>(osg::getGLExtensionFuncPtr("glIsTexture"));
    const GLuint MaxName = 1024;
    GLCensus c;
    for (GLuint n = 1; isProgram && isTexture && n <= MaxName; ++n)
    {
        c.programs += isProgram(n) ? 1 : 0;
        c.textures += isTexture(n) ? 1 : 0;
    }
    return c;
}

// Reads the view's viewport back after its camera has drawn (on the context's draw thread) and
// takes the GL census when asked.
class ViewCapture : public osg::Camera::DrawCallback
{
public:
    void operator()(osg::RenderInfo& info) const override
    {
        const osg::Viewport* vp = info.getCurrentCamera()->getViewport();
        OracleRender r;
        r.color = new osg::Image;
        r.color->readPixels(int(vp->x()), int(vp->y()), int(vp->width()), int(vp->height()),
                            GL_RGBA, GL_UNSIGNED_BYTE);
        r.depth = new osg::Image;
        r.depth->readPixels(int(vp->x()), int(vp->y()), int(vp->width()), int(vp->height()),
                            GL_DEPTH_COMPONENT, GL_FLOAT);
        const GLCensus c = census ? takeGLCensus() : GLCensus();
        std::lock_guard<std::mutex> lock(_mutex);
        _last = r;
        _counted = c;
        _frame = info.getState()->getFrameStamp()->getFrameNumber();
        ++_draws;
        _drawn.notify_all();
    }

    /** Waits until frame (or a later one) is drawn; false after 30 s. */
    bool waitFor(unsigned int frame) const
    {
        std::unique_lock<std::mutex> lock(_mutex);
        return _drawn.wait_for(lock, std::chrono::seconds(30),
                               [&] { return _draws > 0 && _frame >= frame; });
    }

    OracleRender last() const
    {
        std::lock_guard<std::mutex> lock(_mutex);
        return _last;
    }
    GLCensus counted() const
    {
        std::lock_guard<std::mutex> lock(_mutex);
        return _counted;
    }
    unsigned int draws() const
    {
        std::lock_guard<std::mutex> lock(_mutex);
        return _draws;
    }

    bool census = false; ///< set before the first frame

private:
    mutable std::mutex _mutex;
    mutable std::condition_variable _drawn;
    mutable OracleRender _last;
    mutable GLCensus _counted;
    mutable unsigned int _frame = 0, _draws = 0;
};

osg::ref_ptr<HeadlessContext> openContext()
{
    osg::ref_ptr<HeadlessContext> gc =
        new HeadlessContext(HeadlessContext::createTraits(2 * Side, Side).get());
    return gc->valid() ? gc : nullptr;
}

unsigned int contextID(osg::GraphicsContext* gc)
{
    return gc->getState()->getContextID();
}

struct ViewSlot
{
    osg::ref_ptr<osgViewer::View> view;
    osg::ref_ptr<ViewCapture> capture;
    int eye = 0;
};

// A view on gc in viewport slot (0 left, 1 right) with eye's camera, as the oracle has it.
ViewSlot addView(osgViewer::CompositeViewer& viewer, HeadlessContext* gc, int slot, int eye,
                 osg::Node* scene)
{
    const OracleView ov = viewFrom(eye);
    ViewSlot s;
    s.eye = eye;
    s.view = new osgViewer::View;
    s.view->setLightingMode(ov.headlight ? osg::View::HEADLIGHT : osg::View::NO_LIGHT);
    osg::Camera* camera = s.view->getCamera();
    camera->setGraphicsContext(gc);
    camera->setViewport(new osg::Viewport(slot * Side, 0, Side, Side));
    camera->setDrawBuffer(gc->getDefaultBuffer());
    camera->setReadBuffer(gc->getDefaultBuffer());
    camera->setClearColor(ov.background);
    camera->setProjectionMatrixAsPerspective(30.0, 1.0, ov.zNear, ov.zFar);
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    camera->setViewMatrix(osg::Matrixd::lookAt(ov.eye, ov.center, ov.up));
    s.capture = new ViewCapture;
    camera->setFinalDrawCallback(s.capture.get());
    s.view->setSceneData(scene);
    viewer.addView(s.view.get());
    return s;
}

// Removes views[index] from the viewer and destroys it (its camera leaves the context), with the
// viewer's threads stopped as OSG requires while a context's cameras change.
void removeView(osgViewer::CompositeViewer& viewer, std::vector<ViewSlot>& views, std::size_t index)
{
    viewer.stopThreading();
    viewer.removeView(views[index].view.get());
    views.erase(views.begin() + std::ptrdiff_t(index));
    viewer.startThreading();
}

// Renders count frames, each drawn by every view before the next (draw threads included).
void renderFrames(osgViewer::CompositeViewer& viewer, int count)
{
    for (int i = 0; i < count; ++i)
    {
        viewer.frame();
        const unsigned int frame = viewer.getViewerFrameStamp()->getFrameNumber();
        for (unsigned int v = 0; v < viewer.getNumViews(); ++v)
            if (const ViewCapture* c = dynamic_cast<const ViewCapture*>(
                    viewer.getView(v)->getCamera()->getFinalDrawCallback()))
                ASSERT_TRUE(c->waitFor(frame)) << "view " << v << " did not draw frame " << frame;
    }
}

// Every view's last picture against the oracle of its eye.
void expectViewsMatch(const std::vector<ViewSlot>& views, const std::vector<OracleRender>& oracles,
                      const std::string& step)
{
    for (std::size_t i = 0; i < views.size(); ++i)
    {
        const ViewSlot& v = views[i];
        OracleOutcome o;
        o.expected = oracles[v.eye];
        o.actual = v.capture->last();
        o.difference = compareOracleRenders(o.expected, o.actual);
        EXPECT_GT(o.difference.coveredExpected, 500u) << "the model fills the view";
        const std::string name =
            step + "_view" + std::to_string(i) + "_eye" + std::to_string(v.eye);
        EXPECT_TRUE(o.difference.within())
            << name << ": silhouette " << o.difference.silhouette << ", mean colour "
            << o.difference.meanColour << " (covered " << o.difference.coveredActual << " of "
            << o.difference.coveredExpected << " expected)";
        if (!o.difference.within())
            writeOracleImages(o, name);
    }
}

unsigned int cachedViews()
{
    return getDeformationStatistics().cachedViews;
}

} // namespace

using ThreadingModel = osgViewer::ViewerBase::ThreadingModel;

class ViewsContextsThreadingGLTest : public ::testing::TestWithParam<ThreadingModel>
{
};

// Single-threaded, and with a draw thread per context (every camera of a frame is then culled
// before the contexts draw it).
TEST_P(ViewsContextsThreadingGLTest, FourViewsOnTwoContextsComeAndGoAndAContextIsReplaced)
{
    Scene scene = makeScene();
    const std::vector<OracleRender> oracles = bakeOracles(scene);
    for (const OracleRender& o : oracles)
        ASSERT_TRUE(o.valid());

    osg::ref_ptr<HeadlessContext> a = openContext(), b = openContext();
    ASSERT_TRUE(a && b);
    ASSERT_NE(contextID(a.get()), contextID(b.get()));
    osg::ref_ptr<osgViewer::CompositeViewer> viewer = new osgViewer::CompositeViewer;
    viewer->setThreadingModel(GetParam());
    viewer->setKeyEventSetsDone(0);
    viewer->setQuitEventSetsDone(false);
    std::vector<ViewSlot> views;
    views.push_back(addView(*viewer, a.get(), 0, 0, scene.root.get()));
    views.push_back(addView(*viewer, a.get(), 1, 1, scene.root.get()));
    views.push_back(addView(*viewer, b.get(), 0, 2, scene.root.get()));
    views.push_back(addView(*viewer, b.get(), 1, 3, scene.root.get()));
    viewer->realize();
    ASSERT_TRUE(a->isRealized() && b->isRealized());
    // (The first cull of a context may not know its GL version yet.)
    renderFrames(*viewer, 3);
    expectViewsMatch(views, oracles, "four");
    // One path per deformation (three); on each outermost path (two) a StateSet per view, also
    // where the draw has a thread of its own (osgViewer's Renderer then culls into two
    // SceneViews in turn: keyed by their cull visitors, each view's state was dropped and made
    // again at every frame, and there were two).
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
    const unsigned int perView = 2;
    EXPECT_EQ(cachedViews(), 4 * perView);

    // A view removed at run time: the others draw on, its state goes at the next frame.
    removeView(*viewer, views, 1);
    renderFrames(*viewer, 2);
    expectViewsMatch(views, oracles, "removed");
    EXPECT_EQ(cachedViews(), 3 * perView);

    // A new view in its place, from another eye.
    views.insert(views.begin() + 1, addView(*viewer, a.get(), 1, 4, scene.root.get()));
    renderFrames(*viewer, 2);
    expectViewsMatch(views, oracles, "added");
    EXPECT_EQ(cachedViews(), 4 * perView);

    // A view replaced between two frames by one without a headlight: the new view's cull
    // visitor may live where the old one did (the per-view state is found by it) and must not
    // draw with the old view's matrices or lighting.
    removeView(*viewer, views, 1);
    views.insert(views.begin() + 1, addView(*viewer, a.get(), 1, UnlitEye, scene.root.get()));
    renderFrames(*viewer, 1);
    expectViewsMatch(views, oracles, "swapped");
    renderFrames(*viewer, 1);
    EXPECT_EQ(cachedViews(), 4 * perView);

    // Context b closes. The PRECISE model is hidden in the frames before (an application
    // switching it off): its per-view state is gone when the window closes (the HARDWARE one
    // drawn), its paths are kept for the grace period (getPathGraceFrames()), and b's GL
    // objects must go all the same: the model drawn again on the next context of that ID below
    // must not meet b's names.
    scene.root->setValue(0, false);
    renderFrames(*viewer, 2);
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
    EXPECT_EQ(cachedViews(), 4u);
    const unsigned int idB = contextID(b.get());
    viewer->stopThreading(); // (b's draw thread goes with it)
    for (int i = 3; i >= 2; --i)
        viewer->removeView(views[i].view.get());
    b->close(); // with b's cameras still attached, as osgViewer closes a window
    views.resize(2);
    b = nullptr;

    // A new context takes b's ID (OSG hands out the smallest free one).
    osg::ref_ptr<HeadlessContext> c = openContext();
    ASSERT_TRUE(c);
    ASSERT_EQ(contextID(c.get()), idB) << "the test needs the ID to be reused";
    ASSERT_TRUE(c->realize());
    views.push_back(addView(*viewer, c.get(), 0, 5, scene.root.get()));
    views.push_back(addView(*viewer, c.get(), 1, 2, scene.root.get()));
    scene.root->setAllChildrenOn();
    viewer->startThreading(); // (single-threaded: nothing to start)
    renderFrames(*viewer, 3);
    for (const ViewSlot& v : views)
        EXPECT_GT(v.capture->draws(), 0u);
    expectViewsMatch(views, oracles, "replaced");
    EXPECT_EQ(cachedViews(), 4 * perView);

    viewer = nullptr;
}

INSTANTIATE_TEST_SUITE_P(Models, ViewsContextsThreadingGLTest,
                         ::testing::Values(osgViewer::ViewerBase::SingleThreaded,
                                           osgViewer::ViewerBase::DrawThreadPerContext),
                         [](const ::testing::TestParamInfo<ThreadingModel>& info)
                         {
                             return info.param == osgViewer::ViewerBase::SingleThreaded
                                        ? "SingleThreaded"
                                        : "DrawThreadPerContext";
                         });

TEST(ViewsContextsGLTest, GLObjectsAreReleasedWithTheirNodes)
{
    // One view; beside the deformed subgraph, a plain textured sphere (GL objects of its own
    // that must stay).
    osg::ref_ptr<HeadlessContext> gc = openContext();
    ASSERT_TRUE(gc);
    osg::ref_ptr<osgViewer::CompositeViewer> viewer = new osgViewer::CompositeViewer;
    viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Geode> plain = new osg::Geode;
    plain->addDrawable(makeLatLongSphere(0.5f, 12, 6).get());
    plain->getOrCreateStateSet()->setTextureAttributeAndModes(0, makeCheckerTexture().get());
    osg::ref_ptr<osg::MatrixTransform> aside =
        new osg::MatrixTransform(osg::Matrixd::translate(-1.5, 0.0, 0.0));
    aside->addChild(plain.get());
    root->addChild(aside.get());
    ViewSlot view = addView(*viewer, gc.get(), 0, 0, root.get());
    view.capture->census = true;
    viewer->realize();
    ASSERT_TRUE(gc->isRealized());
    const unsigned int id = contextID(gc.get());
    auto activeTextures = [id]()
    { return osg::get<osg::TextureObjectManager>(id)->getNumberActiveTextureObjects(); };
    auto deletedTextures = [id]()
    { return osg::get<osg::TextureObjectManager>(id)->getNumberDeleted(); };

    renderFrames(*viewer, 2);
    const GLCensus before = view.capture->counted();
    const unsigned int texturesBefore = activeTextures();
    ASSERT_GT(before.textures, 0u); // the census sees the checker texture

    Scene deformed = makeScene();
    root->addChild(deformed.root.get());
    renderFrames(*viewer, 3);
    const GLCensus during = view.capture->counted();
    const unsigned int texturesDuring = activeTextures();
    // A texture per grid on the GPU (the two outermost grids, the nested path's inner grid); the
    // two default programs (OSG links one per define set: maybe more).
    EXPECT_EQ(during.textures, before.textures + 3);
    EXPECT_GE(during.programs, before.programs + 2);
    EXPECT_EQ(texturesDuring - texturesBefore, during.textures - before.textures)
        << "OSG's texture objects and GL's texture names agree";

    // The subgraph removed and released (as an application or the DatabasePager does); the
    // node itself lives on in the test. The deletions run at the next draw.
    const unsigned int deletedBefore = deletedTextures();
    root->removeChild(deformed.root.get());
    deformed.root->releaseGLObjects();
    renderFrames(*viewer, 2);
    const GLCensus after = view.capture->counted();
    EXPECT_EQ(after.textures, before.textures) << "grid textures left in the context";
    EXPECT_EQ(after.programs, before.programs) << "nodekit programs left in the context";
    EXPECT_EQ(activeTextures(), texturesBefore) << "OSG still counts the grid textures active";
    EXPECT_EQ(deletedTextures() - deletedBefore, texturesDuring - texturesBefore)
        << "OSG deleted as many texture objects as the subgraph had made";

    // Drawn again, the subgraph makes its GL objects anew (no stale names: it shows).
    root->addChild(deformed.root.get());
    renderFrames(*viewer, 2);
    EXPECT_EQ(view.capture->counted().textures, during.textures);
    EXPECT_EQ(view.capture->counted().programs, during.programs);
    viewer = nullptr;
}
