// SPDX-License-Identifier: MIT
// Part 1 of osgtrilinear_bench_paper: the paper's experiment table (the helix example's scenes,
// static and animated, against linear transforms and the minimal shader) and its attachment
// case.
#include "PaperBenchmark.h"

#include "FigureScene.h"
#include "HelixScene.h"
#include "MinimalDeformGroup.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Grid>

#include <osg/MatrixTransform>
#include <osg/Switch>

#include <cmath>
#include <cstdio>
#include <functional>
#include <utility>

namespace paperbench
{

std::string g_renderer;

namespace
{

using namespace benchsupport;
namespace m = osgTrilinear::math;

void noteRenderer(osgTrilinear::HeadlessViewer& viewer)
{
    if (!g_renderer.empty() || !viewer.getContext())
        return;
    g_renderer = viewer.getContext()->describe();
    std::printf("headless: %s\n", g_renderer.c_str());
}

// Cycles a node through precomputed states, one per update traversal (the animation itself
// costs nothing: what is measured is what the scene graph does with the change).
class CycleCallback : public osg::NodeCallback
{
public:
    explicit CycleCallback(std::function<void(unsigned int)> step) : _step(std::move(step)) {}
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        _step(_frame++);
        traverse(node, nv);
    }

private:
    std::function<void(unsigned int)> _step;
    unsigned int _frame = 0;
};

// The variants of a row, children of the switch in this order: linear, trilinear (the helix
// example's scene), minimal, linear animated, trilinear animated, filtered.
struct RowScene
{
    helix::Layout layout;
    helix::Scene scene;
    osg::ref_ptr<osg::Group> linear;         ///< lit root, a MatrixTransform per sphere
    osg::ref_ptr<osg::Group> minimalContent; ///< the same MatrixTransforms, no lights
    osgTrilinear::RenderOptions options;
    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
};

// Linear: the same coloured geometries, each under a MatrixTransform at its sphere's place
// (the bounding cube of its cuboid), no deformation.
long addLinear(RowScene& s)
{
    long triangles = 0;
    s.linear = helix::createLitRoot();
    s.minimalContent = new osg::Group;
    for (int i = 0; i < s.layout.count; ++i)
    {
        osg::Node* geometry = s.scene.spheres[std::size_t(i)]->getChild(0);
        triangles += long(geometry->asGeometry()->getPrimitiveSet(0)->getNumIndices() / 3);
        const double r = s.layout.sphere;
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(
            osg::Matrixd::scale(r, r, r) * osg::Matrixd::translate(s.layout.centre(i)));
        mt->addChild(geometry);
        s.linear->addChild(mt.get());
        s.minimalContent->addChild(mt.get());
    }
    return triangles;
}

// The minimal shader (eight texelFetch, or one filtered fetch) over the linear transforms,
// with the global grid only.
osg::ref_ptr<osg::Group> minimalVariant(const RowScene& s, bool filtered)
{
    m::Grid bent;
    m::Grid::sample({s.layout.cells, s.layout.cells, 2 * s.layout.cells}, s.layout.box(),
                    helix::bendOf(s.layout), bent);
    osg::ref_ptr<osg::Group> root = helix::createLitRoot();
    osg::ref_ptr<osg::Group> group =
        makeMinimalDeformGroup(bent, *s.options.viewMatrix * projectionOf(s.options), filtered);
    group->addChild(s.minimalContent.get());
    root->addChild(group.get());
    return root;
}

// Animated: the global grid takes one of eight bends each frame (all its control points
// change); the linear counterpart turns a MatrixTransform above all the spheres.
void addAnimated(RowScene& s)
{
    std::vector<m::Grid> bends(8);
    for (int k = 0; k < 8; ++k)
    {
        helix::Layout l = s.layout;
        l.bend = s.layout.bend * (0.9 + 0.025 * k);
        m::Grid::sample({l.cells, l.cells, 2 * l.cells}, l.box(), helix::bendOf(l),
                        bends[std::size_t(k)]);
    }
    osg::ref_ptr<osg::Group> trilinearAnimated = new osg::Group;
    trilinearAnimated->addChild(s.scene.root.get());
    osgTrilinear::DeformationGrid* global = s.scene.global;
    trilinearAnimated->setUpdateCallback(new CycleCallback(
        [global, bends](unsigned int f) { global->setGrid(bends[f % bends.size()]); }));
    osg::ref_ptr<osg::Group> linearAnimated = helix::createLitRoot();
    osg::ref_ptr<osg::MatrixTransform> turn = new osg::MatrixTransform;
    for (unsigned int i = 1; i < s.linear->getNumChildren(); ++i)
        turn->addChild(s.linear->getChild(i));
    linearAnimated->addChild(turn.get());
    const osg::Vec3d centre = s.linear->getBound().center();
    turn->setUpdateCallback(new CycleCallback(
        [turn, centre](unsigned int f)
        {
            turn->setMatrix(osg::Matrixd::translate(-centre) *
                            osg::Matrixd::rotate(0.002 * (f % 8), osg::Vec3d(0, 0, 1)) *
                            osg::Matrixd::translate(centre));
        }));
    s.sw->addChild(linearAnimated.get());
    s.sw->addChild(trilinearAnimated.get());
}

} // namespace

