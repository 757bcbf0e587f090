// SPDX-License-Identifier: MIT
// Paged content (issue 14): tiles written by the test as .osgb files, loaded and expired by the
// DatabasePager while the camera flies over them: PagedLODs whose tiles hold a deformation, and
// a PagedLOD tree below a DeformationGrid. Sampled frames match the CPU bake of exactly the tiles
// drawn in that frame; at every frame the cached paths are those the last two frames entered
// (paths unseen for a frame are dropped when the next frame's cull begins); expired tiles leave
// no per-path state and are freed.
#include <osgTrilinear/Statistics>

#include <support/ImageCompare.h>

#include "ChurnTestUtil.h"
#include "PagedScene.h"

#include <osgDB/DatabasePager>
#include <osgDB/Registry>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

using namespace osgTrilinear;

namespace
{

const unsigned int Frames = 300; // the flight
const unsigned int SampleEvery = 25;

} // namespace

using namespace pagedtest;

class PagedGLTest : public ::testing::TestWithParam<osgViewer::ViewerBase::ThreadingModel>
{
};

TEST_P(PagedGLTest, TilesDrawLikeTheirBakeAndLeaveNoStateWhenExpired)
{
    osgDB::Registry::instance()->getLibraryFilePathList().push_front(OSGTRILINEAR_PLUGIN_LIB_DIR);
    const std::string dir = makeTempDir();
    ASSERT_FALSE(dir.empty());
    std::vector<osg::observer_ptr<DeformationNode>> everDrawn;
    {
        PagedScene scene(dir);
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(pagedOptions(GetParam()));
        osg::ref_ptr<HeadlessViewer> oracle = new HeadlessViewer(pagedOptions(GetParam()));
        ASSERT_TRUE(viewer->valid() && oracle->valid());
        viewer->getCamera()->setCullingMode(osg::CullSettings::NO_CULLING);
        osgDB::DatabasePager* pager = viewer->getViewer()->getDatabasePager();
        ASSERT_NE(pager, nullptr);
        pager->setTargetMaximumNumberOfPageLOD(0); // tiles out of range expire at once
        viewer->setSceneData(scene.root.get());
        pager->registerPagedLODs(scene.root.get()); // (those the pager did not load itself)

        std::vector<osg::observer_ptr<DeformationNode>> previous;
        EnteredWindow window;
        unsigned int samples = 0, maxTiles = 0, expiries = 0, maxCached = 0;
        std::vector<bool> loaded(scene.above.size(), false);
        for (unsigned int i = 0; i < Frames; ++i)
        {
            viewer->setViewMatrix(flightView(-3.0 + 18.0 * i / Frames));
            const FrameCapture f = viewer->renderFrame();
            ASSERT_TRUE(f.drawn) << "frame " << i;
            // (The pager expires a tile 0.1 s of reference time after its last traversal.)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            const std::vector<osg::observer_ptr<DeformationNode>> drawn =
                scene.deformationsDrawn(f.frameNumber);
            // At least the paths entered in this frame and the one before, as far as their
            // nodes live; at most those entered in the grace period (getPathGraceFrames()).
            window.push(drawn);
            const unsigned int cached = getDeformationStatistics().cachedPaths;
            EXPECT_GE(cached, aliveUnion(drawn, previous)) << "frame " << i;
            EXPECT_LE(cached, window.alive()) << "frame " << i;
            maxCached = std::max(maxCached, cached);
            maxTiles = std::max(maxTiles, unsigned(drawn.size() - 1));
            for (const osg::observer_ptr<DeformationNode>& o : drawn)
                if (std::find(everDrawn.begin(), everDrawn.end(), o) == everDrawn.end())
                    everDrawn.push_back(o);
            previous = drawn;
            expiries += countExpiries(scene, loaded);
            if (i % SampleEvery != SampleEvery - 1)
                continue;
            ++samples;
            oracle->setSceneData(scene.bakeOfFrame(f.frameNumber).get());
            oracle->setViewMatrix(flightView(-3.0 + 18.0 * i / Frames));
            const FrameCapture expected = oracle->renderFrame();
            ASSERT_TRUE(expected.drawn);
            EXPECT_TRUE(testsupport::imagesMatch(*expected.color, *f.color, 32, 0.01,
                                                 "frame" + std::to_string(i)))
                << "frame " << i;
        }
        std::printf("paged: %u frames, %u samples against the bake, at most %u tiles with a "
                    "deformation drawn, %u expiries, at most %u cached paths\n",
                    Frames, samples, maxTiles, expiries, maxCached);
        EXPECT_GE(maxTiles, 2u);
        EXPECT_GE(expiries, 2u); // while the flight goes on
        // Away from every tile above: they expire, and their nodes (deleted by the pager's
        // thread) and paths go.
        viewer->setViewMatrix(flightView(200.0));
        for (int i = 0; i < 1000 && tileLeft(scene, everDrawn); ++i)
        {
            viewer->renderFrame();
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        EXPECT_FALSE(tileLeft(scene, everDrawn))
            << "expired tiles or their deformations are still alive";
        EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u); // the grid's
        stopPager(*pager);
    }
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 0u);
    removeTileFiles(dir);
}

INSTANTIATE_TEST_SUITE_P(ThreadingModels, PagedGLTest,
                         ::testing::Values(osgViewer::ViewerBase::SingleThreaded,
                                           osgViewer::ViewerBase::DrawThreadPerContext),
                         [](const ::testing::TestParamInfo<PagedGLTest::ParamType>& info)
                         {
                             return info.param == osgViewer::ViewerBase::SingleThreaded
                                        ? std::string("SingleThreaded")
                                        : std::string("DrawThreadPerContext");
                         });
