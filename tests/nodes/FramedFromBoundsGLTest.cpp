// SPDX-License-Identifier: MIT
// Everything OpenSceneGraph frames from bounds, with deformed content that leaves its undeformed
// box far behind (issue 30, point 2): near/far of the main, slave and render-to-texture cameras
// in both modes, small-feature culling, osg::ComputeBoundsVisitor, osg::OcclusionQueryNode,
// osg::ClipNode, osgSim::OverlayNode and Impostor, a reflection drawn by an RTT camera and the
// osgFX effects. Each case is drawn with the deformation on the GPU and, as the oracle, with its
// CPU bake by plain OSG through the same nodes and cameras.
#include <support/DropInOracle.h>
#include <support/FarDeformations.h>
#include <support/TestScenes.h>

#include <osgTrilinear/Bake>
#include <osgTrilinear/Statistics>

#include <osg/ClipNode>
#include <osg/ComputeBoundsVisitor>
#include <osg/FrontFace>
#include <osg/Geode>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/OcclusionQueryNode>
#include <osg/Texture2D>
#include <osgFX/AnisotropicLighting>
#include <osgFX/BumpMapping>
#include <osgFX/Cartoon>
#include <osgFX/Outline>
#include <osgFX/Scribe>
#include <osgFX/SpecularHighlights>
#include <osgSim/Impostor>
#include <osgSim/OverlayNode>

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

using namespace testsupport;
namespace m = osgTrilinear::math;

namespace
{

// The deformed content: the bar bent upwards by 120 degrees (it rises 7 above its box).
osg::ref_ptr<osgTrilinear::DeformationGrid> bentBar()
{
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid =
        sampledGrid(m::IVec3(32, 2, 1), bendUp(osg::DegreesToRadians(120.0)));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(makeBar().get());
    osg::ref_ptr<osg::Material> mat = new osg::Material;
    mat->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.9f, 0.5f, 0.2f, 1.0f));
    geode->getOrCreateStateSet()->setAttributeAndModes(mat.get());
    grid->addChild(geode.get());
    return grid;
}

// A scene around the content (the deformation, or its bake).
using SceneAround = std::function<osg::ref_ptr<osg::Node>(osg::Node* content)>;

struct Compared
{
    OracleOutcome outcome;
    osg::BoundingBox bakedBox; ///< the bake's box (ComputeBoundsVisitor)
};

Compared compareWithBake(
    const SceneAround& around, const OracleView& view,
    const std::function<osg::ref_ptr<osgTrilinear::DeformationGrid>()>& content = bentBar)
{
    Compared c;
    osg::ref_ptr<osgTrilinear::DeformationGrid> forBake = content();
    osg::ref_ptr<osg::Node> baked = osgTrilinear::bakeDeformations(*forBake);
    osg::ComputeBoundsVisitor cbv;
    baked->accept(cbv);
    c.bakedBox = cbv.getBoundingBox();
    c.outcome.expected = renderOracleView(around(baked.get()).get(), view);
    const unsigned int uploads = osgTrilinear::getDeformationStatistics().uploads;
    c.outcome.actual = renderOracleView(around(content().get()).get(), view);
    c.outcome.gpuPathTaken = osgTrilinear::getDeformationStatistics().uploads > uploads;
    c.outcome.difference = compareOracleRenders(c.outcome.expected, c.outcome.actual);
    return c;
}

// Fixed near/far: the cases that test the camera's own fitting switch it on.
OracleView viewFrom(const osg::Vec3d& eye, const osg::Vec3d& center = osg::Vec3d(-1.0, 0.0, 3.5))
{
    OracleView v;
    v.width = 160;
    v.height = 160;
    v.eye = eye;
    v.center = center;
    v.zNear = 1.0;
    v.zFar = 100.0;
    return v;
}

// gpu: whether the deformation must be drawn on the GPU path (ARB vertex programs take the
// CPU path).
void expectMatches(const std::string& name, const Compared& c,
                   const OracleThresholds& t = OracleThresholds(), bool gpu = true)
{
    EXPECT_EQ(c.outcome.gpuPathTaken, gpu) << name;
    const OracleDifference& d = c.outcome.difference;
    std::printf("[ framed ] %-40s silhouette %.4f  mean colour %.4f  (covered %u/%u)\n",
                name.c_str(), d.silhouette, d.meanColour, d.coveredExpected, d.coveredActual);
    EXPECT_TRUE(d.within(t)) << name << ": silhouette " << d.silhouette << ", mean colour "
                             << d.meanColour;
    // The case shows the content (a blank pair would match trivially).
    EXPECT_GT(d.coveredExpected, 200u) << name;
    if (!d.within(t))
        writeOracleImages(c.outcome, "framed_" + name);
}

