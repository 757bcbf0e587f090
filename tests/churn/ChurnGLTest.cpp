// SPDX-License-Identifier: MIT
// Churn (issue 14): thousands of frames in which random subgraphs are added below, shared
// between, moved between and removed from nested deformations while the deformations animate.
// The per-path state the nodekit keeps must follow the graph: at sampled frames the cached
// paths (DeformationStatistics::cachedPaths) equal the deformed paths that exist, counted here
// by walking the graph; resident memory after warm-up stays flat.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>

#include "ChurnTestUtil.h"

#include <support/TestScenes.h>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Switch>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <malloc.h>
#include <random>
#include <string>
#include <vector>

using namespace osgTrilinear;
using namespace churntest;

namespace
{

using testsupport::bentCuboid;

osg::ref_ptr<DeformationGrid> bentGrid(const osg::BoundingBoxd& box, int n)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setDomain(box);
    g->setResolution(n, n, 2);
    g->setControlPoint(n / 2, n / 2, 1,
                       g->getControlPoint(n / 2, n / 2, 1) +
                           osg::Vec3d(0.0, 0.0, 0.2 * box.zMax()));
    return g;
}

const osg::BoundingBoxd LeafBox(-0.2, -0.2, -0.1, 0.2, 0.2, 0.1);

// The scene: fixed nested deformations with holders (groups) at every depth, and random
// subgraphs (leaves, or a deformation that takes leaves itself) that come and go.
//   root - holder 0 (not deformed)
//        - A (grid, animated) - holder 1
//                             - matrix - B (cuboid, animated) - holder 2
//                                                             - C (grid, animated) - holder 3
//        - D (cuboid, animated) - holder 4
class ChurnScene
{
public:
    explicit ChurnScene(unsigned int seed) : _rng(seed)
    {
        root = new osg::Group;
        for (int i = 0; i < 5; ++i)
            _holders.push_back(new osg::Group);
        _a = bentGrid(osg::BoundingBoxd(-3, -3, -1.5, 3, 3, 1.5), 4);
        _b = bentCuboid(osg::BoundingBoxd(-1.5, -1.5, -1, 1.5, 1.5, 1), 0.2);
        _c = bentGrid(osg::BoundingBoxd(-1, -1, -0.5, 1, 1, 0.5), 3);
        _d = bentCuboid(osg::BoundingBoxd(-1, -1, -1, 1, 1, 1), 0.8);
        osg::ref_ptr<osg::MatrixTransform> m =
            new osg::MatrixTransform(osg::Matrixd::rotate(0.3, osg::Vec3d(0, 0, 1)));
        root->addChild(_holders[0].get());
        root->addChild(_a.get());
        _a->addChild(_holders[1].get());
        _a->addChild(m.get());
        m->addChild(_b.get());
        _b->addChild(_holders[2].get());
        _b->addChild(_c.get());
        _c->addChild(_holders[3].get());
        osg::ref_ptr<osg::MatrixTransform> dPlace =
            new osg::MatrixTransform(osg::Matrixd::translate(4.0, 0.0, 0.0));
        root->addChild(dPlace.get());
        dPlace->addChild(_d.get());
        _d->addChild(_holders[4].get());

        // One tiny shared drawable: the subgraphs are new nodes, their geometry is not.
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        v->push_back(osg::Vec3(-0.3f, -0.3f, 0.0f));
        v->push_back(osg::Vec3(0.3f, -0.3f, 0.1f));
        v->push_back(osg::Vec3(0.0f, 0.3f, 0.2f));
        _geometry = new osg::Geometry;
        _geometry->setVertexArray(v.get());
        _geometry->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, 3));
    }

    osg::ref_ptr<osg::Group> root;

    /** The deformations move (every frame the outer ones, now and then the inner ones). */
    void animate(unsigned int frame)
    {
        const double s = std::sin(frame * 0.05), c = std::cos(frame * 0.07);
        _a->setControlPoint(1, 2, 1, osg::Vec3d(-1.5, 0.0, 1.5 + 0.3 * s));
        _d->setCorner(7, osg::Vec3d(1.2 + 0.1 * c, 1.1, 1.15 + 0.1 * s));
        // (Each inner edit composes every path below again: now and then.)
        if (frame % 400 == 0)
            _b->setCorner(7, osg::Vec3d(1.6 + 0.05 * s, 1.55, 1.05 + 0.03 * c));
        if (frame % 600 == 0)
            _c->setControlPoint(1, 1, 1, osg::Vec3d(0.0, 0.0, 0.55 + 0.03 * c));
    }

    /** A random edit of the graph. */
    void churn() { edit(); }

    std::size_t liveSubgraphs() const { return _live.size(); }

