// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The nodekit's own drawables in an application's plain osgViewer::Viewer that renders one scene,
// frees and makes geometry (issue 34, point 5; docs/PLATFORM.md). OSG 3.6's
// VertexArrayState skips setting an array whose address and modified count equal those of the
// array it set last, so a new array made where a freed one was is drawn through the freed one's
// pointers and buffer object. HeadlessViewer forgets the state's arrays at each frame; a plain
// viewer does not, and the nodekit's new drawables must not rely on it: the CPU path's copies,
// made during the cull, set every array at their first draw in a context.
//
// The process's operator new hands out the block freed last of the same size first (glibc's
// small-block caches do that too; AddressSanitizer's quarantine would never reuse a block soon),
// so that a new copy's arrays take the addresses of a freed one's, in Release and ASan builds.

#include <osgTrilinear/Capabilities>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/headless/HeadlessContext>

#include "support/ImageCompare.h"
#include "support/TestScenes.h"

#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osgViewer/Viewer>

#include <gtest/gtest.h>

#include <cstdlib>
#include <mutex>
#include <new>
#include <vector>

namespace
{

// Size classes of 16 bytes up to 4 KiB, each a list of freed blocks, last freed first; a block
// carries its class in a header (0: larger, given back to malloc).
constexpr std::size_t Header = 16;
constexpr std::size_t Classes = 257;
struct FreeBlock
{
    FreeBlock* next;
};
FreeBlock* g_free[Classes];
std::mutex g_freeMutex;

void* allocate(std::size_t size) noexcept
{
    const std::size_t c = size == 0 ? 1 : (size + 15) / 16;
    if (c < Classes)
    {
        const std::lock_guard<std::mutex> lock(g_freeMutex);
        if (FreeBlock* b = g_free[c])
        {
            g_free[c] = b->next;
            return b;
        }
    }
    char* p = static_cast<char*>(std::malloc(Header + (c < Classes ? c * 16 : size)));
    if (!p)
        return nullptr;
    *reinterpret_cast<std::size_t*>(p) = c < Classes ? c : 0;
    return p + Header;
}

void release(void* q) noexcept
{
    if (!q)
        return;
    char* p = static_cast<char*>(q) - Header;
    const std::size_t c = *reinterpret_cast<std::size_t*>(p);
    if (c == 0)
    {
        std::free(p);
        return;
    }
    const std::lock_guard<std::mutex> lock(g_freeMutex);
    FreeBlock* b = static_cast<FreeBlock*>(q);
    b->next = g_free[c];
    g_free[c] = b;
}

void* allocateOrThrow(std::size_t size)
{
    if (void* p = allocate(size))
        return p;
    throw std::bad_alloc();
}

} // namespace

