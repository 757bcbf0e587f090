// Paged content (issue 14): tiles written by the test as .osgb files, loaded and expired by the
// DatabasePager while the camera flies over them: PagedLODs whose tiles hold a deformation, and
// a PagedLOD tree below a DeformationGrid. Sampled frames match the CPU bake of exactly the tiles
// drawn in that frame; at every frame the cached paths are those the last two frames entered
// (paths unseen for a frame are dropped when the next frame's cull begins); expired tiles leave
// no per-path state and are freed.
#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Headless>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>

#include <support/ImageCompare.h>

#include "ChurnTestUtil.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/PagedLOD>
#include <osg/observer_ptr>
#include <osgDB/DatabasePager>
#include <osgDB/Registry>
#include <osgDB/WriteFile>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

using namespace osgTrilinear;

namespace
{

const int Tiles = 8;             // along x, 2 units apart
const float TileRange = 9.0f;    // a tile above is drawn within this distance of the eye
const unsigned int Frames = 300; // the flight
const unsigned int SampleEvery = 25;

// A square of cells x cells at height z with a colour per tile (lighting is off).
osg::ref_ptr<osg::Geode> tileFloor(const osg::Vec3& centre, float half, int cells,
                                   const osg::Vec4& colour)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i)
        {
            v->push_back(centre + osg::Vec3(-half + 2 * half * i / cells,
                                            -half + 2 * half * j / cells, 0.0f));
            const float shade = ((i + j) % 2) ? 1.0f : 0.75f;
            c->push_back(osg::Vec4(colour.r() * shade, colour.g() * shade, colour.b() * shade, 1));
        }
    g->setVertexArray(v.get());
    g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    osg::ref_ptr<osg::DrawElementsUShort> e = new osg::DrawElementsUShort(GL_TRIANGLES);
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i)
        {
            const unsigned short a = (unsigned short)(j * (cells + 1) + i), b = a + 1,
                                 d = (unsigned short)(a + cells + 1), f = d + 1;
            e->push_back(a), e->push_back(b), e->push_back(f);
            e->push_back(a), e->push_back(f), e->push_back(d);
        }
    g->addPrimitiveSet(e.get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

// A tile above: its floor and, raised over it, a square below a bent cuboid.
osg::ref_ptr<osg::Group> tileAbove(int k)
{
    const osg::Vec3 centre(2.0f * k, 0.0f, 0.0f);
    osg::ref_ptr<osg::Group> tile = new osg::Group;
    tile->addChild(tileFloor(centre, 1.0f, 4, osg::Vec4(0.3f + 0.08f * k, 0.8f, 0.3f, 1)));
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    const osg::BoundingBoxd box(centre + osg::Vec3d(-0.6, -0.6, 0.2),
                                centre + osg::Vec3d(0.6, 0.6, 0.8));
    t->setDomain(box);
    for (unsigned int i = 0; i < 8; ++i)
    {
        osg::Vec3d p((i & 1) ? box.xMax() : box.xMin(), (i & 2) ? box.yMax() : box.yMin(),
                     (i & 4) ? box.zMax() : box.zMin());
        if (i == 7 || i == 6)
            p += osg::Vec3d(0.0, 0.0, 0.5 + 0.05 * k);
        t->setCorner(i, p);
    }
    t->addChild(tileFloor(centre + osg::Vec3(0, 0, 0.5f), 0.6f, 6, osg::Vec4(0.9f, 0.3f, 0.2f, 1)));
    tile->addChild(t.get());
    return tile;
}

// Records each frame whether the cull reached a PagedLOD and the distance its LOD selection saw.
class TraversalProbe : public osg::NodeCallback
{
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        frame = nv->getFrameStamp() ? nv->getFrameStamp()->getFrameNumber() : 0;
        distance = nv->getDistanceToViewPoint(static_cast<osg::LOD*>(node)->getCenter(), true);
        traverse(node, nv);
    }
    unsigned int frame = ~0u;
    float distance = 0.0f;
};

struct PagedTile
{
    osg::ref_ptr<osg::PagedLOD> lod;
    osg::ref_ptr<TraversalProbe> probe;

    bool drawnIn(unsigned int frameNumber) const
    {
        return probe->frame == frameNumber && lod->getNumChildren() > 0 &&
               lod->getMinRange(0) <= probe->distance && probe->distance < lod->getMaxRange(0);
    }
};

class PagedScene
{
public:
    explicit PagedScene(const std::string& dir)
    {
        root = new osg::Group;
        root->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        for (int k = 0; k < Tiles; ++k)
            above.push_back(pagedTile(dir + "/above_" + std::to_string(k) + ".osgb", tileAbove(k),
                                      osg::Vec3(2.0f * k, 0, 0), TileRange, *root));
        // Below the grid: LODs there see the deformation's inner model-view matrix (docs/GUIDE.md,
        // limits), so their tiles are in range wherever the camera is.
        grid = new DeformationGrid;
        grid->setDomain(osg::BoundingBoxd(-2, 1.5, -1, 16, 4.5, 1));
        grid->setResolution(6, 2, 2);
        for (int i = 0; i <= 6; ++i)
            for (int j = 0; j <= 2; ++j)
                grid->setControlPoint(i, j, 1,
                                      grid->getControlPoint(i, j, 1) +
                                          osg::Vec3d(0, 0, 0.6 * std::sin(i * 1.3)));
        root->addChild(grid.get());
        for (int k = 0; k < Tiles; k += 2)
        {
            const osg::Vec3 c(2.0f * k + 1.0f, 3.0f, 0.3f);
            below.push_back(pagedTile(dir + "/below_" + std::to_string(k) + ".osgb",
                                      tileFloor(c, 1.0f, 8, osg::Vec4(0.3f, 0.4f, 0.9f, 1)).get(),
                                      c, 1e9f, *grid));
        }
    }