private:
    void edit();
    osg::ref_ptr<osg::Node> makeSubgraph();
    osg::Group* randomTarget(const osg::Node* sub);
    void detach(const osg::ref_ptr<osg::Node>& sub, osg::Group* parent);

    std::size_t pick(std::size_t n) { return std::size_t(_rng() % n); }

    std::mt19937 _rng;
    osg::ref_ptr<DeformationGrid> _a, _c;
    osg::ref_ptr<TrilinearTransform> _b, _d;
    std::vector<osg::ref_ptr<osg::Group>> _holders;
    osg::ref_ptr<osg::Geometry> _geometry;
    std::vector<osg::ref_ptr<osg::Node>> _live;     ///< subgraphs with a parent
    std::vector<osg::ref_ptr<osg::Node>> _limbo;    ///< removed subgraphs kept alive
    std::vector<osg::ref_ptr<osg::Group>> _targets; ///< live deformation subgraphs (take leaves)
};

osg::ref_ptr<osg::Node> ChurnScene::makeSubgraph()
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(_geometry.get());
    const double amount = 0.05 + 0.005 * double(pick(10));
    switch (pick(5))
    {
    case 0:
        return geode.get();
    case 1:
    {
        osg::ref_ptr<osg::MatrixTransform> m = new osg::MatrixTransform(
            osg::Matrixd::translate(0.1 * double(pick(5)), -0.1 * double(pick(5)), 0.0));
        m->addChild(geode.get());
        return m.get();
    }
    case 2:
    {
        osg::ref_ptr<TrilinearTransform> t = bentCuboid(LeafBox, amount);
        t->addChild(geode.get());
        return t.get();
    }
    case 3:
    {
        osg::ref_ptr<osg::Group> g = new osg::Group;
        osg::ref_ptr<TrilinearTransform> t = bentCuboid(LeafBox, amount);
        t->addChild(geode.get());
        g->addChild(t.get());
        g->addChild(geode.get());
        return g.get();
    }
    default:
    {
        osg::ref_ptr<DeformationGrid> d = bentGrid(LeafBox, 2 + int(pick(2)));
        d->addChild(geode.get());
        return d.get();
    }
    }
}

// A holder, or (for a leaf without deformations) a deformation subgraph that is live. Below C
// (holder 3) go leaves only: a deformation there would be the fourth on its path, whose
// composition reaches the resolution cap (a 64^3 grid per path: docs/GUIDE.md, limits).
osg::Group* ChurnScene::randomTarget(const osg::Node* sub)
{
    const bool leaf =
        dynamic_cast<const osg::Geode*>(sub) || dynamic_cast<const osg::MatrixTransform*>(sub);
    if (leaf && !_targets.empty() && pick(3) == 0)
        return _targets[pick(_targets.size())].get();
    std::size_t h = pick(_holders.size());
    if (!leaf && h == 3)
        h = pick(3);
    return _holders[h].get();
}

void ChurnScene::detach(const osg::ref_ptr<osg::Node>& sub, osg::Group* parent)
{
    parent->removeChild(sub.get());
    if (sub->getNumParents() > 0)
        return;
    _live.erase(std::find(_live.begin(), _live.end(), sub));
    // A deformation that leaves the graph lets go of the leaves it took.
    auto t = std::find(_targets.begin(), _targets.end(), sub);
    if (t != _targets.end())
    {
        osg::ref_ptr<osg::Group> target = *t;
        _targets.erase(t);
        std::vector<osg::ref_ptr<osg::Node>> children;
        for (unsigned int i = 0; i < target->getNumChildren(); ++i)
            if (std::find(_live.begin(), _live.end(), target->getChild(i)) != _live.end())
                children.push_back(target->getChild(i));
        for (const osg::ref_ptr<osg::Node>& child : children)
            detach(child, target.get());
    }
    if (_limbo.size() < 6)
        _limbo.push_back(sub);
}