osg::ref_ptr<osg::Group> group(osg::Node* child)
{
    osg::ref_ptr<osg::Group> g = new osg::Group;
    g->addChild(child);
    return g;
}

// The bent bar seen from above: the part that rises lies far in front of the undeformed box,
// where near planes fitted to the undeformed bounds would cut it.
const osg::Vec3d Above(0.5, -3.0, 24.0);

} // namespace

TEST(FramedFromBoundsGLTest, MainCameraNearFarFromBoundingVolumes)
{
    OracleView v = viewFrom(Above);
    v.computeNearFar = true;
    expectMatches("near/far bounding volumes", compareWithBake(group, v));
}

TEST(FramedFromBoundsGLTest, MainCameraNearFarFromPrimitives)
{
    OracleView v = viewFrom(Above);
    v.computeNearFar = true;
    v.setup = [](osgTrilinear::HeadlessViewer& viewer)
    {
        viewer.getCamera()->setComputeNearFarMode(
            osg::CullSettings::COMPUTE_NEAR_FAR_USING_PRIMITIVES);
    };
    expectMatches("near/far primitives", compareWithBake(group, v));
}

TEST(FramedFromBoundsGLTest, SlaveCameraNearFar)
{
    OracleView v = viewFrom(Above);
    v.computeNearFar = true;
    // The slave looks from 1.5 further right; its picture is captured.
    v.setup = [](osgTrilinear::HeadlessViewer& viewer)
    { viewer.addSlaveCamera(osg::Matrixd::translate(-1.5, 0.0, 0.0)); };
    expectMatches("slave camera near/far", compareWithBake(group, v));
}

TEST(FramedFromBoundsGLTest, SmallFeatureCulling)
{
    // The bar at a hundredth of its size below the deformation, which brings it back to full
    // size: against its undeformed bound (a few pixels) small-feature culling would drop it.
    const auto tiny = []()
    {
        const double s = 0.01;
        const m::Function bend = bendUp(osg::DegreesToRadians(120.0));
        m::Grid grid;
        const osg::BoundingBox small(BarBox._min * s, BarBox._max * s);
        m::Grid::sample(
            m::IVec3(32, 2, 1), domainOf(small), [&](const m::Vec3& p) { return bend(p / s); },
            grid);
        osg::ref_ptr<osgTrilinear::DeformationGrid> node = new osgTrilinear::DeformationGrid;
        node->setGrid(grid);
        osg::ref_ptr<osg::MatrixTransform> shrink =
            new osg::MatrixTransform(osg::Matrixd::scale(s, s, s));
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(makeBar().get());
        shrink->addChild(geode.get());
        // (Normals scaled by the matrix are made unit again, as a loader scaling a model would.)
        shrink->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
        node->addChild(shrink.get());
        return node;
    };
    OracleView v = viewFrom(Above);
    v.setup = [](osgTrilinear::HeadlessViewer& viewer)
    {
        osg::Camera* camera = viewer.getCamera();
        camera->setCullingMode(camera->getCullingMode() | osg::CullSettings::SMALL_FEATURE_CULLING);
        camera->setSmallFeatureCullingPixelSize(20.0f);
    };
    expectMatches("small-feature culling", compareWithBake(group, v, tiny));
}