    static PagedTile pagedTile(const std::string& file, osg::Node* content, const osg::Vec3& c,
                               float range, osg::Group& parent)
    {
        EXPECT_TRUE(osgDB::writeNodeFile(*content, file)) << file;
        PagedTile t;
        t.lod = new osg::PagedLOD;
        t.lod->setCenterMode(osg::LOD::USER_DEFINED_CENTER);
        t.lod->setCenter(c);
        t.lod->setRadius(1.5f);
        t.lod->setFileName(0, file);
        t.lod->setRange(0, 0.0f, range);
        t.probe = new TraversalProbe;
        t.lod->setCullCallback(t.probe.get());
        parent.addChild(t.lod.get());
        return t;
    }

    /** The scene as drawn in frameNumber, baked on the CPU: the tiles drawn, nothing else. */
    osg::ref_ptr<osg::Node> bakeOfFrame(unsigned int frameNumber) const
    {
        osg::ref_ptr<osg::Group> oracle = new osg::Group;
        oracle->setStateSet(root->getStateSet());
        for (const PagedTile& t : above)
            if (t.drawnIn(frameNumber))
                oracle->addChild(t.lod->getChild(0));
        osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
        g->setGrid(grid->getGrid());
        for (const PagedTile& t : below)
            if (t.drawnIn(frameNumber))
                g->addChild(t.lod->getChild(0));
        oracle->addChild(g.get());
        return bakeDeformations(*oracle);
    }

    /** The deformation nodes the cull entered in frameNumber (the grid and drawn tiles' ones). */
    std::vector<osg::observer_ptr<DeformationNode>>
    deformationsDrawn(unsigned int frameNumber) const
    {
        std::vector<osg::observer_ptr<DeformationNode>> d{grid.get()};
        for (const PagedTile& t : above)
            if (t.drawnIn(frameNumber))
            {
                osg::Group* tile = t.lod->getChild(0)->asGroup();
                for (unsigned int i = 0; tile && i < tile->getNumChildren(); ++i)
                    if (DeformationNode* n = dynamic_cast<DeformationNode*>(tile->getChild(i)))
                        d.push_back(n);
            }
        return d;
    }

    osg::ref_ptr<osg::Group> root;
    osg::ref_ptr<DeformationGrid> grid;
    std::vector<PagedTile> above, below;
};

// The deformations of two frames' lists still alive, each once.
unsigned int aliveUnion(const std::vector<osg::observer_ptr<DeformationNode>>& a,
                        const std::vector<osg::observer_ptr<DeformationNode>>& b)
{
    std::vector<const DeformationNode*> seen;
    for (const auto* list : {&a, &b})
        for (const osg::observer_ptr<DeformationNode>& o : *list)
            if (o.valid() && std::find(seen.begin(), seen.end(), o.get()) == seen.end())
                seen.push_back(o.get());
    return unsigned(seen.size());
}

osg::Matrixd flightView(double x)
{
    return osg::Matrixd::lookAt(osg::Vec3d(x, -7.0, 4.0), osg::Vec3d(x + 1.0, 1.5, 0.0),
                                osg::Vec3d(0, 0, 1));
}

RenderOptions pagedOptions(osgViewer::ViewerBase::ThreadingModel model)
{
    RenderOptions o;
    o.width = o.height = 64;
    o.threadingModel = model;
    o.computeNearFar = false;
    o.projectionMatrix = osg::Matrixd::perspective(50.0, 1.0, 0.5, 100.0);
    o.headlight = false;
    return o;
}

std::string makeTempDir()
{
    char name[] = "/tmp/osgtrilinear-paged-XXXXXX";
    const char* dir = mkdtemp(name);
    return dir ? dir : "";
}

// The tiles above whose children went since the last call (loaded: which had children then).
unsigned int countExpiries(const PagedScene& scene, std::vector<bool>& loaded)
{
    unsigned int expiries = 0;
    for (std::size_t k = 0; k < scene.above.size(); ++k)
    {
        const bool now = scene.above[k].lod->getNumChildren() > 0;
        expiries += loaded[k] && !now;
        loaded[k] = now;
    }
    return expiries;
}

// Whether a tile above still has its children, or a deformation ever drawn (but the grid) lives.
bool tileLeft(const PagedScene& scene,
              const std::vector<osg::observer_ptr<DeformationNode>>& everDrawn)
{
    for (const PagedTile& t : scene.above)
        if (t.lod->getNumChildren() > 0)
            return true;
    for (const osg::observer_ptr<DeformationNode>& o : everDrawn)
        if (o.valid() && o.get() != scene.grid.get())
            return true;
    return false;
}

void removeTileFiles(const std::string& dir)
{
    for (int k = 0; k < Tiles; ++k)
    {
        std::remove((dir + "/above_" + std::to_string(k) + ".osgb").c_str());
        std::remove((dir + "/below_" + std::to_string(k) + ".osgb").c_str());
    }
    rmdir(dir.c_str());
}

} // namespace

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
            // The paths entered in this frame and the one before, as far as their nodes live.
            const unsigned int cached = getDeformationStatistics().cachedPaths;
            EXPECT_EQ(cached, aliveUnion(drawn, previous)) << "frame " << i;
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