void* operator new(std::size_t size)
{
    return allocateOrThrow(size);
}
void* operator new[](std::size_t size)
{
    return allocateOrThrow(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept
{
    return allocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept
{
    return allocate(size);
}
void operator delete(void* p) noexcept
{
    release(p);
}
void operator delete[](void* p) noexcept
{
    release(p);
}
void operator delete(void* p, std::size_t) noexcept
{
    release(p);
}
void operator delete[](void* p, std::size_t) noexcept
{
    release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept
{
    release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept
{
    release(p);
}

using namespace osgTrilinear;

namespace
{

const int Width = 96, Height = 72;

/** Reads the colour buffer back after the camera's draw. */
class Capture : public osg::Camera::DrawCallback
{
public:
    void operator()(osg::RenderInfo& renderInfo) const override
    {
        const osg::Viewport* vp = renderInfo.getCurrentCamera()->getViewport();
        image = new osg::Image;
        image->readPixels(int(vp->x()), int(vp->y()), int(vp->width()), int(vp->height()), GL_RGBA,
                          GL_UNSIGNED_BYTE);
    }
    mutable osg::ref_ptr<osg::Image> image;
};

/** A plain osgViewer::Viewer on a headless context: nothing of HeadlessViewer's. */
struct PlainViewer
{
    osg::ref_ptr<osgViewer::Viewer> viewer = new osgViewer::Viewer;
    osg::ref_ptr<Capture> capture = new Capture;

    bool open()
    {
        osg::ref_ptr<HeadlessContext> gc =
            new HeadlessContext(HeadlessContext::createTraits(Width, Height).get());
        if (!gc->valid())
            return false;
        viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
        osg::Camera* camera = viewer->getCamera();
        camera->setGraphicsContext(gc.get());
        camera->setViewport(new osg::Viewport(0, 0, Width, Height));
        camera->setDrawBuffer(gc->getDefaultBuffer());
        camera->setReadBuffer(gc->getDefaultBuffer());
        camera->setClearColor(osg::Vec4(0.1f, 0.1f, 0.2f, 1.0f));
        camera->setProjectionMatrixAsPerspective(30.0, double(Width) / Height, 1.0, 20.0);
        camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
        camera->setViewMatrix(osg::Matrixd::lookAt(
            osg::Vec3d(0.5, -6.0, 2.0), osg::Vec3d(0.0, 0.0, 0.0), osg::Vec3d(0.0, 0.0, 1.0)));
        camera->setFinalDrawCallback(capture.get());
        viewer->realize();
        return viewer->isRealized();
    }

    osg::ref_ptr<osg::Image> frames(int count)
    {
        for (int n = 0; n < count; ++n)
            viewer->frame();
        return capture->image;
    }
};

/** Shapes grid's lattice by bend. */
void bendGrid(DeformationGrid& grid, double bend)
{
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
        {
            grid.setControlPoint(0, j, k, osg::Vec3d(-1.0, 2.0 * j - 1.0, 2.0 * k - 1.0 + bend));
            grid.setControlPoint(1, j, k, osg::Vec3d(0.0, 2.0 * j - 1.0, 2.0 * k - 1.0));
            grid.setControlPoint(2, j, k,
                                 osg::Vec3d(1.0 + 0.5 * bend, 2.0 * j - 1.0, 2.0 * k - 1.0 + bend));
        }
}

/** A grid bent by bend over content. */
osg::ref_ptr<osg::Group> bentScene(double bend, osg::Node* content)
{
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setDomain(osg::BoundingBoxd(-1.0, -1.0, -1.0, 1.0, 1.0, 1.0));
    grid->setResolution(2, 1, 1);
    bendGrid(*grid, bend);
    osg::ref_ptr<osg::Group> root = new osg::Group;
    grid->addChild(content);
    root->addChild(grid.get());
    return root;
}

osg::ref_ptr<osg::Node> sphere()
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(testsupport::makeLatLongSphere(0.8f, 24, 12).get());
    return geode;
}

/** Two bent grids side by side, each over a sphere of its own; the right one's content draws
 *  in an earlier render bin, so that the draw order is not the cull order. */
osg::ref_ptr<osg::Group> twoGrids(double bend, std::vector<DeformationGrid*>& grids)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    grids.clear();
    for (int side = 0; side < 2; ++side)
    {
        osg::ref_ptr<osg::Node> content = sphere();
        if (side == 1)
            content->getOrCreateStateSet()->setRenderBinDetails(-1, "RenderBin");
        osg::ref_ptr<osg::Group> grid = bentScene(bend, content.get());
        grids.push_back(static_cast<DeformationGrid*>(grid->getChild(0)));
        osg::ref_ptr<osg::MatrixTransform> place =
            new osg::MatrixTransform(osg::Matrixd::translate(side ? 1.1 : -1.1, 0.0, 0.0));
        place->addChild(grid.get());
        root->addChild(place.get());
    }
    return root;
}

/** The picture after frames that each bend both grids anew (first, then bend, ...: the last is
 *  bend), in one plain viewer, and the picture of the last shape in a new viewer of its own. */
void renderReshapedEveryFrame(double first, double bend, osg::ref_ptr<osg::Image>& after,
                              osg::ref_ptr<osg::Image>& alone)
{
    std::vector<DeformationGrid*> grids;
    {
        PlainViewer viewer;
        ASSERT_TRUE(viewer.open());
        viewer.viewer->setSceneData(twoGrids(first, grids).get());
        for (int n = 0; n < 6; ++n)
        {
            for (DeformationGrid* grid : grids) // (between frames: the update's place)
                bendGrid(*grid, n % 2 ? bend : first);
            after = viewer.frames(1);
        }
    }
    PlainViewer viewer;
    ASSERT_TRUE(viewer.open());
    viewer.viewer->setSceneData(twoGrids(bend, grids).get());
    alone = viewer.frames(2);
}

} // namespace

// The copies made again at every frame (each edit of a grid bakes its children again): the first
// grid's old copy is freed in the cull, after its new one is made, and the second grid's new
// copy takes its blocks; drawn first (an earlier render bin), it meets the freed copy's arrays
// as the last the state set (seed 341 of the differential test, in a plain viewer).
TEST(PlainViewerGLTest, CpuCopiesBakedAgainEveryFrameDrawTheirOwnArrays)
{
    setCpuDeformationForced(true);
    osg::ref_ptr<osg::Image> after, alone, other, otherAlone;
    renderReshapedEveryFrame(0.3, 0.6, after, alone);
    renderReshapedEveryFrame(0.6, 0.3, other, otherAlone);
    setCpuDeformationForced(false);
    ASSERT_TRUE(after && alone && otherAlone);
    EXPECT_TRUE(testsupport::imagesMatch(*alone, *after, 1, 0.0, "plain_viewer_cpu_every_frame"));
    EXPECT_GT(testsupport::compareImages(*otherAlone, *alone, 8).pixelsOverThreshold, 100u);
}
