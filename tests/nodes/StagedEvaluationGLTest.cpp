// SPDX-License-Identifier: MIT
// GL tests of the staged evaluation (the outermost non-linear deformation's own grid shared by
// every path below it, a per-path inner stage for nested ones): GPU read-back against the exact
// nested evaluation for depths 1-4, the cost of animating the shared grid and inner nodes, and
// the single-push cull step of every deformation class.
#include "StagedTestUtil.h"

using namespace stagedtest;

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
        // No host: its grid is set directly, through the DeformationGrid interface (no refresh
        // overwrites the edits without a host).
        osg::ref_ptr<Attachment> attachment = new Attachment;
        DeformationGrid& asGrid = *attachment;
        asGrid.setResolution(2, 1, 1);
        asGrid.setDomain(UnitBox);
        asGrid.setControlPoint(1, 1, 1, osg::Vec3d(0.2, 1.3, 0.8));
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
