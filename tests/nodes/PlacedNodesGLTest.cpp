// SPDX-License-Identifier: MIT
// Nodes that OpenSceneGraph places during cull from the model-view matrix, below a non-linear
// deformation (issue 10, point 5): osg::LOD and osg::PagedLOD choose their children by the
// distance of their deformed centre, osg::Billboard and osg::AutoTransform face the eye where the
// deformation puts them, and depth-sorted (transparent) drawables are sorted by their deformed
// depth.
//
// Two oracles (support/DropInOracle.h): the identity oracle (plain OSG against the barely
// non-linear grid: OSG's own semantics are kept), and the motion oracle: the model below a
// grid that is a rigid motion (plus 1e-4 of the extent at one corner, so the GPU path is taken)
// against plain OSG with the model below an osg::MatrixTransform of the same motion. The motion
// carries the model far enough that a nodekit placing these nodes at their undeformed position
// draws something else; for the LOD and the depth sorting the test checks that picture too (it
// must be outside the thresholds).
#include <support/DropInOracle.h>
#include <support/TestScenes.h>

#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>

#include <osg/AutoTransform>
#include <osg/Billboard>
#include <osg/BlendFunc>
#include <osg/ComputeBoundsVisitor>
#include <osg/CullingSet>
#include <osg/Geode>
#include <osg/LOD>
#include <osg/MatrixTransform>
#include <osg/PagedLOD>
#include <osg/Viewport>
#include <osgUtil/CullVisitor>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

using namespace testsupport;

