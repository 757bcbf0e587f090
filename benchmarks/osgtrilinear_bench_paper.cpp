// The paper's experiments on this machine (llvmpipe), in one run:
//
// 1. The experiment table: the paper's three scenes, spheres (185 objects, 1.5M triangles),
//    helix (4617 objects, 164k triangles) and helix (2566 objects, 656k triangles), all built by
//    the helix example's scene (examples/osgtrilinear_helix/HelixScene.h: each sphere under its
//    own non-linear TrilinearTransform, all below one global bending DeformationGrid), scaled by
//    --scale (object count; the triangles per object stay the paper's). Frame rate with linear
//    transforms (a MatrixTransform per sphere, plain OSG), with the trilinear deformation (the
//    nodekit) and with a bare minimal trilinear shader (eight texelFetch and the polynomial, the
//    global grid only: the limit), cull time (the composition's home) apart from draw time.
// 2. The depth sweep: one mesh below a chain of 1, 4, 16, 32 nested non-linear DeformationGrids,
//    per-vertex cost of a frame against a naive CPU approach that deforms the vertices once per
//    hierarchy level per frame (math::Grid::evaluate batch per level).
//
// Writes a markdown table to stdout and to <out>/paper_table.md, and a PNG bar chart of the
// depth sweep to <out>/paper_depth.png. Not a test: run it in Release. --quick is what the smoke
// test runs.
#include "FigureScene.h"
#include "HelixScene.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Headless>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Grid>

#include <osg/Geometry>
#include <osg/Image>
#include <osg/MatrixTransform>
#include <osg/Program>
#include <osg/Shader>
#include <osg/Stats>
#include <osg/Switch>
#include <osg/Texture3D>
#include <osg/Uniform>
#include <osgDB/FileUtils>
#include <osgUtil/CullVisitor>

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "MinimalTrilinearShader.h"

namespace
{

using benchsupport::makeMinimalDeformGroup;

using Clock = std::chrono::steady_clock;
namespace m = osgTrilinear::math;

struct Config
{
    bool quick = false;
    double scale = 1.0; // the paper's sizes: about 20-30 s here; --scale 0.1 for a quicker run
    int width = 640, height = 480;
    int rounds = 4, frames = 5, warmup = 1;
    int sweepRings = 160, sweepSegments = 320; // ~51k vertices, ~102k triangles
    std::vector<int> depths{1, 4, 16, 32};
    int cpuRepeats = 7;
    std::string out = ".";
};

bool g_failed = false;
std::string g_markdown;

// printf to stdout and into the markdown file.
void emit(const char* format, ...)
{
    char buffer[4096];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buffer, sizeof(buffer), format, args);
    va_end(args);
    std::fputs(buffer, stdout);
    g_markdown += buffer;
}

double median(std::vector<double> v)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ms(Clock::time_point a, Clock::time_point b)
{
    return std::chrono::duration<double, std::milli>(b - a).count();
}

// ------------------------------------------------------------------------------------------
// Frame timing (as in osgtrilinear_bench_render): wall clock of renderFrame() (update, cull,
// draw, glFinish), cull and draw from the camera stats.

struct Variant
{
    std::vector<double> wall, cull, draw;
    double firstCull = 0.0, firstWall = 0.0;
    unsigned int firstCompositions = 0;
    unsigned int timedCompositions = 0, timedUploads = 0; ///< summed over the timed frames
    bool seen = false;
};

// The backend and GL renderer of the first viewer, for the table's header.
std::string g_renderer;

void noteRenderer(osgTrilinear::HeadlessViewer& viewer)
{
    if (!g_renderer.empty() || !viewer.getContext())
        return;
    g_renderer = viewer.getContext()->describe();
    std::printf("headless: %s\n", g_renderer.c_str());
}

void enableStats(osgTrilinear::HeadlessViewer& viewer)
{
    osg::Stats* stats = viewer.getCamera()->getStats();
    stats->collectStats("rendering", true);
    stats->collectStats("scene", true);
}

void renderTimed(osgTrilinear::HeadlessViewer& viewer, double& wall, double& cull, double& draw)
{
    const Clock::time_point t0 = Clock::now();
    const osgTrilinear::FrameCapture capture = viewer.renderFrame();
    wall = ms(t0, Clock::now());
    if (!capture.drawn)
        g_failed = true;
    const unsigned int frame = viewer.getViewer()->getFrameStamp()->getFrameNumber();
    osg::Stats* stats = viewer.getCamera()->getStats();
    double v = 0.0;
    cull = stats->getAttribute(frame, "Cull traversal time taken", v) ? 1000.0 * v : 0.0;
    draw = stats->getAttribute(frame, "Draw traversal time taken", v) ? 1000.0 * v : 0.0;
}

