// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The soak (issue 24, point 5): a CompositeViewer with two views flying over the paged scene
// (tiles streamed by the DatabasePager, loaded and expired all along), below an animated grid,
// with random edits from a fixed seed (control points, interpolation, evaluation mode, normal
// method, the grid's resolution, the corners of the tiles' cuboids). At every frame the cached
// paths are at most the deformed paths the views entered in this frame and the one before (paths
// unseen for a frame go when the next frame's cull begins: loaded tiles out of range keep none);
// resident memory is flat after the warm-up.
//
// 1,000 frames by default (.ci/run's Release pass; 300 under the sanitizers);
// OSGTRILINEAR_SOAK_FRAMES sets the count (scripts/soak.sh: 10,000). The memory check is made from
// frame 2,000 on (a frame 1,000 mark and the last frame) in a build without sanitizers; shorter
// runs print the figures only.
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/HeadlessContext>

#include "ChurnTestUtil.h"
#include "PagedScene.h"

#include <osg/Viewport>
#include <osgDB/DatabasePager>
#include <osgDB/Registry>
#include <osgViewer/CompositeViewer>

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>

using namespace osgTrilinear;
using namespace pagedtest;
using namespace churntest;

namespace
{

const int Side = 32; // each view's viewport

osg::ref_ptr<osgViewer::View> addView(osgViewer::CompositeViewer& viewer, HeadlessContext* gc,
                                      int slot, osg::Node* scene)
{
    osg::ref_ptr<osgViewer::View> view = new osgViewer::View;
    view->setLightingMode(osg::View::NO_LIGHT);
    osg::Camera* camera = view->getCamera();
    camera->setGraphicsContext(gc);
    camera->setViewport(new osg::Viewport(slot * Side, 0, Side, Side));
    camera->setDrawBuffer(gc->getDefaultBuffer());
    camera->setReadBuffer(gc->getDefaultBuffer());
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    // Every path below a tile in range is entered (the bound below counts those).
    camera->setCullingMode(osg::CullSettings::NO_CULLING);
    camera->setProjectionMatrix(osg::Matrixd::perspective(50.0, 1.0, 0.5, 100.0));
    view->setSceneData(scene);
    viewer.addView(view.get());
    return view;
}

// Where view v's eye is at frame f: back and forth along the tiles, the two views in opposite
// phase (period 400 frames), so that tiles load and expire all along.
double flightX(unsigned int f, int v)
{
    const double t = double((f + unsigned(v) * 200u) % 400u) / 200.0; // 0..2
    return -3.0 + 18.0 * (t < 1.0 ? t : 2.0 - t);
}

// The random edits of a frame (fixed seed) and the animation of the grid.
class Edits
{
public:
    explicit Edits(PagedScene& scene) : _scene(scene), _random(24u) {}

    void apply(unsigned int frame)
    {
        DeformationGrid& grid = *_scene.grid;
        const osg::Vec3i r = grid.getResolution();
        // The animation: the middle layer waves.
        for (int i = 0; i <= r.x(); ++i)
            for (int j = 0; j <= r.y(); ++j)
            {
                osg::Vec3d p = grid.getControlPoint(i, j, r.z() / 2);
                p.z() = 0.5 * std::sin(0.05 * frame + 1.3 * i);
                grid.setControlPoint(i, j, r.z() / 2, p);
            }
        std::uniform_int_distribution<int> pick(0, 99);
        const int what = pick(_random);
        if (what < 40)
        {
            // A control point moved a little.
            const int i = pick(_random) % (r.x() + 1), j = pick(_random) % (r.y() + 1),
                      k = pick(_random) % (r.z() + 1);
            grid.setControlPoint(i, j, k,
                                 grid.getControlPoint(i, j, k) +
                                     osg::Vec3d(0.0, 0.0, 0.01 * (pick(_random) - 50) / 50.0));
        }
        else if (what < 45)
            grid.setInterpolation(DeformationGrid::Interpolation(pick(_random) % 3));
        else if (what < 50)
            grid.setEvaluationMode(DeformationNode::EvaluationMode(pick(_random) % 2));
        else if (what < 53)
            grid.setNormalMethod(DeformationNode::NormalMethod(pick(_random) % 4));
        else if (what < 55)
            grid.setResolution(4 + pick(_random) % 5, 2, 1 + pick(_random) % 2);
        else if (what < 80)
        {
            // A corner of a loaded tile's cuboid.
            const PagedTile& t = _scene.above[std::size_t(pick(_random)) % _scene.above.size()];
            osg::Group* tile = t.lod->getNumChildren() ? t.lod->getChild(0)->asGroup() : nullptr;
            TrilinearTransform* cuboid = tile && tile->getNumChildren() > 1
                                             ? dynamic_cast<TrilinearTransform*>(tile->getChild(1))
                                             : nullptr;
            if (cuboid)
            {
                const unsigned int c = 4u + unsigned(pick(_random)) % 4u;
                cuboid->setCorner(c, cuboid->getCorner(c) +
                                         osg::Vec3d(0.0, 0.0, 0.02 * (pick(_random) - 50) / 50.0));
            }
        }
    }

private:
    PagedScene& _scene;
    std::mt19937 _random;
};

} // namespace

