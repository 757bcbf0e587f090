// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The paged scene of the churn tests (issue 14) and the soak (issue 24): tiles written as .osgb
// files and loaded by the DatabasePager, PagedLODs whose tiles hold a deformation and a PagedLOD
// tree below a DeformationGrid, with what the tests ask of it (the tiles drawn in a frame, their
// CPU bake, the deformations alive).
#ifndef OSGTRILINEAR_TESTS_CHURN_PAGED_SCENE_H
#define OSGTRILINEAR_TESTS_CHURN_PAGED_SCENE_H 1

#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/PagedLOD>
#include <osg/observer_ptr>
#include <osgDB/DatabasePager>
#include <osgDB/WriteFile>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <string>
#include <vector>

#include <unistd.h>

namespace pagedtest
{

using namespace osgTrilinear;

constexpr int Tiles = 8;          // along x, 2 units apart
constexpr float TileRange = 9.0f; // a tile above is drawn within this distance of the eye

// A square of cells x cells at height z with a colour per tile (lighting is off).
inline osg::ref_ptr<osg::Geode> tileFloor(const osg::Vec3& centre, float half, int cells,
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
inline osg::ref_ptr<osg::Group> tileAbove(int k)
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
        const osg::LOD* lod = static_cast<osg::LOD*>(node);
        distance = nv->getDistanceToViewPoint(lod->getCenter(), true);
        if (lod->getNumChildren() > 0 && lod->getMinRange(0) <= distance &&
            distance < lod->getMaxRange(0))
            enteredFrame = frame;
        traverse(node, nv);
    }
    unsigned int frame = ~0u;
    float distance = 0.0f;           ///< seen by the last cull that reached the LOD
    unsigned int enteredFrame = ~0u; ///< the last frame a cull (of any view) entered the tile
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
    /** Entered by the cull of any view in frameNumber (drawnIn(): by the last cull). */
    bool enteredIn(unsigned int frameNumber) const
    {
        return probe->enteredFrame == frameNumber && lod->getNumChildren() > 0;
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

    /** The deformation nodes the cull entered in frameNumber (the grid and drawn tiles' ones):
     *  the last cull's, or with anyView those of every view's cull. */
    std::vector<osg::observer_ptr<DeformationNode>> deformationsDrawn(unsigned int frameNumber,
                                                                      bool anyView = false) const
    {
        std::vector<osg::observer_ptr<DeformationNode>> d{grid.get()};
        for (const PagedTile& t : above)
            if (anyView ? t.enteredIn(frameNumber) : t.drawnIn(frameNumber))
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
inline unsigned int aliveUnion(const std::vector<osg::observer_ptr<DeformationNode>>& a,
                               const std::vector<osg::observer_ptr<DeformationNode>>& b)
{
    std::vector<const DeformationNode*> seen;
    for (const auto* list : {&a, &b})
        for (const osg::observer_ptr<DeformationNode>& o : *list)
            if (o.valid() && std::find(seen.begin(), seen.end(), o.get()) == seen.end())
                seen.push_back(o.get());
    return unsigned(seen.size());
}

/** The deformations entered in the frames whose paths may still be cached: the grace period
 *  (getPathGraceFrames()) and the frame before it, up to this one. */
class EnteredWindow
{
public:
    void push(const std::vector<osg::observer_ptr<DeformationNode>>& entered)
    {
        _frames.push_back(entered);
        while (_frames.size() > std::size_t(getPathGraceFrames()) + 2)
            _frames.pop_front();
    }

    /** How many of them are alive (each once). */
    unsigned int alive() const
    {
        std::vector<const DeformationNode*> seen;
        for (const auto& list : _frames)
            for (const osg::observer_ptr<DeformationNode>& o : list)
                if (o.valid() && std::find(seen.begin(), seen.end(), o.get()) == seen.end())
                    seen.push_back(o.get());
        return unsigned(seen.size());
    }

private:
    std::deque<std::vector<osg::observer_ptr<DeformationNode>>> _frames;
};

inline osg::Matrixd flightView(double x)
{
    return osg::Matrixd::lookAt(osg::Vec3d(x, -7.0, 4.0), osg::Vec3d(x + 1.0, 1.5, 0.0),
                                osg::Vec3d(0, 0, 1));
}

inline RenderOptions pagedOptions(osgViewer::ViewerBase::ThreadingModel model)
{
    RenderOptions o;
    o.width = o.height = 64;
    o.threadingModel = model;
    o.computeNearFar = false;
    o.projectionMatrix = osg::Matrixd::perspective(50.0, 1.0, 0.5, 100.0);
    o.headlight = false;
    return o;
}

inline std::string makeTempDir()
{
    char name[] = "/tmp/osgtrilinear-paged-XXXXXX";
    const char* dir = mkdtemp(name);
    return dir ? dir : "";
}

// The tiles above whose children went since the last call (loaded: which had children then).
inline unsigned int countExpiries(const PagedScene& scene, std::vector<bool>& loaded)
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
inline bool tileLeft(const PagedScene& scene,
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

inline void removeTileFiles(const std::string& dir)
{
    for (int k = 0; k < Tiles; ++k)
    {
        std::remove((dir + "/above_" + std::to_string(k) + ".osgb").c_str());
        std::remove((dir + "/below_" + std::to_string(k) + ".osgb").c_str());
    }
    rmdir(dir.c_str());
}

/** Stops the pager's threads and joins them. DatabasePager::cancel() waits until its threads no
 *  longer run, but never joins them (nor does its destructor): ThreadSanitizer reports each as a
 *  leaked thread at exit. Called when the test renders no more frames (a frame would start new
 *  threads). */
inline void stopPager(osgDB::DatabasePager& pager)
{
    pager.cancel();
    for (unsigned int i = 0; i < pager.getNumDatabaseThreads(); ++i)
        pager.getDatabaseThread(i)->join();
}

} // namespace pagedtest

#endif