// Shows child `index`, warm-up frames (the variant's very first one recorded with the
// compositions it made), then timed frames.
void runVariant(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw, unsigned int index,
                Variant& v, int warmup, int frames)
{
    sw->setSingleChildOn(index);
    double wall, cull, draw;
    for (int i = 0; i < warmup; ++i)
    {
        osgTrilinear::resetDeformationStatistics();
        renderTimed(viewer, wall, cull, draw);
        if (!v.seen)
        {
            v.seen = true;
            v.firstCull = cull;
            v.firstWall = wall;
            v.firstCompositions = osgTrilinear::getDeformationStatistics().compositions;
        }
    }
    for (int i = 0; i < frames; ++i)
    {
        osgTrilinear::resetDeformationStatistics();
        renderTimed(viewer, wall, cull, draw);
        const osgTrilinear::DeformationStatistics stats = osgTrilinear::getDeformationStatistics();
        v.timedCompositions += stats.compositions;
        v.timedUploads += stats.uploads;
        v.wall.push_back(wall);
        v.cull.push_back(cull);
        v.draw.push_back(draw);
    }
}

// Interleaved rounds over all children of the switch, order rotated each round.
void runRounds(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw, std::vector<Variant>& vs,
               const Config& cfg)
{
    for (int round = 0; round < cfg.rounds; ++round)
        for (std::size_t k = 0; k < vs.size(); ++k)
        {
            const std::size_t index = (k + std::size_t(round)) % vs.size();
            runVariant(viewer, sw, unsigned(index), vs[index], cfg.warmup, cfg.frames);
        }
}

double fpsOf(const Variant& v)
{
    const double med = median(v.wall);
    return med > 0.0 ? 1000.0 / med : 0.0;
}

// The default programs belong to the nodekit, not the scene: release them for this context.
void releaseDefaultPrograms(osgTrilinear::HeadlessViewer& viewer)
{
    osg::GraphicsContext* gc = viewer.getCamera()->getGraphicsContext();
    if (!gc || !gc->getState())
        return;
    for (osgTrilinear::DeformationNode::EvaluationMode mode :
         {osgTrilinear::DeformationNode::PRECISE, osgTrilinear::DeformationNode::HARDWARE})
        osgTrilinear::getDefaultProgram(mode)->releaseGLObjects(gc->getState());
}

// Fixed near/far and the view of a bound (the minimal shader's group computes no near/far).
osgTrilinear::RenderOptions fixedOptions(const Config& cfg, const osg::BoundingSphere& bound,
                                         const osg::Matrixd* view = nullptr)
{
    osgTrilinear::RenderOptions options;
    options.width = cfg.width;
    options.height = cfg.height;
    options.captureColor = false; // the final draw callback does glFinish() instead
    options.computeNearFar = false;
    const double aspect = double(cfg.width) / double(cfg.height);
    const osg::Matrixd v =
        view ? *view
             : osgTrilinear::HeadlessViewer::computeHomeViewMatrix(
                   bound, osg::Matrixd::perspective(options.fovy, aspect, 1.0, 1000.0));
    const double dist = (bound.center() * v).length();
    options.zNear = std::max(0.1, dist - 2.5 * bound.radius());
    options.zFar = dist + 2.5 * bound.radius();
    options.viewMatrix = v;
    return options;
}

osg::Matrixd projectionOf(const osgTrilinear::RenderOptions& o)
{
    return osg::Matrixd::perspective(o.fovy, double(o.width) / double(o.height), o.zNear, o.zFar);
}

// ------------------------------------------------------------------------------------------
// Part 1: the experiment table.

struct PaperRow
{
    const char* name;
    int objects;   ///< the paper's
    int triangles; ///< the paper's
    int rings, segments;
    double sphere; ///< radius of a sphere in the helix layout
};

struct RowResult
{
    std::string name;
    int objects = 0;
    long triangles = 0;
    Variant linear, trilinear, minimal;
    Variant linearAnimated, trilinearAnimated; ///< the top node changes every frame
    Variant filtered;                          ///< the minimal shader with one filtered fetch
};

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

