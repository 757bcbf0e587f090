// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The attached geometry's deformed vertex positions, read back from the GPU (one point per vertex
// into a float render target, as in PositionReadbackGLTest), against an exact CPU evaluation of
// the grid that the issue defines from the anchors of the host's current vertices.
#include "AttachmentTestUtil.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Grid>

#include <support/VertexReadback.h>

#include <osg/Camera>
#include <osg/Geode>

#include <cstdio>
#include <random>

using namespace osgTrilinear;
using namespace attachtest;

namespace
{

const int Size = 32; // Size x Size points

osg::Vec3d at(const osg::Geometry& g, unsigned int i)
{
    return osg::Vec3d((*static_cast<const osg::Vec3Array*>(g.getVertexArray()))[i]);
}

// Size * Size random points in (and a little beyond) the attachment's domain below parent,
// drawn by the read-back program.
osg::ref_ptr<osg::Vec3Array> addReadbackPoints(osg::Group* parent)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ux(-0.1, 3.1), uy(-0.25, 0.25), uz(-0.05, 0.35);
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int i = 0; i < Size * Size; ++i)
        v->push_back(osg::Vec3(ux(rng), uy(rng), uz(rng)));
    osg::ref_ptr<osg::Geometry> points = new osg::Geometry;
    points->setVertexArray(v.get());
    points->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(v->size())));
    points->setCullingActive(false);
    points->getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(DeformationNode::PRECISE,
                                         testsupport::ReadbackValue::Position, Size)
            .get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(points.get());
    parent->addChild(geode.get());
    return v;
}

// The largest distance between the read-back positions (into got) and the exact grid's.
double readbackError(const osgTrilinear::math::Grid& grid, const osg::Vec3Array& v,
                     const osg::Image& image, std::vector<osg::Vec3d>& got)
{
    namespace m = osgTrilinear::math;
    const float* data = reinterpret_cast<const float*>(image.data());
    double worst = 0.0;
    for (int i = 0; i < Size * Size; ++i)
    {
        const osg::Vec3d q(v[i]);
        const m::Vec3 e = grid.evaluate(m::Vec3(q.x(), q.y(), q.z()));
        got.emplace_back(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
        worst = std::max(worst, (got.back() - osg::Vec3d(e.x, e.y, e.z)).length());
    }
    return worst;
}

// A grid on anchors of host, thickness and width set: a plain DeformationGrid driven by an
// UpdateAttachment, or an Attachment.
template <class T>
void setUp(T& driver, osg::Geometry* host, const std::vector<osg::ref_ptr<Anchor>>& anchors,
           double thickness, double width)
{
    driver.setHost(host);
    driver.setAnchors(anchors);
    driver.setThickness(thickness);
    driver.setWidth(width);
}

osg::ref_ptr<DeformationGrid> makeAttached(bool plainGrid, osg::Geometry* host,
                                           const std::vector<osg::ref_ptr<Anchor>>& anchors,
                                           double thickness, double width)
{
    if (!plainGrid)
    {
        osg::ref_ptr<Attachment> attachment = new Attachment;
        setUp(*attachment, host, anchors, thickness, width);
        return attachment;
    }
    osg::ref_ptr<UpdateAttachment> driver = new UpdateAttachment;
    setUp(*driver, host, anchors, thickness, width);
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setUpdateCallback(driver.get());
    return grid;
}

// The waving plane, animated; a strip of 6 anchors along y = 1 drives the grid: an Attachment's,
// or a plain DeformationGrid's through an UpdateAttachment (whose late-host check is a cull
// callback of the grid). The largest read-back error over 3 frames; moved: how far the attached
// content moved.
double readbackWorst(bool plainGrid, double& moved)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Geometry> host = makePlane();
    osg::ref_ptr<WaveCallback> wave = new WaveCallback;
    host->setUpdateCallback(wave.get());
    osg::ref_ptr<osg::Geode> hostGeode = new osg::Geode;
    hostGeode->addDrawable(host.get());
    root->addChild(hostGeode.get());
    std::vector<osg::ref_ptr<Anchor>> anchors;
    const int n = 16;
    for (int q = 0; q < 6; ++q)
    {
        const unsigned int a = 4 * (n + 1) + 1 + 3 * q;
        anchors.push_back(
            new Anchor(a, a + 1, a + n + 2, osg::Vec3d(0.6, 0.3, 0.1), osg::Vec3d(0.1, 0.8, 0.1)));
    }
    osg::ref_ptr<DeformationGrid> attachment =
        makeAttached(plainGrid, host.get(), anchors, 0.3, 0.4);
    const osg::BoundingBoxd domain(0.0, -0.2, 0.0, 3.0, 0.2, 0.3);
    attachment->setDomain(domain);

    // Points in (and a little beyond) the domain.
    const osg::ref_ptr<osg::Vec3Array> v = addReadbackPoints(attachment.get());
    // The host outside the read-back camera (drawn by the main camera only).

    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Camera> camera = testsupport::makeReadbackCamera(image, Size);
    camera->addChild(attachment.get());
    root->addChild(camera.get());

    RenderOptions o;
    o.width = 16;
    o.height = 16;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    if (!viewer->valid())
        return 1e30;
    viewer->setSceneData(root.get());

    double worst = 0.0;
    moved = 0.0;
    std::vector<osg::Vec3d> first;
    for (int frame = 0; frame < 3; ++frame)
    {
        wave->time = 0.8 * frame;
        viewer->renderFrame();
        // The exact reference: the control points from this frame's vertices.
        namespace m = osgTrilinear::math;
        m::Grid grid;
        EXPECT_TRUE(m::Grid::create(m::IVec3(5, 1, 1),
                                    m::Box(m::Vec3(domain.xMin(), domain.yMin(), domain.zMin()),
                                           m::Vec3(domain.xMax(), domain.yMax(), domain.zMax())),
                                    grid)
                        .ok());
        for (int q = 0; q < 6; ++q)
        {
            const Anchor& a = *anchors[q];
            const AnchorFrame f =
                referenceFrame(at(*host, a.getVertex(0)), at(*host, a.getVertex(1)),
                               at(*host, a.getVertex(2)), a.getPosition(), a.getTangentPoint());
            for (int k = 0; k <= 1; ++k)
                for (int j = 0; j <= 1; ++j)
                {
                    const osg::Vec3d p =
                        f.origin + f.bitangent * ((j - 0.5) * 0.4) + f.normal * (k * 0.3);
                    EXPECT_TRUE(grid.setPoint(q, j, k, m::Vec3(p.x(), p.y(), p.z())).ok());
                }
        }
        std::vector<osg::Vec3d> got;
        worst = std::max(worst, readbackError(grid, *v, *image, got));
        if (frame == 0)
            first = got;
        else
            for (int i = 0; i < Size * Size; ++i)
                moved = std::max(moved, (got[i] - first[i]).length());
    }
    std::printf("%s read-back: max position error %.3g over 3 frames (attached content "
                "moved up to %.3g)\n",
                plainGrid ? "driven grid" : "attachment", worst, moved);
    return worst;
}

} // namespace