namespace
{

const OracleThresholds Thresholds;

// Rotated about z by 30 degrees and carried 3 units away from the eye (along +y).
osg::Matrixd awayFromEye()
{
    return osg::Matrixd::rotate(osg::DegreesToRadians(30.0), osg::Z_AXIS) *
           osg::Matrixd::translate(0.0, 3.0, 0.0);
}

// Turned around (the front becomes the back), tilted and moved.
osg::Matrixd turnedAround()
{
    return osg::Matrixd::rotate(osg::PI, osg::Z_AXIS) *
           osg::Matrixd::rotate(osg::DegreesToRadians(20.0), osg::X_AXIS) *
           osg::Matrixd::translate(0.3, 1.0, 0.2);
}

OracleScene sceneOf(osg::Node* content)
{
    OracleScene s;
    s.root = new osg::Group;
    s.parent = s.root;
    osg::ref_ptr<osg::Group> model = new osg::Group;
    model->addChild(content);
    model->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    s.model = model;
    s.root->addChild(model.get());
    return s;
}

osg::ref_ptr<osg::Geode> sphereOf(const osg::Vec4& colour, float radius)
{
    osg::ref_ptr<osg::Geometry> g = makeLatLongSphere(radius, 32, 16, 0.0, osg::PI, false);
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(colour);
    g->setColorArray(c.get(), osg::Array::BIND_OVERALL);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

// A quad in the xz plane (facing -y, the billboards' default) with a colour per corner.
osg::ref_ptr<osg::Geometry> quadOf(float half, const osg::Vec4& tint, float y = 0.0f,
                                   float z = 0.0f)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    v->push_back(osg::Vec3(-half, y, z - half));
    v->push_back(osg::Vec3(half, y, z - half));
    v->push_back(osg::Vec3(half, y, z + half));
    v->push_back(osg::Vec3(-half, y, z + half));
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    c->push_back(osg::componentMultiply(tint, osg::Vec4(1.0f, 0.2f, 0.2f, 1.0f)));
    c->push_back(osg::componentMultiply(tint, osg::Vec4(0.2f, 1.0f, 0.2f, 1.0f)));
    c->push_back(osg::componentMultiply(tint, osg::Vec4(0.2f, 0.2f, 1.0f, 1.0f)));
    c->push_back(tint);
    g->setVertexArray(v.get());
    g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(new osg::DrawArrays(GL_QUADS, 0, 4));
    return g;
}

// The LOD (or PagedLOD) below a transform that halves its frame: its ranges are in its own
// units. Undeformed, the eye is 12.5 of them from its centre (the near child, red); moved away
// 18 (the far child, blue). wrong: the children swapped (what choosing by the undeformed centre
// draws after the motion).
OracleScene lodScene(bool paged, bool wrong, float switchAt = 15.0f, bool pixels = false)
{
    osg::ref_ptr<osg::LOD> lod = paged ? new osg::PagedLOD : new osg::LOD;
    osg::ref_ptr<osg::Node> nearChild = sphereOf(osg::Vec4(0.9f, 0.1f, 0.1f, 1.0f), 2.0f);
    osg::ref_ptr<osg::Node> farChild = sphereOf(osg::Vec4(0.1f, 0.2f, 0.9f, 1.0f), 2.0f);
    osg::Node* first = wrong ? farChild.get() : nearChild.get();
    osg::Node* second = wrong ? nearChild.get() : farChild.get();
    if (pixels)
    {
        // Pixel sizes: the far child below switchAt pixels, the near one above.
        lod->setRangeMode(osg::LOD::PIXEL_SIZE_ON_SCREEN);
        std::swap(first, second);
    }
    lod->addChild(first, 0.0f, switchAt);
    lod->addChild(second, switchAt, 1e6f);
    osg::ref_ptr<osg::MatrixTransform> half =
        new osg::MatrixTransform(osg::Matrixd::scale(0.5, 0.5, 0.5));
    half->addChild(lod.get());
    return sceneOf(half.get());
}

// OSG's pixel size of a sphere seen by the oracle's camera (to put a LOD's switch between two
// positions; the pictures are still plain OSG's).
float pixelSizeSeen(const osg::Vec3d& centre, float radius)
{
    const OracleView view;
    const osg::Matrixd projection =
        osg::Matrixd::perspective(osgTrilinear::RenderOptions().fovy,
                                  double(view.width) / view.height, view.zNear, view.zFar);
    osg::ref_ptr<osg::Viewport> viewport = new osg::Viewport(0, 0, view.width, view.height);
    const osg::Vec4 v = osg::CullingSet::computePixelSizeVector(
        *viewport, projection, osg::Matrixd::lookAt(view.eye, view.center, view.up));
    return radius / float(osg::Vec4(osg::Vec3(centre), 1.0f) * v);
}

// Billboards rotating about the eye (two drawables) or about an axis.
OracleScene billboardScene(osg::Billboard::Mode mode)
{
    osg::ref_ptr<osg::Billboard> b = new osg::Billboard;
    b->setMode(mode);
    b->setAxis(osg::Z_AXIS);
    b->addDrawable(quadOf(0.5f, osg::Vec4(1, 1, 1, 1)).get(), osg::Vec3(-0.7f, 0.0f, 0.0f));
    b->addDrawable(quadOf(0.4f, osg::Vec4(1, 1, 0.5f, 1)).get(), osg::Vec3(0.7f, 0.2f, 0.3f));
    return sceneOf(b.get());
}

// An AutoTransform rotated to the screen and scaled to 30 pixels per unit.
OracleScene autoTransformScene()
{
    osg::ref_ptr<osg::AutoTransform> at = new osg::AutoTransform;
    at->setAutoRotateMode(osg::AutoTransform::ROTATE_TO_SCREEN);
    at->setAutoScaleToScreen(true);
    at->setPosition(osg::Vec3d(0.3, 0.0, 0.2));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    osg::ref_ptr<osg::Geometry> q = quadOf(30.0f, osg::Vec4(1, 1, 1, 1));
    // Into the xy plane: facing +z, the screen's normal once rotated to the screen.
    for (osg::Vec3& p : *static_cast<osg::Vec3Array*>(q->getVertexArray()))
        p.set(p.x(), p.z(), 0.0f);
    geode->addDrawable(q.get());
    at->addChild(geode.get());
    // A sphere beside it gives the domain an extent in model units.
    osg::ref_ptr<osg::Group> g = new osg::Group;
    g->addChild(at.get());
    g->addChild(sphereOf(osg::Vec4(0.6f, 0.6f, 0.6f, 1.0f), 0.6f).get());
    return sceneOf(g.get());
}

// Two half-transparent quads one behind the other (red behind green as seen from the eye after
// turnedAround()). wrong: drawn in traversal order, the nearer first (what sorting by the
// undeformed depth draws after the motion).
OracleScene transparentScene(bool wrong)
{
    osg::ref_ptr<osg::Group> g = new osg::Group;
    const osg::Vec4 red(1.0f, 0.0f, 0.0f, 0.5f), green(0.0f, 1.0f, 0.0f, 0.5f);
    osg::ref_ptr<osg::Geode> front = new osg::Geode, back = new osg::Geode;
    // Offset in z so that depths of the inner model-view matrix (-z) sort them wrongly too.
    osg::ref_ptr<osg::Geometry> r = quadOf(0.8f, red, -0.3f, 0.1f),
                                g2 = quadOf(1.0f, green, 0.3f, -0.1f);
    for (osg::Geometry* q : {r.get(), g2.get()})
        q->setColorArray(new osg::Vec4Array(1, q == r.get() ? &red : &green),
                         osg::Array::BIND_OVERALL);
    front->addDrawable(r.get());
    back->addDrawable(g2.get());
    for (osg::Geode* geode : {front.get(), back.get()})
    {
        osg::StateSet* ss = geode->getOrCreateStateSet();
        ss->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
        if (wrong)
            ss->setRenderBinDetails(10, "TraversalOrderBin");
        else
            ss->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    }
    // Traversal order: the undeformed back first, as a sort by undeformed depth would draw.
    g->addChild(back.get());
    g->addChild(front.get());
    return sceneOf(g.get());
}

void report(const char* what, const std::string& name, const OracleOutcome& o)
{
    std::printf("[ oracle ] %-8s %-24s silhouette %.4f  mean colour %.4f  (covered %u/%u)\n", what,
                name.c_str(), o.difference.silhouette, o.difference.meanColour,
                o.difference.coveredExpected, o.difference.coveredActual);
}

void expectWithin(const char* what, const std::string& name, const OracleOutcome& o)
{
    report(what, name, o);
    EXPECT_TRUE(o.gpuPathTaken) << "the GPU path was not taken";
    EXPECT_GT(o.difference.coveredExpected, 128u * 128u / 50) << "too little content";
    EXPECT_TRUE(o.difference.within(Thresholds))
        << what << ": silhouette " << o.difference.silhouette << ", mean colour "
        << o.difference.meanColour;
    if (!o.difference.within(Thresholds))
        writeOracleImages(o, name + "_" + what);
}

// Plain OSG with the model below a MatrixTransform of motion.
OracleRender renderMoved(OracleScene s, const osg::Matrixd& motion)
{
    osg::ref_ptr<osg::MatrixTransform> moved = new osg::MatrixTransform(motion);
    s.parent->replaceChild(s.model.get(), moved.get());
    moved->addChild(s.model.get());
    return renderOracleView(s.root.get(), s.view);
}

// The picture of the broken placement is outside the thresholds: the case can fail.
void expectCanFail(const std::string& name, const OracleSceneBuilder& right,
                   const OracleSceneBuilder& wrong, const osg::Matrixd& motion)
{
    OracleOutcome o;
    o.expected = renderMoved(right(), motion);
    o.actual = renderMoved(wrong(), motion);
    o.difference = compareOracleRenders(o.expected, o.actual);
    report("broken", name, o);
    ASSERT_TRUE(o.difference.comparable);
    EXPECT_FALSE(o.difference.within(Thresholds)) << "the case could not fail";
}

TEST(PlacedNodesGLTest, LodChoosesByTheDeformedCentre)
{
    for (const bool paged : {false, true})
    {
        const std::string name = paged ? "PagedLOD" : "LOD";
        const OracleSceneBuilder right = [paged]() { return lodScene(paged, false); };
        expectCanFail(
            name, right, [paged]() { return lodScene(paged, true); }, awayFromEye());
        expectWithin("identity", name, runIdentityOracle(right));
        expectWithin("motion", name, runMotionOracle(right, awayFromEye()));
    }
}

TEST(PlacedNodesGLTest, LodByPixelSizeAtTheDeformedCentre)
{
    // The LOD's bound: the spheres' box (radius 2 each) halved by the transform above it.
    const float radius = 0.5f * sphereOf(osg::Vec4(), 2.0f)->getBound().radius();
    const float undeformed = pixelSizeSeen(osg::Vec3d(), radius);
    const float moved = pixelSizeSeen(osg::Vec3d(0.0, 3.0, 0.0) * awayFromEye(), radius);
    ASSERT_GT(undeformed, moved * 1.2f);
    const float switchAt = std::sqrt(undeformed * moved);
    const OracleSceneBuilder right = [switchAt]()
    { return lodScene(false, false, switchAt, true); };
    expectCanFail(
        "PixelLOD", right, [switchAt]() { return lodScene(false, true, switchAt, true); },
        awayFromEye());
    expectWithin("identity", "PixelLOD", runIdentityOracle(right));
    expectWithin("motion", "PixelLOD", runMotionOracle(right, awayFromEye()));
}

TEST(PlacedNodesGLTest, BillboardsFaceTheEyeWhereTheyAreDeformed)
{
    for (const osg::Billboard::Mode mode :
         {osg::Billboard::POINT_ROT_EYE, osg::Billboard::AXIAL_ROT})
    {
        const std::string name =
            mode == osg::Billboard::AXIAL_ROT ? "AxialBillboard" : "PointBillboard";
        const OracleSceneBuilder build = [mode]() { return billboardScene(mode); };
        expectWithin("identity", name, runIdentityOracle(build));
        expectWithin("motion", name, runMotionOracle(build, turnedAround()));
    }
}

TEST(PlacedNodesGLTest, AutoTransformAtItsDeformedPosition)
{
    expectWithin("identity", "AutoTransform", runIdentityOracle(autoTransformScene));
    expectWithin("motion", "AutoTransform", runMotionOracle(autoTransformScene, awayFromEye()));
}

TEST(PlacedNodesGLTest, TransparentBinSortedByDeformedDepth)
{
    const OracleSceneBuilder right = []() { return transparentScene(false); };
    expectCanFail(
        "Transparent", right, []() { return transparentScene(true); }, turnedAround());
    expectWithin("identity", "Transparent", runIdentityOracle(right));
    expectWithin("motion", "Transparent", runMotionOracle(right, turnedAround()));
}

// The content below two motions: plain OSG with two MatrixTransforms (expected) against two
// barely non-linear grids of the same motions, one nested in the other (actual): what is placed
// is placed through the nested path's inner stage.
OracleOutcome runNestedMotionOracle(const OracleSceneBuilder& build, const osg::Matrixd& inner,
                                    const osg::Matrixd& outer)
{
    const auto wrap = [&](bool plain)
    {
        OracleScene s = build();
        osg::Group* model = s.model->asGroup();
        osg::ref_ptr<osg::Node> content = model->getChild(0);
        osg::ComputeBoundsVisitor cbv;
        content->accept(cbv);
        osg::ref_ptr<osg::Group> t;
        if (plain)
            t = new osg::MatrixTransform(inner);
        else
            t = makeBarelyNonLinearMotion(cbv.getBoundingBox(), inner);
        model->replaceChild(content.get(), t.get());
        t->addChild(content.get());
        return s;
    };
    OracleOutcome o;
    o.expected = renderMoved(wrap(true), outer);
    OracleScene deformed = wrap(false);
    insertDeformation(deformed, makeBarelyNonLinearMotion(modelBox(deformed), outer).get());
    const unsigned int before = osgTrilinear::getDeformationStatistics().uploads;
    o.actual = renderOracleView(deformed.root.get(), deformed.view);
    o.gpuPathTaken = osgTrilinear::getDeformationStatistics().uploads > before;
    o.difference = compareOracleRenders(o.expected, o.actual);
    return o;
}

TEST(PlacedNodesGLTest, NestedDeformationsPlaceThroughTheInnerStage)
{
    // The inner motion carries the LOD's centre 20.8 of its units from the eye (the outer alone:
    // 18): the near child up to 19.5.
    const osg::Matrixd inner = osg::Matrixd::rotate(osg::DegreesToRadians(60.0), osg::Y_AXIS) *
                               osg::Matrixd::translate(0.0, 1.5, 0.0);
    expectWithin("nested", "LOD",
                 runNestedMotionOracle([]() { return lodScene(false, false, 19.5f); }, inner,
                                       awayFromEye()));
    expectWithin("nested", "PointBillboard",
                 runNestedMotionOracle([]()
                                       { return billboardScene(osg::Billboard::POINT_ROT_EYE); },
                                       inner, turnedAround()));
    // Turned around twice: the undeformed order is the right one, the outer motion's alone not.
    const osg::Matrixd turn =
        osg::Matrixd::rotate(osg::PI, osg::Z_AXIS) * osg::Matrixd::translate(0.0, 0.5, 0.0);
    expectWithin(
        "nested", "Transparent",
        runNestedMotionOracle([]() { return transparentScene(false); }, turn, turnedAround()));
}

} // namespace