void ChurnScene::edit()
{
    const std::size_t MaxLive = 28;
    const unsigned int op = unsigned(pick(10));
    if (_live.empty() || (op < 3 && _live.size() < MaxLive))
    {
        // Add a new subgraph (or one that was removed and kept).
        osg::ref_ptr<osg::Node> sub;
        if (!_limbo.empty() && pick(2) == 0)
        {
            sub = _limbo.back();
            _limbo.pop_back();
        }
        else
            sub = makeSubgraph();
        randomTarget(sub.get())->addChild(sub.get());
        _live.push_back(sub);
        if (!dynamic_cast<osg::Geode*>(sub.get()) &&
            !dynamic_cast<osg::MatrixTransform*>(sub.get()))
            _targets.push_back(sub->asGroup());
        return;
    }
    osg::ref_ptr<osg::Node> sub = _live[pick(_live.size())];
    osg::ref_ptr<osg::Group> parent = sub->getParent(unsigned(pick(sub->getNumParents())));
    osg::Group* target = randomTarget(sub.get());
    if (op < 5 && sub->getNumParents() < 3 && target != parent && !target->containsNode(sub.get()))
        target->addChild(sub.get()); // shared by one more parent
    else if (op < 8 && target != parent && !target->containsNode(sub.get()))
    {
        target->addChild(sub.get()); // moved
        parent->removeChild(sub.get());
    }
    else
        detach(sub, parent.get());
}

} // namespace

TEST(ChurnGLTest, CachedPathsFollowTheGraphAndMemoryStaysFlat)
{
    // 10,000 frames in Release; a few thousand under the sanitizers (OSGTRILINEAR_CHURN_FRAMES
    // overrides). The memory check needs frame 10,000 and a build without sanitizers.
    const unsigned int frames =
        framesFromEnvironment("OSGTRILINEAR_CHURN_FRAMES", sanitized() ? 1500u : 10000u);
    const unsigned int SampleEvery = 50;
    RenderOptions options;
    options.width = options.height = 16;
    options.captureColor = false;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options);
    ASSERT_TRUE(viewer->valid());
    // Every path is entered every frame: no culling (the count below walks every child).
    viewer->getCamera()->setCullingMode(osg::CullSettings::NO_CULLING);
    ChurnScene scene(20261214u);
    viewer->setSceneData(scene.root.get());
    viewer->setViewMatrix(
        osg::Matrixd::lookAt(osg::Vec3d(1, -14, 6), osg::Vec3d(1, 0, 0), osg::Vec3d(0, 0, 1)));
    resetDeformationStatistics();
    unsigned int maxCached = 0, maxLive = 0, samples = 0, mismatches = 0;
    std::size_t rss1000 = 0, rssLast = 0;
    for (unsigned int frame = 1; frame <= frames; ++frame)
    {
        // The sampled frame sees the graph of the frame before: every path unseen in that one
        // was dropped when this frame's cull began.
        const bool sample = frame % SampleEvery == 0;
        if (!sample)
            scene.churn();
        scene.animate(frame);
        ASSERT_TRUE(viewer->renderFrame().drawn) << "frame " << frame;
        if (!sample)
            continue;
        const unsigned int live = countDeformedPaths(*scene.root);
        const unsigned int cached = getDeformationStatistics().cachedPaths;
        ++samples;
        maxCached = std::max(maxCached, cached);
        maxLive = std::max(maxLive, live);
        if (cached != live && ++mismatches <= 5)
            ADD_FAILURE() << "frame " << frame << ": " << cached << " cached paths, " << live
                          << " deformed paths in the graph";
        if (frame == 1000)
            rss1000 = residentBytes();
        rssLast = residentBytes();
        // OSGTRILINEAR_CHURN_TRACE=1: the memory every 1,000 frames (a leak grows the heap in
        // use; what the graph holds at the moment makes it swing).
        if (frame % 1000 == 0 && std::getenv("OSGTRILINEAR_CHURN_TRACE"))
        {
            struct mallinfo2 mi = mallinfo2();
            std::printf("frame %u rss %.1f heap-in-use %.1f MiB arena %.1f mmap %.1f\n", frame,
                        rssLast / 1048576.0, mi.uordblks / 1048576.0, mi.arena / 1048576.0,
                        mi.hblkhd / 1048576.0);
        }
    }
    EXPECT_EQ(mismatches, 0u);
    std::printf("churn: %u frames, %u samples, max cached paths %u, max live paths %u, "
                "%u compositions, RSS frame 1000 %.1f MiB, frame %u %.1f MiB\n",
                frames, samples, maxCached, maxLive, getDeformationStatistics().compositions,
                rss1000 / 1048576.0, frames, rssLast / 1048576.0);
    if (frames >= 1000)
    {
        EXPECT_GT(maxLive, 30u); // the churn did build nested, shared paths
    }
    if (frames >= 10000 && !sanitized())
    {
        ASSERT_GT(rss1000, 0u);
        const double growth = (double(rssLast) - double(rss1000)) / double(rss1000);
        EXPECT_LE(std::abs(growth), 0.05) << "resident memory changed by " << growth * 100.0
                                          << "% between frame 1000 and frame " << frames;
    }
    // A scene of one other deformation: the churned scene's paths go at its second frame,
    // though its nodes live on (held by the test).
    osg::ref_ptr<TrilinearTransform> lone = bentCuboid(LeafBox, 0.5);
    viewer->setSceneData(lone.get());
    viewer->renderFrame();
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);
}