TEST(FramedFromBoundsGLTest, ComputeBoundsVisitorSeesTheDeformedBox)
{
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = bentBar();
    osg::ref_ptr<osg::Node> baked = osgTrilinear::bakeDeformations(*grid);
    osg::ComputeBoundsVisitor exact;
    baked->accept(exact);
    osg::ref_ptr<osg::Group> root = group(grid.get());
    osg::ComputeBoundsVisitor seen;
    root->accept(seen);
    const osg::BoundingBox& e = exact.getBoundingBox();
    const osg::BoundingBox& b = seen.getBoundingBox();
    ASSERT_TRUE(b.valid());
    for (int a = 0; a < 3; ++a)
    {
        // It holds the deformed content, and not much more (the cells' control points).
        EXPECT_LE(b._min[a], e._min[a] + 1e-4f) << a;
        EXPECT_GE(b._max[a], e._max[a] - 1e-4f) << a;
        EXPECT_LT((b._max[a] - b._min[a]) - (e._max[a] - e._min[a]),
                  0.1f * (e._max[a] - e._min[a]) + 0.1f)
            << a;
    }
    // Through a transform above, and with the traversal mask leaving the content out.
    osg::ref_ptr<osg::MatrixTransform> moved =
        new osg::MatrixTransform(osg::Matrixd::translate(0.0, 0.0, 10.0));
    moved->addChild(grid.get());
    osg::ComputeBoundsVisitor throughTransform;
    moved->accept(throughTransform);
    EXPECT_NEAR(throughTransform.getBoundingBox().zMax(), b.zMax() + 10.0f, 1e-3f);
    grid->getChild(0)->setNodeMask(0x2);
    osg::ComputeBoundsVisitor masked;
    masked.setTraversalMask(0x1);
    root->accept(masked);
    EXPECT_FALSE(masked.getBoundingBox().valid());
}

TEST(FramedFromBoundsGLTest, OcclusionQueryNodeAboveAndBelow)
{
    // The query's box is drawn from the node's bound: above the deformation the deformed one.
    OracleView v = viewFrom(Above);
    v.frames = 6; // queries answer after the first frames
    const SceneAround above = [](osg::Node* content)
    {
        osg::ref_ptr<osg::OcclusionQueryNode> q = new osg::OcclusionQueryNode;
        q->setQueriesEnabled(true);
        q->setVisibilityThreshold(1);
        q->addChild(content);
        return group(q.get());
    };
    expectMatches("OcclusionQueryNode above", compareWithBake(above, v));
    const auto below = []()
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> grid = bentBar();
        osg::ref_ptr<osg::OcclusionQueryNode> q = new osg::OcclusionQueryNode;
        q->setQueriesEnabled(true);
        q->setVisibilityThreshold(1);
        q->addChild(grid->getChild(0));
        grid->replaceChild(grid->getChild(0), q.get());
        return grid;
    };
    expectMatches("OcclusionQueryNode below", compareWithBake(group, v, below));
}

TEST(FramedFromBoundsGLTest, ClipNodeAbove)
{
    // A plane that cuts the arc where it rises above its undeformed box.
    const SceneAround clipped = [](osg::Node* content)
    {
        osg::ref_ptr<osg::ClipNode> clip = new osg::ClipNode;
        clip->addClipPlane(new osg::ClipPlane(0, 0.3, 0.0, -1.0, 5.0));
        clip->addChild(content);
        return group(clip.get());
    };
    OracleView v = viewFrom(osg::Vec3d(3.0, -18.0, 6.0));
    expectMatches("ClipNode above", compareWithBake(clipped, v));
}

TEST(FramedFromBoundsGLTest, RenderToTextureCameraAndReflection)
{
    // A pre-render camera draws the content into a texture (its own near/far fitted to it),
    // and a quad shows it; the second camera looks at the content mirrored in the plane z = 0
    // (a reflection, the winding reversed).
    for (const bool mirrored : {false, true})
    {
        const SceneAround rtt = [mirrored](osg::Node* content)
        {
            osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
            texture->setTextureSize(256, 256);
            texture->setInternalFormat(GL_RGBA);
            texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
            texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
            osg::ref_ptr<osg::Camera> camera = new osg::Camera;
            camera->setRenderOrder(osg::Camera::PRE_RENDER);
            camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
            camera->attach(osg::Camera::COLOR_BUFFER, texture.get());
            camera->setViewport(0, 0, 256, 256);
            camera->setClearColor(osg::Vec4(0.1f, 0.1f, 0.1f, 1.0f));
            camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
            camera->setProjectionMatrixAsPerspective(40.0, 1.0, 1.0, 1000.0);
            camera->setComputeNearFarMode(
                osg::CullSettings::COMPUTE_NEAR_FAR_USING_BOUNDING_VOLUMES);
            const osg::Matrixd view = osg::Matrixd::lookAt(
                osg::Vec3d(1.0, -3.0, mirrored ? -24.0 : 24.0),
                osg::Vec3d(-1.0, 0.0, mirrored ? -3.5 : 3.5), osg::Vec3d(0.0, 1.0, 0.0));
            camera->setViewMatrix(mirrored ? osg::Matrixd::scale(1.0, 1.0, -1.0) * view : view);
            if (mirrored)
                camera->getOrCreateStateSet()->setAttribute(
                    new osg::FrontFace(osg::FrontFace::CLOCKWISE));
            camera->addChild(content);
            osg::ref_ptr<osg::Geode> quad = new osg::Geode;
            quad->addDrawable(osg::createTexturedQuadGeometry(osg::Vec3(-5.0f, -5.0f, 0.0f),
                                                              osg::Vec3(10.0f, 0.0f, 0.0f),
                                                              osg::Vec3(0.0f, 10.0f, 0.0f)));
            quad->getOrCreateStateSet()->setTextureAttributeAndModes(0, texture.get());
            quad->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
            osg::ref_ptr<osg::Group> root = new osg::Group;
            root->addChild(camera.get());
            root->addChild(quad.get());
            return root;
        };
        OracleView v = viewFrom(osg::Vec3d(0.0, 0.0, 14.0), osg::Vec3d(0.0, 0.0, 0.0));
        v.up = osg::Vec3d(0.0, 1.0, 0.0);
        expectMatches(mirrored ? "RTT camera reflection" : "RTT camera near/far",
                      compareWithBake(rtt, v));
    }
}