namespace
{

// Records the cull visitor's view points where it is culled.
struct ViewPointProbe : public osg::NodeCallback
{
    osg::Vec3 viewPointLocal, reference, eyeLocal;
    bool culled = false;

    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        if (osgUtil::CullVisitor* cv = nv->asCullVisitor())
        {
            viewPointLocal = cv->getViewPointLocal();
            reference = cv->getReferenceViewPoint();
            eyeLocal = cv->getEyeLocal();
            culled = true;
        }
        traverse(node, nv);
    }
};

} // namespace

// Issue 31, point 2: below a non-linear deformation the cull sees the view point it would see
// beside it (the undeformed eye, for OSG's LOD and paging distances of nodes the placement does
// not handle), with the local origin pushed as model-view matrix: its eye is the domain's centre
// and the reference view point is the view point through the translation to that centre (what
// osg::Transform::ABSOLUTE_RF_INHERIT_VIEWPOINT gives).
TEST(PlacedNodesGLTest, TheViewPointBelowADeformationIsTheOneBesideIt)
{
    osgTrilinear::RenderOptions options;
    options.width = options.height = 32;
    options.captureColor = false;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    ASSERT_TRUE(viewer->valid());
    const osg::BoundingBoxd box(1.0, -0.5, 0.25, 2.0, 0.5, 1.25);
    osg::ref_ptr<osgTrilinear::TrilinearTransform> deformed = bentCuboid(box, 0.5);
    ASSERT_FALSE(deformed->isLinear());
    osg::ref_ptr<osg::Group> below = new osg::Group;
    osg::ref_ptr<ViewPointProbe> probeBelow = new ViewPointProbe;
    below->setCullCallback(probeBelow.get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::Geometry);
    below->addChild(geode.get());
    deformed->addChild(below.get());
    osg::ref_ptr<osg::Group> beside = new osg::Group;
    osg::ref_ptr<ViewPointProbe> probeBeside = new ViewPointProbe;
    beside->setCullCallback(probeBeside.get());
    beside->addChild(geode.get());
    osg::ref_ptr<osg::MatrixTransform> carrier = new osg::MatrixTransform(turnedAround());
    carrier->addChild(deformed.get());
    carrier->addChild(beside.get());
    // (Culled whatever their bounds: the probes are asked, not the pixels.)
    carrier->setCullingActive(false);
    deformed->setCullingActive(false);
    below->setCullingActive(false);
    beside->setCullingActive(false);
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(carrier.get());
    viewer->setSceneData(root.get());
    viewer->setViewMatrix(
        osg::Matrixd::lookAt(osg::Vec3d(0.5, -6.0, 2.0), osg::Vec3d(0, 0, 0), osg::Vec3d(0, 0, 1)));
    viewer->renderFrame();
    ASSERT_TRUE(probeBelow->culled);
    ASSERT_TRUE(probeBeside->culled);
    // The eye in the carrier's frame, from the view and carrier matrices.
    const osg::Vec3d eyeWorld(0.5, -6.0, 2.0);
    const osg::Vec3d expected = eyeWorld * osg::Matrixd::inverse(turnedAround());
    const osg::Vec3d origin = box.center();
    const float tolerance = 1e-4f;
    for (int i = 0; i < 3; ++i)
    {
        EXPECT_NEAR(probeBeside->viewPointLocal[i], expected[i], tolerance) << i;
        EXPECT_NEAR(probeBelow->viewPointLocal[i], expected[i], tolerance) << i;
        EXPECT_NEAR(probeBelow->reference[i], expected[i] - origin[i], tolerance) << i;
        EXPECT_NEAR(probeBelow->eyeLocal[i], origin[i], tolerance) << i;
    }
}