RowResult runRow(const Config& cfg, const PaperRow& row)
{
    RowResult result;
    result.name = row.name;
    RowScene s;
    s.layout.count = std::max(1, int(std::lround(row.objects * cfg.scale)));
    s.layout.rings = row.rings;
    s.layout.segments = row.segments;
    s.layout.sphere = row.sphere;
    s.scene = helix::createScene(s.layout);
    result.objects = s.layout.count;
    result.triangles = addLinear(s);

    // The view of the helix example; fixed near/far around the bent helix.
    const osgTrilinear::RenderOptions helixOptions =
        helix::renderOptions(s.layout, cfg.width, cfg.height);
    s.options = fixedNearFarOptions(cfg.width, cfg.height, s.scene.root->getBound(),
                                    &*helixOptions.viewMatrix);
    s.options.fovy = helixOptions.fovy;
    s.options.clearColor = helixOptions.clearColor;

    s.sw->addChild(s.linear.get());
    s.sw->addChild(s.scene.root.get());
    s.sw->addChild(minimalVariant(s, false).get());
    addAnimated(s);
    s.sw->addChild(minimalVariant(s, true).get());

    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(s.options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        result.ok = false;
        return result;
    }
    noteRenderer(*viewer);
    enableStats(*viewer);
    viewer->setSceneData(s.sw.get());
    std::vector<Variant> vs(6);
    result.ok = runRounds(*viewer, s.sw.get(), vs, cfg.rounds, cfg.warmup, cfg.frames);
    result.linear = vs[0];
    result.trilinear = vs[1];
    result.minimal = vs[2];
    result.linearAnimated = vs[3];
    result.trilinearAnimated = vs[4];
    result.filtered = vs[5];
    releaseDefaultPrograms(*viewer);
    return result;
}

// The paper's attachment case: spheres attached to an animated, skinned host (the attachment
// example's figure), its pose changing every frame, against the same spheres under a
// MatrixTransform on the same animated figure (they do not follow the skin).
AttachResult runAttachRow(const Config& cfg)
{
    AttachResult result;
    figure::Options o;
    o.spheres = std::max(2, int(std::lround(185 * cfg.scale)));
    o.anchors = 16;
    result.spheres = o.spheres;
    figure::Figure attached = figure::makeFigure(o);
    figure::Figure plain = figure::makeFigure(o);
    osg::ref_ptr<osg::Node> chain = plain.attachment->getChild(0);
    plain.root->removeChild(plain.attachment.get());
    osg::ref_ptr<osg::MatrixTransform> placed =
        new osg::MatrixTransform(osg::Matrixd::translate(0.0, -1.5 * o.radius, 0.1 * o.height));
    placed->addChild(chain.get());
    plain.root->addChild(placed.get());

    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    for (figure::Figure* f : {&plain, &attached})
    {
        osg::ref_ptr<osg::Group> lit = helix::createLitRoot();
        lit->addChild(f->root.get());
        lit->setUpdateCallback(
            new CycleCallback([f](unsigned int frame) { f->pose(frame / 30.0); }));
        sw->addChild(lit.get());
    }
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(
        fixedNearFarOptions(cfg.width, cfg.height, sw->getBound()));
    if (!viewer->valid())
    {
        result.ok = false;
        return result;
    }
    enableStats(*viewer);
    viewer->setSceneData(sw.get());
    std::vector<Variant> vs(2);
    result.ok = runRounds(*viewer, sw.get(), vs, cfg.rounds, cfg.warmup, cfg.frames);
    result.linear = vs[0];
    result.attached = vs[1];
    releaseDefaultPrograms(*viewer);
    return result;
}

} // namespace paperbench