TEST(AttachmentGLTest, DeformedPositionsMatchTheExactEvaluationFromTheAnchors)
{
    for (bool plainGrid : {false, true})
    {
        double moved = 0.0;
        EXPECT_LE(readbackWorst(plainGrid, moved), 5e-6) << plainGrid;
        EXPECT_GT(moved, 0.05) << plainGrid; // the host moves, the attachment with it
    }
}

namespace
{

// The waving plane and a strip on it, the attachment placed after (or before) the host: an
// Attachment, or a plain DeformationGrid driven by an UpdateAttachment.
struct OrderScene
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Geometry> host = makePlane();
    osg::ref_ptr<WaveCallback> wave = new WaveCallback;

    OrderScene(bool attachmentFirst, bool plainGrid)
    {
        host->setUpdateCallback(wave.get());
        osg::ref_ptr<osg::Geode> hostGeode = new osg::Geode;
        hostGeode->addDrawable(host.get());
        std::vector<osg::ref_ptr<Anchor>> anchors;
        for (unsigned int q = 0; q < 4; ++q)
        {
            const unsigned int a = 4 * 17 + 1 + 3 * q;
            anchors.push_back(
                new Anchor(a, a + 1, a + 18, osg::Vec3d(0.6, 0.3, 0.1), osg::Vec3d(0.1, 0.8, 0.1)));
        }
        osg::ref_ptr<DeformationGrid> grid = makeAttached(plainGrid, host.get(), anchors, 1.0, 1.0);
        grid->setName("strip");
        osg::ref_ptr<osg::Geode> content = new osg::Geode;
        content->addDrawable(makePlane(4, 2).get());
        grid->addChild(content.get());
        osg::Node* first = grid.get();
        osg::Node* second = hostGeode.get();
        if (!attachmentFirst)
            std::swap(first, second);
        root->addChild(first);
        root->addChild(second);
    }
};

unsigned int lateWarnings(bool attachmentFirst, bool plainGrid)
{
    OrderScene scene(attachmentFirst, plainGrid);
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    o.captureColor = false;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    viewer->setSceneData(scene.root.get());
    NotifyCapture capture;
    for (int frame = 0; frame < 4; ++frame)
    {
        scene.wave->time = 0.5 * frame;
        viewer->renderFrame();
    }
    unsigned int count = 0;
    for (std::size_t at = capture.text.find("a frame late"); at != std::string::npos;
         at = capture.text.find("a frame late", at + 1))
        ++count;
    return count;
}

} // namespace

TEST(AttachmentGLTest, AnAttachmentBeforeItsHostWarnsOnceThatItFollowsAFrameLate)
{
    EXPECT_EQ(lateWarnings(false, false), 0u);
    EXPECT_EQ(lateWarnings(true, false), 1u);
}

TEST(AttachmentGLTest, APlainGridDrivenBeforeItsHostWarnsOnceThatItFollowsAFrameLate)
{
    // The driver's LateHostCheck (a cull callback it adds at its first update) gives the warning.
    EXPECT_EQ(lateWarnings(false, true), 0u);
    EXPECT_EQ(lateWarnings(true, true), 1u);
}