namespace
{

// An outer grid with a cuboid nested in it (two paths, one inner stage composed).
osg::ref_ptr<osg::Group> nestedScene()
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<DeformationGrid> outer = bentGrid(osg::BoundingBoxd(-2, -2, -1, 2, 2, 1), 3);
    osg::ref_ptr<TrilinearTransform> inner = bentCuboid(LeafBox, 0.5);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::Geometry);
    inner->addChild(geode.get());
    outer->addChild(inner.get());
    root->addChild(outer.get());
    return root;
}

} // namespace

TEST(ChurnGLTest, ViewersThatCountFramesOnTheirOwnKeepTheirPaths)
{
    // Two viewers draw their own nested scenes in turns, their frame numbers apart: neither
    // drops the other's paths (which would compose them again at every turn).
    RenderOptions options;
    options.width = options.height = 16;
    options.captureColor = false;
    osg::ref_ptr<HeadlessViewer> a = new HeadlessViewer(options), b = new HeadlessViewer(options);
    ASSERT_TRUE(a->valid() && b->valid());
    a->setSceneData(nestedScene().get());
    b->setSceneData(nestedScene().get());
    for (int i = 0; i < 5; ++i)
        a->renderFrame();
    b->renderFrame();
    a->renderFrame();
    resetDeformationStatistics();
    for (int i = 0; i < 20; ++i)
    {
        b->renderFrame();
        a->renderFrame();
        EXPECT_EQ(getDeformationStatistics().cachedPaths, 4u) << "turn " << i;
    }
    EXPECT_EQ(getDeformationStatistics().compositions, 0u);
    // One viewer going on alone: the other's paths stay (it may draw again); its own go once
    // its scene is replaced.
    a->setSceneData(bentCuboid(LeafBox, 0.5).get());
    a->renderFrame();
    a->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
    // A viewer that stopped drawing for more than eight frames of the others loses its paths
    // (b drew last before a's last frame in the turns: three of a's since).
    for (int i = 0; i < 5; ++i)
        a->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
    a->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);
    // And gets them back when it draws again.
    b->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
}

// Issue 21, point 2: a subgraph hidden for a while (a Switch here; an LOD or the frustum act
// alike) keeps its composed state for the grace period and comes back with no composition;
// beyond it, or once its nodes leave the graph, its paths go.
TEST(ChurnGLTest, HiddenPathsComeBackWithinTheGracePeriodWithoutComposing)
{
    RenderOptions options;
    options.width = options.height = 16;
    options.captureColor = false;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options);
    ASSERT_TRUE(viewer->valid());
    ASSERT_EQ(getPathGraceFrames(), DefaultPathGraceFrames);
    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    osg::ref_ptr<osg::Group> nested = nestedScene(); // 2 paths, 1 of them composed
    sw->addChild(nested.get());
    sw->addChild(bentCuboid(LeafBox, 0.5).get()); // always on: its viewer keeps counting
    viewer->setSceneData(sw.get());
    viewer->renderFrame();
    viewer->renderFrame();
    ASSERT_EQ(getDeformationStatistics().cachedPaths, 3u);

    // Hidden for 10 frames, then shown: the paths stayed, nothing composes again.
    resetDeformationStatistics();
    sw->setValue(0, false);
    for (int i = 0; i < 10; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
    sw->setValue(0, true);
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().compositions, 0u);

    // A grace period of 3 frames: hidden for 5, the two paths go; shown again, the nested one
    // composes again.
    setPathGraceFrames(3);
    sw->setValue(0, false);
    for (int i = 0; i < 5; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);
    resetDeformationStatistics();
    sw->setValue(0, true);
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().compositions, 1u);
    setPathGraceFrames(DefaultPathGraceFrames);

    // The default grace period, to its last frame: the paths stay while the frames missed
    // (those before the one that begins) are no more than the grace period; then they go.
    viewer->renderFrame();
    ASSERT_EQ(getDeformationStatistics().cachedPaths, 3u);
    sw->setValue(0, false);
    for (unsigned int i = 0; i < DefaultPathGraceFrames + 1; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 3u);
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);

    // Hidden, then removed from the graph while hidden (the test still holds its nodes): a
    // hidden path is not looked at again before its grace period ends (it costs no frame
    // anything), then it goes; a grace period of 12 frames here.
    setPathGraceFrames(12);
    sw->setValue(0, true);
    viewer->renderFrame();
    viewer->renderFrame();
    ASSERT_EQ(getDeformationStatistics().cachedPaths, 3u);
    sw->setValue(0, false);
    for (int i = 0; i < 3; ++i)
        viewer->renderFrame();
    sw->removeChild(nested.get());
    sw->insertChild(0, new osg::Group, false); // the cuboid keeps its place
    for (int i = 0; i < 11; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);
    setPathGraceFrames(DefaultPathGraceFrames);
    sw->removeChild(0u);
    sw->insertChild(0, nested.get(), true);
    viewer->renderFrame();
    viewer->renderFrame();
    ASSERT_EQ(getDeformationStatistics().cachedPaths, 3u);

    // Removed from the graph (the test still holds its nodes): gone at the next frame, grace
    // period or not, so that what is kept stays bounded by what the graph holds.
    sw->removeChild(nested.get());
    viewer->renderFrame();
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);

    // Hidden, then released while hidden: its paths go with its nodes.
    sw->insertChild(0, nested.get(), true);
    viewer->renderFrame();
    viewer->renderFrame();
    ASSERT_EQ(getDeformationStatistics().cachedPaths, 3u);
    sw->setValue(0, false);
    for (int i = 0; i < 3; ++i)
        viewer->renderFrame();
    sw->removeChild(nested.get());
    nested = nullptr;
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 1u);
}