RowResult runRow(const Config& cfg, const PaperRow& row)
{
    RowResult result;
    result.name = row.name;
    helix::Layout layout;
    layout.count = std::max(1, int(std::lround(row.objects * cfg.scale)));
    layout.rings = row.rings;
    layout.segments = row.segments;
    layout.sphere = row.sphere;
    helix::Scene scene = helix::createScene(layout);
    result.objects = layout.count;
    long triangles = 0;

    // Linear: the same coloured geometries, each under a MatrixTransform at its sphere's place
    // (the bounding cube of its cuboid), no deformation.
    osg::ref_ptr<osg::Group> linear = helix::createLitRoot();
    osg::ref_ptr<osg::Group> minimalContent = new osg::Group;
    for (int i = 0; i < layout.count; ++i)
    {
        osg::Node* geometry = scene.spheres[std::size_t(i)]->getChild(0);
        triangles += long(geometry->asGeometry()->getPrimitiveSet(0)->getNumIndices() / 3);
        const double r = layout.sphere;
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(
            osg::Matrixd::scale(r, r, r) * osg::Matrixd::translate(layout.centre(i)));
        mt->addChild(geometry);
        linear->addChild(mt.get());
        minimalContent->addChild(mt.get());
    }
    result.triangles = triangles;

    // The view of the helix example; fixed near/far around the bent helix.
    const osgTrilinear::RenderOptions helixOptions =
        helix::renderOptions(layout, cfg.width, cfg.height);
    osgTrilinear::RenderOptions options =
        fixedOptions(cfg, scene.root->getBound(), &*helixOptions.viewMatrix);
    options.fovy = helixOptions.fovy;
    options.clearColor = helixOptions.clearColor;

    m::Grid bent;
    m::Grid::sample({layout.cells, layout.cells, 2 * layout.cells}, layout.box(),
                    helix::bendOf(layout), bent);
    osg::ref_ptr<osg::Group> minimal = helix::createLitRoot();
    osg::ref_ptr<osg::Group> minimalGroup =
        makeMinimalDeformGroup(bent, *options.viewMatrix * projectionOf(options));
    minimalGroup->addChild(minimalContent.get());
    minimal->addChild(minimalGroup.get());
    osg::ref_ptr<osg::Group> filtered = helix::createLitRoot();
    osg::ref_ptr<osg::Group> filteredGroup =
        makeMinimalDeformGroup(bent, *options.viewMatrix * projectionOf(options), true);
    filteredGroup->addChild(minimalContent.get());
    filtered->addChild(filteredGroup.get());

    // Animated: the global grid takes one of eight bends each frame (all its control points
    // change); the linear counterpart turns a MatrixTransform above all the spheres.
    std::vector<m::Grid> bends(8);
    for (int k = 0; k < 8; ++k)
    {
        helix::Layout l = layout;
        l.bend = layout.bend * (0.9 + 0.025 * k);
        m::Grid::sample({l.cells, l.cells, 2 * l.cells}, l.box(), helix::bendOf(l),
                        bends[std::size_t(k)]);
    }
    osg::ref_ptr<osg::Group> trilinearAnimated = new osg::Group;
    trilinearAnimated->addChild(scene.root.get());
    osgTrilinear::DeformationGrid* global = scene.global;
    trilinearAnimated->setUpdateCallback(new CycleCallback(
        [global, bends](unsigned int f) { global->setGrid(bends[f % bends.size()]); }));
    osg::ref_ptr<osg::Group> linearAnimated = helix::createLitRoot();
    osg::ref_ptr<osg::MatrixTransform> turn = new osg::MatrixTransform;
    for (unsigned int i = 1; i < linear->getNumChildren(); ++i)
        turn->addChild(linear->getChild(i));
    linearAnimated->addChild(turn.get());
    const osg::Vec3d centre = linear->getBound().center();
    turn->setUpdateCallback(new CycleCallback(
        [turn, centre](unsigned int f)
        {
            turn->setMatrix(osg::Matrixd::translate(-centre) *
                            osg::Matrixd::rotate(0.002 * (f % 8), osg::Vec3d(0, 0, 1)) *
                            osg::Matrixd::translate(centre));
        }));

    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    sw->addChild(linear.get());
    sw->addChild(scene.root.get());
    sw->addChild(minimal.get());
    sw->addChild(linearAnimated.get());
    sw->addChild(trilinearAnimated.get());
    sw->addChild(filtered.get());

    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        g_failed = true;
        return result;
    }
    noteRenderer(*viewer);
    enableStats(*viewer);
    viewer->setSceneData(sw.get());
    std::vector<Variant> vs(6);
    runRounds(*viewer, sw.get(), vs, cfg);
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
struct AttachResult
{
    int spheres = 0;
    Variant linear, attached;
};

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
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(fixedOptions(cfg, sw->getBound()));
    if (!viewer->valid())
    {
        g_failed = true;
        return result;
    }
    enableStats(*viewer);
    viewer->setSceneData(sw.get());
    std::vector<Variant> vs(2);
    runRounds(*viewer, sw.get(), vs, cfg);
    result.linear = vs[0];
    result.attached = vs[1];
    releaseDefaultPrograms(*viewer);
    return result;
}