TEST(SoakGLTest, PagedViewsWithEditsKeepPathsBoundedAndMemoryFlat)
{
    const unsigned int frames =
        framesFromEnvironment("OSGTRILINEAR_SOAK_FRAMES", sanitized() ? 300u : 1000u);
    osgDB::Registry::instance()->getLibraryFilePathList().push_front(OSGTRILINEAR_PLUGIN_LIB_DIR);
    const std::string dir = makeTempDir();
    ASSERT_FALSE(dir.empty());
    unsigned int maxCached = 0, maxLive = 0, overBound = 0, expiries = 0;
    std::size_t rssWarm = 0, rss1000 = 0, rssHalf = 0, rssLast = 0;
    {
        PagedScene scene(dir);
        osg::ref_ptr<HeadlessContext> gc =
            new HeadlessContext(HeadlessContext::createTraits(2 * Side, Side).get());
        ASSERT_TRUE(gc->valid());
        osg::ref_ptr<osgViewer::CompositeViewer> viewer = new osgViewer::CompositeViewer;
        viewer->setThreadingModel(osgViewer::ViewerBase::DrawThreadPerContext);
        osg::ref_ptr<osgViewer::View> views[2] = {addView(*viewer, gc.get(), 0, scene.root.get()),
                                                  addView(*viewer, gc.get(), 1, scene.root.get())};
        // The two views share the scene, and with it the pager (osgViewer::Scene).
        osgDB::DatabasePager* pager = views[0]->getDatabasePager();
        ASSERT_NE(pager, nullptr);
        ASSERT_EQ(pager, views[1]->getDatabasePager());
        pager->setTargetMaximumNumberOfPageLOD(0); // tiles out of range expire at once
        pager->registerPagedLODs(scene.root.get());
        viewer->realize();
        ASSERT_TRUE(gc->isRealized());

        Edits edits(scene);
        std::vector<bool> loaded(scene.above.size(), false);
        EnteredWindow window;
        for (unsigned int f = 1; f <= frames; ++f)
        {
            for (int v = 0; v < 2; ++v)
                views[v]->getCamera()->setViewMatrix(osg::Matrixd::lookAt(
                    osg::Vec3d(flightX(f, v), -7.0, 4.0), osg::Vec3d(flightX(f, v) + 1.0, 1.5, 0.0),
                    osg::Vec3d(0, 0, 1)));
            edits.apply(f);
            viewer->frame();
            // The deformations the two views' culls entered in this frame.
            const std::vector<osg::observer_ptr<DeformationNode>> now =
                scene.deformationsDrawn(viewer->getViewerFrameStamp()->getFrameNumber(), true);
            // (The pager expires a tile 0.1 s of reference time after its last traversal.)
            std::this_thread::sleep_for(std::chrono::microseconds(500));
            // At most the paths entered in the grace period (getPathGraceFrames()) up to this
            // frame, as far as their nodes live (expired tiles are deleted by the pager's thread).
            window.push(now);
            const unsigned int live = window.alive();
            const unsigned int cached = getDeformationStatistics().cachedPaths;
            if (cached > live && ++overBound <= 5)
                ADD_FAILURE() << "frame " << f << ": " << cached << " cached paths, " << live
                              << " deformed paths entered in this frame and the one before";
            maxCached = std::max(maxCached, cached);
            maxLive = std::max(maxLive, live);
            expiries += countExpiries(scene, loaded);
            if (f == 200)
                rssWarm = residentBytes();
            if (f == 1000)
                rss1000 = residentBytes();
            if (f == std::max(1000u, frames / 2))
                rssHalf = residentBytes();
            rssLast = residentBytes();
            if (f % 1000 == 0 && std::getenv("OSGTRILINEAR_SOAK_TRACE"))
                std::printf("soak: frame %u, RSS %.1f MiB, %u cached paths\n", f,
                            rssLast / 1048576.0, cached);
        }
        EXPECT_EQ(overBound, 0u);
        if (frames >= 400)
        {
            EXPECT_GE(expiries, 4u) << "tiles were paged in and out";
            EXPECT_GE(maxCached, 3u) << "tiles' deformations were drawn";
        }
        viewer->stopThreading();
        stopPager(*pager);
    }
    std::printf("soak: %u frames, 2 views, %u expiries, at most %u cached paths (%u live), RSS "
                "frame 200 %.1f MiB, frame 1000 %.1f MiB, frame %u %.1f MiB\n",
                frames, expiries, maxCached, maxLive, rssWarm / 1048576.0, rss1000 / 1048576.0,
                frames, rssLast / 1048576.0);
    // Flat after warm-up: compared from the middle of the run (frame 1000 at the least). The
    // program variants the random edits need are linked over the first thousands of frames (in
    // a 10,000-frame run 42 by frame 1000, the last two between frames 1000 and 2000, 8 MiB),
    // while a leak grows in the second half as in the first.
    if (frames >= 2000 && !sanitized())
    {
        ASSERT_GT(rssHalf, 0u);
        const double growth = (double(rssLast) - double(rssHalf)) / double(rssHalf);
        EXPECT_LE(std::abs(growth), 0.05)
            << "resident memory changed by " << growth * 100.0 << "% between frame "
            << std::max(1000u, frames / 2) << " and frame " << frames;
    }
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 0u);
    removeTileFiles(dir);
}