TEST(FramedFromBoundsGLTest, OverlayNode)
{
    // A red disc over the scene, projected onto the deformed content (the overlay camera is
    // framed from the overlaid subgraph's bound).
    const SceneAround overlaid = [](osg::Node* content)
    {
        osg::ref_ptr<osgSim::OverlayNode> overlay = new osgSim::OverlayNode;
        osg::ref_ptr<osg::Geode> disc = new osg::Geode;
        disc->addDrawable(makeSphere(osg::Vec3(-1.5f, 0.0f, 4.0f), 2.5f).get());
        disc->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        overlay->setOverlaySubgraph(disc.get());
        overlay->setOverlayTextureSizeHint(512);
        overlay->setOverlayBaseHeight(-1.0);
        overlay->addChild(content);
        return group(overlay.get());
    };
    expectMatches("osgSim::OverlayNode", compareWithBake(overlaid, viewFrom(Above)));
}

TEST(FramedFromBoundsGLTest, Impostor)
{
    // The impostor's sprite is rendered from the child's bound.
    const SceneAround impostor = [](osg::Node* content)
    {
        osg::ref_ptr<osgSim::Impostor> i = new osgSim::Impostor;
        i->addChild(content, 0.0f, 1e6f);
        i->setImpostorThreshold(1.0f); // an impostor at every distance
        return group(i.get());
    };
    OracleView v = viewFrom(Above);
    v.frames = 4;
    expectMatches("osgSim::Impostor", compareWithBake(impostor, v), OracleThresholds{0.03, 0.04});
}

namespace
{

using Effect = std::function<osg::ref_ptr<osgFX::Effect>()>;

void expectEffectMatches(const std::string& name, const Effect& effect, bool gpu = true)
{
    const SceneAround around = [effect](osg::Node* content)
    {
        osg::ref_ptr<osgFX::Effect> e = effect();
        e->addChild(content);
        return group(e.get());
    };
    expectMatches(name, compareWithBake(around, viewFrom(osg::Vec3d(3.0, -18.0, 9.0))),
                  OracleThresholds(), gpu);
}

} // namespace

TEST(FramedFromBoundsGLTest, OsgFXEffects)
{
    // (Cartoon's GLSL technique is derived; AnisotropicLighting and BumpMapping draw with ARB
    // vertex programs: the CPU path.)
    expectEffectMatches("osgFX::Cartoon", []() { return new osgFX::Cartoon; });
    expectEffectMatches("osgFX::Scribe", []() { return new osgFX::Scribe; });
    expectEffectMatches("osgFX::Outline", []() { return new osgFX::Outline; });
    expectEffectMatches("osgFX::SpecularHighlights",
                        []() { return new osgFX::SpecularHighlights; });
    expectEffectMatches(
        "osgFX::AnisotropicLighting", []() { return new osgFX::AnisotropicLighting; }, false);
    expectEffectMatches(
        "osgFX::BumpMapping", []() { return new osgFX::BumpMapping; }, false);
}