// Issue 31, point 4: a frame's cost follows what it draws. Many paths hidden by a Switch are
// looked at by the frames' sweeps twice (in the first frame that misses them, and when their
// grace period ends), not in the frames between; within the grace period they are kept (and
// come back with no composition), after it they go.
TEST(ChurnGLTest, HiddenPathsCostTheSweepsNothingUntilTheirGraceEnds)
{
    RenderOptions options;
    options.width = options.height = 16;
    options.captureColor = false;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options);
    ASSERT_TRUE(viewer->valid());
    const unsigned int grace = 30;
    setPathGraceFrames(grace);
    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    osg::ref_ptr<osg::Group> hidden = new osg::Group;
    const unsigned int scenes = 20; // 2 paths each
    for (unsigned int i = 0; i < scenes; ++i)
        hidden->addChild(nestedScene().get());
    sw->addChild(hidden.get(), false);
    sw->addChild(nestedScene().get()); // always on: 2 paths culled in every frame
    viewer->setSceneData(sw.get());
    viewer->renderFrame();
    viewer->renderFrame();
    ASSERT_EQ(getDeformationStatistics().cachedPaths, 2u);

    // What the sweeps look at over 10 frames of the visible paths alone.
    resetDeformationStatistics();
    for (int i = 0; i < 10; ++i)
        viewer->renderFrame();
    const unsigned int visibleOnly = getDeformationStatistics().sweptPaths;

    // Seen in two frames, then hidden: after the sweep of the frame that first misses them,
    // 10 frames in which the hidden paths cost the sweeps nothing.
    sw->setValue(0, true);
    viewer->renderFrame();
    viewer->renderFrame();
    const unsigned int all = 2 * scenes + 2;
    ASSERT_EQ(getDeformationStatistics().cachedPaths, all);
    sw->setValue(0, false);
    viewer->renderFrame();
    viewer->renderFrame();
    viewer->renderFrame();
    resetDeformationStatistics();
    for (int i = 0; i < 10; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().sweptPaths, visibleOnly);
    EXPECT_EQ(getDeformationStatistics().cachedPaths, all);

    // To the end of the grace period (frames missed, those before the one that begins: 13 so
    // far): kept; shown again in the last frame of it, nothing composes.
    for (unsigned int i = 13; i < grace; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, all);
    sw->setValue(0, true);
    resetDeformationStatistics();
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().compositions, 0u);
    EXPECT_EQ(getDeformationStatistics().cachedPaths, all);

    // Hidden once more, beyond the grace period: gone (their memory with them), and looked at
    // once more in all, when they went.
    viewer->renderFrame();
    sw->setValue(0, false);
    for (unsigned int i = 0; i < grace + 1; ++i)
        viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, all);
    resetDeformationStatistics();
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().cachedPaths, 2u);
    EXPECT_GE(getDeformationStatistics().sweptPaths, 2 * scenes);
    // Shown again: composed again.
    sw->setValue(0, true);
    resetDeformationStatistics();
    viewer->renderFrame();
    EXPECT_EQ(getDeformationStatistics().compositions, scenes);
    EXPECT_EQ(getDeformationStatistics().cachedPaths, all);
    setPathGraceFrames(DefaultPathGraceFrames);
}