// ------------------------------------------------------------------------------------------
// Part 2: the depth sweep.

// A unit sphere with normals, 32-bit indices (more than 65k vertices), in a VBO.
osg::ref_ptr<osg::Geometry> makeMesh(int rings, int segments)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= segments; ++s)
        {
            const double theta = osg::PI * r / rings, phi = 2.0 * osg::PI * s / segments;
            v->push_back(osg::Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                   std::cos(theta)));
        }
    osg::ref_ptr<osg::DrawElementsUInt> triangles = new osg::DrawElementsUInt(GL_TRIANGLES);
    const unsigned int row = unsigned(segments) + 1;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
        {
            const unsigned int a = unsigned(r) * row + unsigned(s), b = a + 1, c = a + row,
                               d = c + 1;
            for (unsigned int k : {a, c, b, b, c, d})
                triangles->push_back(k);
        }
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setVertexArray(v.get());
    g->setNormalArray(v.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(triangles.get());
    g->setUseDisplayList(false);
    g->setUseVertexBufferObjects(true);
    return g;
}

struct DepthResult
{
    int depth = 0;
    Variant gpu;
    double cpuMs = 0.0; ///< the naive CPU deformation of all levels, one frame (best of N)
};

struct Sweep
{
    unsigned int vertices = 0, triangles = 0;
    Variant linear;
    std::vector<DepthResult> rows;
};

// Level k of the chain: a twist about z on 4x4x4 cells, alternating in sign (non-linear).
m::Grid levelGrid(int k, const m::Box& box)
{
    m::Grid g;
    m::Grid::sample(m::IVec3(4), box, m::twist(box, m::Axis::Z, (k % 2) ? -0.3 : 0.4), g);
    return g;
}

Sweep runSweep(const Config& cfg)
{
    Sweep sweep;
    osg::ref_ptr<osg::Geometry> mesh = makeMesh(cfg.sweepRings, cfg.sweepSegments);
    const osg::Vec3Array* v = static_cast<const osg::Vec3Array*>(mesh->getVertexArray());
    sweep.vertices = v->size();
    sweep.triangles = mesh->getPrimitiveSet(0)->getNumIndices() / 3;
    const m::Box box(m::Vec3(-1.2), m::Vec3(1.2));

    osg::ref_ptr<osg::Switch> sw = osg::ref_ptr<osg::Switch>(new osg::Switch);
    osg::ref_ptr<osg::Group> lit = helix::createLitRoot();
    lit->addChild(sw.get());
    osg::ref_ptr<osg::MatrixTransform> linear = new osg::MatrixTransform;
    linear->addChild(mesh.get());
    sw->addChild(linear.get());
    for (int depth : cfg.depths)
    {
        osg::ref_ptr<osg::Group> top = new osg::Group;
        osg::Group* parent = top.get();
        for (int k = 0; k < depth; ++k)
        {
            osg::ref_ptr<osgTrilinear::DeformationGrid> d = new osgTrilinear::DeformationGrid;
            d->setGrid(levelGrid(k, box));
            parent->addChild(d.get());
            parent = d.get();
        }
        parent->addChild(mesh.get());
        sw->addChild(top.get());
        DepthResult r;
        r.depth = depth;
        sweep.rows.push_back(r);
    }

    const osgTrilinear::RenderOptions options =
        fixedOptions(cfg, osg::BoundingSphere(osg::Vec3(), 1.6f));
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        g_failed = true;
        return sweep;
    }
    enableStats(*viewer);
    viewer->setSceneData(lit.get());
    std::vector<Variant> vs(1 + sweep.rows.size());
    runRounds(*viewer, sw.get(), vs, cfg);
    sweep.linear = vs[0];
    for (std::size_t i = 0; i < sweep.rows.size(); ++i)
        sweep.rows[i].gpu = vs[i + 1];
    releaseDefaultPrograms(*viewer);

    // The naive CPU approach: every frame, the vertices through each level's grid, innermost
    // first, one Grid::evaluate batch per level.
    std::vector<m::Vec3> source(v->size()), a(v->size()), b(v->size());
    for (std::size_t i = 0; i < v->size(); ++i)
        source[i] = m::Vec3((*v)[i].x(), (*v)[i].y(), (*v)[i].z());
    double checksum = 0.0;
    for (DepthResult& r : sweep.rows)
    {
        std::vector<m::Grid> levels;
        for (int k = 0; k < r.depth; ++k)
            levels.push_back(levelGrid(k, box));
        std::vector<double> times;
        for (int rep = 0; rep < cfg.cpuRepeats; ++rep)
        {
            const Clock::time_point t0 = Clock::now();
            const m::Vec3* in = source.data();
            for (int k = r.depth - 1; k >= 0; --k)
            {
                levels[std::size_t(k)].evaluate(in, a.data(), a.size());
                std::swap(a, b);
                in = b.data();
            }
            times.push_back(ms(t0, Clock::now()));
            checksum += b[b.size() / 2].x;
        }
        // The best of the repeats: the naive approach's own cost without other processes' noise.
        r.cpuMs = *std::min_element(times.begin(), times.end());
    }
    if (!std::isfinite(checksum))
        std::fprintf(stderr, "warning: the CPU deformation is not finite\n");
    return sweep;
}

// ------------------------------------------------------------------------------------------
// The chart: grouped bars (our frame, naive frame = linear frame + CPU deformation) of ns per
// vertex by depth, linear scale, drawn
// into an osg::Image pixel by pixel.

void fillRect(osg::Image& img, int x0, int y0, int x1, int y1, const unsigned char c[3])
{
    x0 = std::max(0, x0);
    y0 = std::max(0, y0);
    x1 = std::min(img.s(), x1);
    y1 = std::min(img.t(), y1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
        {
            unsigned char* p = img.data(x, y);
            p[0] = c[0];
            p[1] = c[1];
            p[2] = c[2];
            p[3] = 255;
        }
}

bool writeChart(const Sweep& sweep, const std::string& path)
{
    const int w = 640, h = 400, left = 50, right = 20, bottom = 40, top = 30;
    osg::ref_ptr<osg::Image> img = new osg::Image;
    img->allocateImage(w, h, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    const unsigned char white[3] = {255, 255, 255}, axis[3] = {40, 40, 40},
                        grid[3] = {215, 215, 215}, gpu[3] = {40, 110, 200}, cpu[3] = {220, 90, 40},
                        lin[3] = {60, 160, 60};
    fillRect(*img, 0, 0, w, h, white);
    const double n = std::max(1u, sweep.vertices);
    double maxNs = 1e-9;
    for (const DepthResult& r : sweep.rows)
        maxNs = std::max(
            {maxNs, median(r.gpu.wall) * 1e6 / n, (median(sweep.linear.wall) + r.cpuMs) * 1e6 / n});
    // A round top of the scale: 1, 2 or 5 times a power of ten, ten horizontal grid lines.
    const double p10 = std::pow(10.0, std::floor(std::log10(maxNs)));
    const double top10 = maxNs <= p10       ? p10
                         : maxNs <= 2 * p10 ? 2 * p10
                         : maxNs <= 5 * p10 ? 5 * p10
                                            : 10 * p10;
    const int plotH = h - bottom - top, plotW = w - left - right;
    // Image rows are bottom first (OSG), so y grows upwards.
    for (int g = 0; g <= 10; ++g)
        fillRect(*img, left, bottom + plotH * g / 10, w - right, bottom + plotH * g / 10 + 1, grid);
    const double linearNs = median(sweep.linear.wall) * 1e6 / n;
    const int linearY = bottom + int(plotH * std::min(1.0, linearNs / top10));
    const std::size_t groups = sweep.rows.size();
    const int groupW = plotW / int(std::max<std::size_t>(1, groups));
    for (std::size_t i = 0; i < groups; ++i)
    {
        const DepthResult& r = sweep.rows[i];
        const int x = left + int(i) * groupW + groupW / 6, barW = groupW / 3;
        const int gpuH = int(plotH * std::min(1.0, median(r.gpu.wall) * 1e6 / n / top10));
        const int cpuH =
            int(plotH * std::min(1.0, (median(sweep.linear.wall) + r.cpuMs) * 1e6 / n / top10));
        fillRect(*img, x, bottom, x + barW, bottom + std::max(1, gpuH), gpu);
        fillRect(*img, x + barW, bottom, x + 2 * barW, bottom + std::max(1, cpuH), cpu);
        // Depth marks under each group: one tick per nested level, up to 32.
        for (int k = 0; k < r.depth; ++k)
            fillRect(*img, x + k * 2 * barW / 32, bottom - 12, x + k * 2 * barW / 32 + 1,
                     bottom - 4, axis);
    }
    // The linear frame as a dashed line.
    for (int x = left; x < w - right; x += 8)
        fillRect(*img, x, linearY, x + 4, linearY + 2, lin);
    fillRect(*img, left - 1, bottom, left + 1, h - top, axis);
    fillRect(*img, left, bottom - 1, w - right, bottom + 1, axis);
    // Legend squares (top left): GPU, CPU, linear.
    fillRect(*img, left + 10, h - 22, left + 22, h - 10, gpu);
    fillRect(*img, left + 40, h - 22, left + 52, h - 10, cpu);
    fillRect(*img, left + 70, h - 17, left + 82, h - 15, lin);
    return osgTrilinear::writePNG(img.get(), path);
}

// ------------------------------------------------------------------------------------------

void usage()
{
    std::printf("usage: osgtrilinear_bench_paper [--quick] [--scale S] [--out DIR] [--rounds N]\n"
                "  [--frames N] [--size W H] [--sweep-mesh RINGS SEGMENTS]\n");
}

} // namespace

int main(int argc, char** argv)
{
    // docs/PLATFORM.md: keep llvmpipe's large per-frame buffers mapped, before the first frame.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    mallopt(M_TOP_PAD, 64 << 20);

    Config cfg;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        auto next = [&](int& out)
        {
            if (i + 1 >= argc)
                return false;
            out = std::atoi(argv[++i]);
            return out > 0;
        };
        bool ok = true;
        if (a == "--quick")
        {
            cfg.quick = true;
            cfg.scale = 0.01;
            cfg.width = 160;
            cfg.height = 120;
            cfg.rounds = 1;
            cfg.frames = 1;
            cfg.sweepRings = 16;
            cfg.sweepSegments = 32;
            cfg.depths = {1, 4};
            cfg.cpuRepeats = 1;
        }
        else if (a == "--scale" && i + 1 < argc)
        {
            cfg.scale = std::atof(argv[++i]);
            ok = cfg.scale > 0.0 && cfg.scale <= 1.0;
        }
        else if (a == "--out" && i + 1 < argc)
            cfg.out = argv[++i];
        else if (a == "--rounds")
            ok = next(cfg.rounds);
        else if (a == "--frames")
            ok = next(cfg.frames);
        else if (a == "--size")
            ok = next(cfg.width) && next(cfg.height);
        else if (a == "--sweep-mesh")
            ok = next(cfg.sweepRings) && next(cfg.sweepSegments);
        else if (a == "--help" || a == "-h")
        {
            usage();
            return 0;
        }
        else
            ok = false;
        if (!ok)
        {
            std::fprintf(stderr, "bad argument: %s\n", a.c_str());
            usage();
            return 2;
        }
    }
    if (!osgDB::makeDirectory(cfg.out))
    {
        std::fprintf(stderr, "error: cannot create %s\n", cfg.out.c_str());
        return 1;
    }
    const Clock::time_point start = Clock::now();

    // The paper's rows; tessellations that give its triangles per object (2 * rings * segments).
    const PaperRow rows[] = {{"spheres", 185, 1500000, 64, 63, 0.5},
                             {"helix", 4617, 164000, 3, 6, 0.5},
                             {"helix", 2566, 656000, 8, 16, 0.5}};
    std::vector<RowResult> results;
    for (const PaperRow& row : rows)
        results.push_back(runRow(cfg, row));
    const AttachResult attach = runAttachRow(cfg);
    const Sweep sweep = runSweep(cfg);

    emit("# osgTrilinear: the paper's experiments on this machine%s\n\n",
         cfg.quick ? " (--quick)" : "");
    emit("Headless %s; SingleThreaded, viewport %dx%d, fixed near/far, malloc "
         "M_MMAP_THRESHOLD 32 MiB / M_TRIM_THRESHOLD 1 GiB / M_TOP_PAD 64 MiB. **Scale %.3g**: "
         "every scene has %.3g times the paper's objects (and so triangles); the triangles per "
         "object are the paper's. %d rounds, variants interleaved, %d warm-up + %d timed frames "
         "per variant per round, medians. Frame = wall clock of one viewer frame (update, cull, "
         "draw, glFinish); cull and draw from osgViewer's camera stats.\n\n",
         g_renderer.c_str(), cfg.width, cfg.height, cfg.scale, cfg.scale, cfg.rounds, cfg.warmup,
         cfg.frames);
    emit("## The experiment table\n\n");
    emit("Scenes: the helix example (HelixScene.h): each sphere under its own non-linear "
         "TrilinearTransform, all below one global bending DeformationGrid (the 'spheres' row is "
         "the same layout with the paper's count of highly tessellated spheres; the paper attached "
         "them to "
         "an animated model). Linear = a MatrixTransform per sphere, plain OSG. Minimal = a bare "
         "trilinear shader (eight texelFetch and the polynomial, the global grid only) over the "
         "linear transforms: the limit of any implementation here.\n\n");
    emit("| scene | paper objects | paper triangles | objects | triangles | fps linear | fps "
         "trilinear | ratio | fps minimal | minimal / linear | trilinear / minimal | cull ms "
         "linear | cull ms trilinear | first-frame cull ms (composition) | compositions | draw "
         "ms linear | draw ms trilinear |\n");
    emit("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (std::size_t i = 0; i < results.size(); ++i)
    {
        const RowResult& r = results[i];
        const double fl = fpsOf(r.linear), ft = fpsOf(r.trilinear), fm = fpsOf(r.minimal);
        emit("| %s | %d | %d | %d | %ld | %.1f | %.1f | %.3f | %.1f | %.3f | %.3f | %.2f | %.2f | "
             "%.2f | %u | %.2f | %.2f |\n",
             r.name.c_str(), rows[i].objects, rows[i].triangles, r.objects, r.triangles, fl, ft,
             fl > 0 ? ft / fl : 0.0, fm, fl > 0 ? fm / fl : 0.0, fm > 0 ? ft / fm : 0.0,
             median(r.linear.cull), median(r.trilinear.cull), r.trilinear.firstCull,
             r.trilinear.firstCompositions, median(r.linear.draw), median(r.trilinear.draw));
    }
    emit("\nThe paper's ratio (trilinear / linear) is 0.75-0.80. Goal: trilinear / minimal >= "
         "0.95 on every row.\n\n");
    emit("Minimal with one filtered fetch (the paper's evaluation) instead of eight texelFetch: ");
    for (const RowResult& r : results)
        emit("%s %d: %.1f fps, %.3f of linear, %.3f of the eight-fetch minimal; ", r.name.c_str(),
             r.objects, fpsOf(r.filtered),
             fpsOf(r.linear) > 0 ? fpsOf(r.filtered) / fpsOf(r.linear) : 0.0,
             fpsOf(r.minimal) > 0 ? fpsOf(r.filtered) / fpsOf(r.minimal) : 0.0);
    emit("\n\n### Animated\n\n");
    emit("The global grid takes one of eight precomputed bends every frame (every control point "
         "moves); the linear counterpart turns one MatrixTransform above all the spheres every "
         "frame. First frame: the trilinear variant's very first frame (compositions, StateSets, "
         "shader compilation), per deformed object.\n\n");
    emit("| scene | objects | fps linear animated | fps trilinear animated | animated ratio | "
         "trilinear animated / static | cull ms linear animated | cull ms trilinear animated | "
         "cull animated / linear animated | compositions per animated frame | uploads per "
         "animated frame | first-frame cull us / object |\n");
    emit("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const RowResult& r : results)
    {
        const double fla = fpsOf(r.linearAnimated), fta = fpsOf(r.trilinearAnimated),
                     ft = fpsOf(r.trilinear);
        const double frames = std::max<std::size_t>(1, r.trilinearAnimated.wall.size());
        const double cla = median(r.linearAnimated.cull), cta = median(r.trilinearAnimated.cull);
        emit("| %s | %d | %.1f | %.1f | %.3f | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n",
             r.name.c_str(), r.objects, fla, fta, fla > 0 ? fta / fla : 0.0,
             ft > 0 ? (1000.0 / fta) / (1000.0 / ft) : 0.0, cla, cta, cla > 0 ? cta / cla : 0.0,
             r.trilinearAnimated.timedCompositions / frames,
             r.trilinearAnimated.timedUploads / frames,
             r.objects > 0 ? 1000.0 * r.trilinear.firstCull / r.objects : 0.0);
    }
    emit("\nGoals: animated / static frame time <= 1.15; compositions per animated frame 0; "
         "first-frame cull <= 20 us per object (helix 4617).\n\n");
    {
        const double fl = fpsOf(attach.linear), fa = fpsOf(attach.attached);
        emit("Attachment (the paper's case): %d spheres along the back of the attachment "
             "example's skinned figure, its pose changing every frame: fps with the spheres under "
             "a MatrixTransform %.1f, attached (one Attachment on the animated host) %.1f, ratio "
             "%.3f; cull %.2f / %.2f ms; compositions per frame %.2f, uploads per frame %.2f.\n\n",
             attach.spheres, fl, fa, fl > 0 ? fa / fl : 0.0, median(attach.linear.cull),
             median(attach.attached.cull),
             double(attach.attached.timedCompositions) /
                 double(std::max<std::size_t>(1, attach.attached.wall.size())),
             double(attach.attached.timedUploads) /
                 double(std::max<std::size_t>(1, attach.attached.wall.size())));
    }

    emit("## Depth sweep: nested non-linear deformations\n\n");
    emit("One unit sphere mesh (%u vertices, %u triangles) below a chain of N nested "
         "DeformationGrids (twists about z of +0.4/-0.3 rad alternating, 4x4x4 cells each). GPU: "
         "the nodekit composes the chain during cull into one grid, the vertex shader evaluates it "
         "once per vertex. Naive CPU: every frame, the vertices through each level's grid "
         "(math::Grid::evaluate batch, innermost first), N passes over the mesh, best of %d runs; "
         "its time does not include the upload and the draw. Linear frame (MatrixTransform, no "
         "deformation): %.2f "
         "ms.\n\n",
         sweep.vertices, sweep.triangles, cfg.cpuRepeats, median(sweep.linear.wall));
    emit("| depth | GPU frame ms | GPU ns/vertex | GPU / depth 1 | cull ms | first-frame cull ms "
         "(composition) | CPU naive ms | CPU ns/vertex | CPU / depth 1 | naive frame ms (linear + "
         "CPU) "
         "| naive frame ns/vertex |\n");
    emit("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    const double nv = std::max(1u, sweep.vertices);
    const double gpu1 = sweep.rows.empty() ? 0.0 : median(sweep.rows[0].gpu.wall);
    const double cpu1 = sweep.rows.empty() ? 0.0 : sweep.rows[0].cpuMs;
    for (const DepthResult& r : sweep.rows)
    {
        const double g = median(r.gpu.wall);
        const double naive = median(sweep.linear.wall) + r.cpuMs;
        emit("| %d | %.2f | %.1f | %.3f | %.3f | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f |\n",
             r.depth, g, g * 1e6 / nv, gpu1 > 0 ? g / gpu1 : 0.0, median(r.gpu.cull),
             r.gpu.firstCull, r.cpuMs, r.cpuMs * 1e6 / nv, cpu1 > 0 ? r.cpuMs / cpu1 : 0.0, naive,
             naive * 1e6 / nv);
    }
    if (!sweep.rows.empty())
    {
        const double g = median(sweep.rows.back().gpu.wall);
        emit("\nGoal: GPU per-vertex cost at depth %d within 1.1x of depth 1: %.3f, %s.\n",
             sweep.rows.back().depth, gpu1 > 0 ? g / gpu1 : 0.0,
             gpu1 > 0 && g / gpu1 <= 1.1 ? "met" : "NOT met");
    }
    const std::string chart = cfg.out + "/paper_depth.png";
    const bool chartOk = writeChart(sweep, chart);
    emit("\nChart: %s (bars per depth 1, 4, 16, 32 left to right, ticks = levels: blue = our "
         "frame ns/vertex, orange = naive frame ns/vertex (linear frame + CPU deformation), green "
         "dashes = linear frame).\n\n",
         chart.c_str());
    emit("Total run time: %.1f s.\n", ms(start, Clock::now()) / 1000.0);

    const std::string table = cfg.out + "/paper_table.md";
    if (FILE* f = std::fopen(table.c_str(), "w"))
    {
        std::fputs(g_markdown.c_str(), f);
        std::fclose(f);
    }
    else
    {
        std::fprintf(stderr, "error: cannot write %s\n", table.c_str());
        return 1;
    }
    if (!chartOk)
    {
        std::fprintf(stderr, "error: cannot write %s\n", chart.c_str());
        return 1;
    }
    if (g_failed)
    {
        std::fprintf(stderr, "error: some frames were not drawn\n");
        return 1;
    }
    return 0;
}
