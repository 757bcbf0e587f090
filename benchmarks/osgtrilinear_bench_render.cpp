// Rendering benchmarks of the nodekit on the headless renderer (llvmpipe), in one run:
//
// 1. Frame time of a ~300k-triangle lit scene under linear transforms (MatrixTransform), under one
//    non-linear DeformationGrid with the default PRECISE program, and under a bare minimal
//    trilinear vertex shader that this program sets up itself (eight texelFetch and the
//    polynomial, position only): the limit of what any implementation can reach here. The same
//    with GL_LIGHTING OFF shows what the lighting emulation costs. Variants are interleaved
//    over several rounds; medians are reported.
// 2. Cull time of a helix of small spheres, each under its own transform (MatrixTransform,
//    linear TrilinearTransform, non-linear TrilinearTransform) below one global non-linear
//    DeformationGrid, against plain MatrixTransforms; taken from osgViewer's camera stats
//    ("Cull traversal time taken"), with the composition time per object.
//
// Not a test: run it in Release. --quick (a few frames, small scenes) is what the smoke test runs.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Headless>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/math/Deformations>

#include <osg/Geometry>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Program>
#include <osg/Shader>
#include <osg/Stats>
#include <osg/Switch>
#include <osg/Texture3D>
#include <osg/Uniform>
#include <osgUtil/CullVisitor>

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "MinimalTrilinearShader.h"

namespace
{

using benchsupport::makeMinimalDeformGroup;

using Clock = std::chrono::steady_clock;
constexpr double Pi = 3.14159265358979323846;

struct Config
{
    bool quick = false;
    bool runFrame = true;
    bool runCull = true;
    // Part 1: a grid of gridX x gridZ spheres of rings x segments.
    int gridX = 4, gridZ = 4;
    int rings = 96, segments = 100;
    int frameWidth = 640, frameHeight = 480;
    int frameRounds = 5, framesPerRound = 10, warmupFrames = 2;
    // Part 2: a helix of helixCount spheres.
    int helixCount = 2500;
    int helixRings = 6, helixSegments = 8;
    int cullWidth = 320, cullHeight = 240;
    int cullRounds = 5, cullFramesPerRound = 10;
};

double median(std::vector<double> v)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double q)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const double pos = q * double(v.size() - 1);
    const std::size_t i = std::size_t(pos);
    const double f = pos - double(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

// A unit sphere of rings x segments quads (poles as single triangles), with normals, in a VBO.
osg::ref_ptr<osg::Geometry> makeSphere(int rings, int segments)
{
    osg::ref_ptr<osg::Vec3Array> vertices = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array;
    for (int r = 0; r <= rings; ++r)
    {
        const double theta = Pi * double(r) / double(rings);
        for (int s = 0; s <= segments; ++s)
        {
            const double phi = 2.0 * Pi * double(s) / double(segments);
            const osg::Vec3 n(float(std::sin(theta) * std::cos(phi)),
                              float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
            vertices->push_back(n);
            normals->push_back(n);
        }
    }
    osg::ref_ptr<osg::DrawElementsUInt> triangles = new osg::DrawElementsUInt(GL_TRIANGLES);
    const int row = segments + 1;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
        {
            const unsigned int a = r * row + s, b = a + 1, c = a + row, d = c + 1;
            if (r != 0)
            {
                triangles->push_back(a);
                triangles->push_back(c);
                triangles->push_back(b);
            }
            if (r != rings - 1)
            {
                triangles->push_back(b);
                triangles->push_back(c);
                triangles->push_back(d);
            }
        }
    osg::ref_ptr<osg::Geometry> geometry = new osg::Geometry;
    geometry->setVertexArray(vertices.get());
    geometry->setNormalArray(normals.get(), osg::Array::BIND_PER_VERTEX);
    geometry->addPrimitiveSet(triangles.get());
    geometry->setUseDisplayList(false);
    geometry->setUseVertexBufferObjects(true);
    return geometry;
}

unsigned int triangleCount(const osg::Geometry& g)
{
    return g.getPrimitiveSet(0)->getNumIndices() / 3;
}

osg::ref_ptr<osg::Material> makeMaterial()
{
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(0.2f, 0.2f, 0.2f, 1.0f));
    m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.8f, 0.6f, 0.3f, 1.0f));
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.5f, 0.5f, 0.5f, 1.0f));
    m->setShininess(osg::Material::FRONT_AND_BACK, 32.0f);
    return m;
}

osgTrilinear::math::Box toMath(const osg::BoundingBox& b)
{
    return osgTrilinear::math::Box(osgTrilinear::math::Vec3(b.xMin(), b.yMin(), b.zMin()),
                                   osgTrilinear::math::Vec3(b.xMax(), b.yMax(), b.zMax()));
}

// ------------------------------------------------------------------------------------------
// Measurement helpers.

struct FrameSample
{
    double wallMs = 0.0; ///< renderFrame(): update, cull, draw and glFinish
    double cullMs = 0.0; ///< camera stats "Cull traversal time taken"
    double drawMs = 0.0; ///< camera stats "Draw traversal time taken"
    double drawables = 0.0;
    double vertices = 0.0;
    bool ok = false;
};

void enableStats(osgTrilinear::HeadlessViewer& viewer)
{
    osg::Stats* stats = viewer.getCamera()->getStats();
    stats->collectStats("rendering", true);
    stats->collectStats("scene", true);
}

FrameSample renderTimed(osgTrilinear::HeadlessViewer& viewer)
{
    FrameSample s;
    const Clock::time_point t0 = Clock::now();
    const osgTrilinear::FrameCapture capture = viewer.renderFrame();
    s.wallMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    s.ok = capture.drawn;
    const unsigned int frame = viewer.getViewer()->getFrameStamp()->getFrameNumber();
    osg::Stats* stats = viewer.getCamera()->getStats();
    double v = 0.0;
    if (stats->getAttribute(frame, "Cull traversal time taken", v))
        s.cullMs = 1000.0 * v;
    if (stats->getAttribute(frame, "Draw traversal time taken", v))
        s.drawMs = 1000.0 * v;
    if (stats->getAttribute(frame, "Visible number of drawables", v))
        s.drawables = v;
    if (stats->getAttribute(frame, "Visible vertex count", v))
        s.vertices = v;
    return s;
}

struct Variant
{
    std::string key;
    std::string description;
    std::vector<double> wall, cull, draw;
    double drawables = -1.0;
    bool countsDiffer = false;
    FrameSample first; ///< the first frame it was shown
    bool hasFirst = false;

    void add(const FrameSample& s)
    {
        wall.push_back(s.wallMs);
        cull.push_back(s.cullMs);
        draw.push_back(s.drawMs);
        if (drawables >= 0.0 && drawables != s.drawables)
            countsDiffer = true;
        drawables = s.drawables;
    }
};

bool g_failed = false;

// Shows child `index` of the switch, renders warm-up frames (the first one recorded), then
// `frames` timed frames into the variant.
void runVariant(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw, unsigned int index,
                Variant& variant, int warmup, int frames)
{
    sw->setSingleChildOn(index);
    for (int i = 0; i < warmup; ++i)
    {
        const FrameSample s = renderTimed(viewer);
        if (!s.ok)
            g_failed = true;
        if (!variant.hasFirst)
        {
            variant.first = s;
            variant.hasFirst = true;
        }
    }
    for (int i = 0; i < frames; ++i)
    {
        const FrameSample s = renderTimed(viewer);
        if (!s.ok)
            g_failed = true;
        variant.add(s);
    }
}

// Workaround: the nodekit's shared default programs are not reachable from the scene graph, so
// closing a viewer's context does not release them; the next context (which gets the same
// context ID) would then use the dead context's program handles ("invalid value" per draw and
// fixed-function rendering). Release them for the viewer's context before it goes.
void releaseDefaultPrograms(osgTrilinear::HeadlessViewer& viewer)
{
    osg::GraphicsContext* gc = viewer.getCamera()->getGraphicsContext();
    if (!gc || !gc->getState())
        return;
    for (osgTrilinear::DeformationNode::EvaluationMode mode :
         {osgTrilinear::DeformationNode::PRECISE, osgTrilinear::DeformationNode::HARDWARE})
        osgTrilinear::getDefaultProgram(mode)->releaseGLObjects(gc->getState());
}

// ------------------------------------------------------------------------------------------
// Part 1: frame time.

// The per-vertex cost of each unlit deformed variant: its median frame time less the linear
// unlit one's (a0, variant 4), per vertex drawn; and its ratio to trilinear in the same mode.
void printInterpolationCost(const std::vector<Variant>& variants, double vertices)
{
    auto cost = [&](std::size_t i)
    { return (median(variants[i].wall) - median(variants[4].wall)) * 1e6 / vertices; };
    std::printf("| per-vertex deformation cost (unlit, less (a0)) | ns per vertex | / trilinear, "
                "same mode |\n|---|---:|---:|\n");
    const std::size_t rows[5] = {3, 5, 6, 7, 8};
    for (std::size_t r = 0; r < 5; ++r)
    {
        const std::size_t i = rows[r];
        const std::size_t base = i == 8 ? 7 : 3; // (h0) for HARDWARE, (b0) for PRECISE
        std::printf("| (%s) %s | %.2f | %.2f |\n", variants[i].key.c_str(),
                    variants[i].description.c_str(), cost(i),
                    cost(base) > 0.0 ? cost(i) / cost(base) : 0.0);
    }
    std::printf("\n");
}

void runFrameBenchmark(const Config& cfg)
{
    namespace m = osgTrilinear::math;
    osg::ref_ptr<osg::Geometry> sphere = makeSphere(cfg.rings, cfg.segments);
    const unsigned int trianglesPerSphere = triangleCount(*sphere);
    const unsigned int verticesPerSphere =
        static_cast<const osg::Vec3Array*>(sphere->getVertexArray())->size();
    const int objects = cfg.gridX * cfg.gridZ;

    // The spheres (radius 1) in the x-z plane, each under its own MatrixTransform; the same
    // transforms (and the same geometry, so the same VBOs) are shared by every variant.
    const double spacing = 2.5;
    std::vector<osg::ref_ptr<osg::MatrixTransform>> placed;
    for (int i = 0; i < cfg.gridX; ++i)
        for (int k = 0; k < cfg.gridZ; ++k)
        {
            osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(
                osg::Matrixd::translate((i - 0.5 * (cfg.gridX - 1)) * spacing, 0.0,
                                        (k - 0.5 * (cfg.gridZ - 1)) * spacing));
            mt->addChild(sphere.get());
            placed.push_back(mt);
        }
    auto addPlaced = [&](osg::Group* g)
    {
        for (const auto& mt : placed)
            g->addChild(mt.get());
    };

    osg::ref_ptr<osg::Group> linear = new osg::Group;
    addPlaced(linear.get());
    osg::BoundingBox box;
    box.expandBy(linear->getBound());
    const osg::BoundingSphere bound = linear->getBound();

    // The non-linear deformation: a twist about the vertical axis (z), sampled on 8x8x8 cells.
    osg::BoundingBox domainBox(
        -0.5f * cfg.gridX * float(spacing), -1.2f, -0.5f * cfg.gridZ * float(spacing),
        0.5f * cfg.gridX * float(spacing), 1.2f, 0.5f * cfg.gridZ * float(spacing));
    m::Grid grid;
    const m::Box domain = toMath(domainBox);
    m::Grid::sample(m::IVec3(8), domain, m::twist(domain, m::Axis::Z, 0.25 * Pi), grid);

    auto makeDeformed = [&]()
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> d = new osgTrilinear::DeformationGrid;
        d->setGrid(grid);
        addPlaced(d.get());
        return d;
    };
    osg::ref_ptr<osgTrilinear::DeformationGrid> deformed = makeDeformed();
    osg::ref_ptr<osgTrilinear::DeformationGrid> deformedUnlit = makeDeformed();
    if (deformed->isLinear())
    {
        std::fprintf(stderr, "error: the benchmark's deformation grid is linear\n");
        g_failed = true;
    }

    osgTrilinear::RenderOptions options;
    options.width = cfg.frameWidth;
    options.height = cfg.frameHeight;
    options.captureColor = false; // the final draw callback does glFinish() instead
    // Fixed near/far for all variants (the minimal shader's group computes none).
    options.computeNearFar = false;
    const osg::Matrixd projection = osg::Matrixd::perspective(
        options.fovy, double(options.width) / double(options.height), 1.0, 1000.0);
    const osg::Matrixd view =
        osgTrilinear::HeadlessViewer::computeHomeViewMatrix(bound, projection);
    const double dist = (bound.center() * view).length();
    options.zNear = std::max(0.1, dist - 2.5 * bound.radius());
    options.zFar = dist + 2.5 * bound.radius();
    options.viewMatrix = view;
    const osg::Matrixd finalProjection = osg::Matrixd::perspective(
        options.fovy, double(options.width) / double(options.height), options.zNear, options.zFar);

    osg::ref_ptr<osg::Group> minimal = makeMinimalDeformGroup(grid, view * finalProjection);
    addPlaced(minimal.get());

    osg::ref_ptr<osg::Group> linearUnlit = new osg::Group;
    addPlaced(linearUnlit.get());
    linearUnlit->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    osg::ref_ptr<osg::Group> deformedUnlitGroup = new osg::Group;
    deformedUnlitGroup->addChild(deformedUnlit.get());
    deformedUnlitGroup->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);

    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    sw->getOrCreateStateSet()->setAttributeAndModes(makeMaterial().get());
    std::vector<Variant> variants(9);
    variants[0].key = "a";
    variants[0].description = "linear: MatrixTransforms, fixed-function lighting";
    variants[1].key = "b";
    variants[1].description = "DeformationGrid, default PRECISE program (lit)";
    variants[2].key = "c";
    variants[2].description = "bare minimal trilinear shader (8 texelFetch + polynomial)";
    variants[3].key = "b0";
    variants[3].description = "DeformationGrid, default program, GL_LIGHTING OFF";
    variants[4].key = "a0";
    variants[4].description = "linear, GL_LIGHTING OFF";
    // The interpolations (docs/DESIGN.md section 3a), unlit like (b0), so that the difference to
    // (a0) is the deformation's per-vertex cost.
    struct Interpolated
    {
        const char* key;
        const char* description;
        osgTrilinear::DeformationGrid::Interpolation kind;
        osgTrilinear::DeformationNode::EvaluationMode mode;
    };
    const Interpolated interpolated[4] = {
        {"b0-cr", "Catmull-Rom, PRECISE (64 texelFetch), unlit",
         osgTrilinear::DeformationGrid::CATMULL_ROM, osgTrilinear::DeformationNode::PRECISE},
        {"b0-bs", "cubic B-spline, PRECISE (64 texelFetch), unlit",
         osgTrilinear::DeformationGrid::CUBIC_BSPLINE, osgTrilinear::DeformationNode::PRECISE},
        {"h0", "trilinear, HARDWARE (4 filtered fetches), unlit",
         osgTrilinear::DeformationGrid::TRILINEAR, osgTrilinear::DeformationNode::HARDWARE},
        {"h0-bs", "cubic B-spline, HARDWARE (8 + 24 filtered fetches), unlit",
         osgTrilinear::DeformationGrid::CUBIC_BSPLINE, osgTrilinear::DeformationNode::HARDWARE}};
    std::vector<osg::ref_ptr<osg::Group>> interpolatedGroups;
    for (int i = 0; i < 4; ++i)
    {
        variants[5 + i].key = interpolated[i].key;
        variants[5 + i].description = interpolated[i].description;
        osg::ref_ptr<osgTrilinear::DeformationGrid> d = makeDeformed();
        d->setInterpolation(interpolated[i].kind);
        d->setEvaluationMode(interpolated[i].mode);
        osg::ref_ptr<osg::Group> g = new osg::Group;
        g->addChild(d.get());
        g->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        interpolatedGroups.push_back(g);
    }
    sw->addChild(linear.get());
    sw->addChild(deformed.get());
    sw->addChild(minimal.get());
    sw->addChild(deformedUnlitGroup.get());
    sw->addChild(linearUnlit.get());
    for (const osg::ref_ptr<osg::Group>& g : interpolatedGroups)
        sw->addChild(g.get());

    // The viewer (and its OSMesa context) is created after mallopt(), in main().
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        g_failed = true;
        return;
    }
    enableStats(*viewer);
    viewer->setSceneData(sw.get());
    const osgTrilinear::GLInfo gl = viewer->getGLInfo();

    for (int round = 0; round < cfg.frameRounds; ++round)
        for (std::size_t v = 0; v < variants.size(); ++v)
        {
            // Rotate the order each round so that no variant always follows the same one.
            const std::size_t index = (v + std::size_t(round)) % variants.size();
            runVariant(*viewer, sw.get(), unsigned(index), variants[index], cfg.warmupFrames,
                       cfg.framesPerRound);
        }

    std::printf("## 1. Frame time of a %u-triangle scene\n\n",
                trianglesPerSphere * unsigned(objects));
    std::printf("Scene: %d spheres (%dx%d grid, %d rings x %d segments each: %u triangles, %u "
                "vertices per sphere; %u triangles, %u vertices in all), lit by the headlight, "
                "one osg::Material, per-vertex normals, indexed VBOs. Viewport %dx%d, fixed "
                "near/far. Deformation: twist of 45 degrees about z sampled on 8x8x8 cells "
                "(non-linear). %d rounds, variants interleaved (order rotated each round), %d "
                "warm-up + %d timed frames per variant per round; frame time = wall-clock of "
                "one viewer frame (update + cull + draw + glFinish).\n\n",
                objects, cfg.gridX, cfg.gridZ, cfg.rings, cfg.segments, trianglesPerSphere,
                verticesPerSphere, trianglesPerSphere * unsigned(objects),
                verticesPerSphere * unsigned(objects), cfg.frameWidth, cfg.frameHeight,
                cfg.frameRounds, cfg.warmupFrames, cfg.framesPerRound);
    std::printf("GL: %s / %s / %s\nheadless: %s\n\n", gl.vendor.c_str(), gl.renderer.c_str(),
                gl.version.c_str(), viewer->getContext()->describe().c_str());
    std::printf("| variant | what | median frame ms | p10-p90 ms | frames/s | median cull ms | "
                "first frame ms | drawables |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Variant& v : variants)
    {
        const double med = median(v.wall);
        std::printf("| (%s) | %s | %.2f | %.2f-%.2f | %.1f | %.3f | %.1f | %.0f%s |\n",
                    v.key.c_str(), v.description.c_str(), med, percentile(v.wall, 0.1),
                    percentile(v.wall, 0.9), med > 0.0 ? 1000.0 / med : 0.0, median(v.cull),
                    v.first.wallMs, v.drawables, v.countsDiffer ? " (varied!)" : "");
    }
    auto fps = [&](int i)
    {
        const double med = median(variants[std::size_t(i)].wall);
        return med > 0.0 ? 1000.0 / med : 0.0;
    };
    auto ratio = [](double x, double y) { return y > 0.0 ? x / y : 0.0; };
    std::printf("\n| frame-rate ratio | value | note |\n|---|---:|---|\n");
    std::printf("| (b)/(a) nodekit / linear | %.3f | |\n", ratio(fps(1), fps(0)));
    std::printf("| (c)/(a) limit / linear | %.3f | issue: about 0.82-0.86 measured before |\n",
                ratio(fps(2), fps(0)));
    std::printf("| (b)/(c) nodekit / limit | %.3f | goal >= 0.95: %s |\n", ratio(fps(1), fps(2)),
                ratio(fps(1), fps(2)) >= 0.95 ? "met" : "NOT met");
    std::printf("| (b0)/(c) nodekit unlit / limit | %.3f | |\n", ratio(fps(3), fps(2)));
    std::printf("| (b0)/(a0) nodekit unlit / linear unlit | %.3f | |\n", ratio(fps(3), fps(4)));
    std::printf("| (b)/(b0) cost of the lighting emulation | %.3f | lighting adds %.2f ms |\n",
                ratio(fps(1), fps(3)), median(variants[1].wall) - median(variants[3].wall));
    std::printf("| (a)/(a0) cost of fixed-function lighting | %.3f | lighting adds %.2f ms |\n\n",
                ratio(fps(0), fps(4)), median(variants[0].wall) - median(variants[4].wall));
    printInterpolationCost(variants, double(objects) * verticesPerSphere);
    releaseDefaultPrograms(*viewer);
    for (const Variant& v : variants)
        if (v.countsDiffer)
            std::printf("WARNING: the drawable count of (%s) varied between frames\n",
                        v.key.c_str());
    if (variants[0].drawables != variants[1].drawables ||
        variants[0].drawables != variants[2].drawables)
        std::printf("WARNING: the variants drew different numbers of drawables\n\n");
}

// ------------------------------------------------------------------------------------------
// Part 2: cull time of a helix of small spheres.

void runCullBenchmark(const Config& cfg)
{
    namespace m = osgTrilinear::math;
    const int count = cfg.helixCount;
    const double helixRadius = 15.0, helixHeight = 30.0, turns = 10.0, r = 0.5;
    osg::ref_ptr<osg::Geometry> sphere = makeSphere(cfg.helixRings, cfg.helixSegments);
    std::vector<osg::Vec3d> centres(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i)
    {
        const double t = count > 1 ? double(i) / double(count - 1) : 0.0;
        const double a = 2.0 * Pi * turns * t;
        centres[std::size_t(i)] = osg::Vec3d(helixRadius * std::cos(a), helixRadius * std::sin(a),
                                             helixHeight * (t - 0.5));
    }
    const osg::BoundingBoxd unitBox(-1, -1, -1, 1, 1, 1);

    auto matrixHelix = [&](osg::Group* g)
    {
        for (const osg::Vec3d& c : centres)
        {
            osg::ref_ptr<osg::MatrixTransform> mt =
                new osg::MatrixTransform(osg::Matrixd::scale(r, r, r) * osg::Matrixd::translate(c));
            mt->addChild(sphere.get());
            g->addChild(mt.get());
        }
    };
    std::vector<osg::ref_ptr<osgTrilinear::TrilinearTransform>> nonLinearNodes;
    auto trilinearHelix = [&](osg::Group* g, bool nonLinear)
    {
        for (const osg::Vec3d& c : centres)
        {
            osg::ref_ptr<osgTrilinear::TrilinearTransform> tt =
                new osgTrilinear::TrilinearTransform;
            tt->setDomain(unitBox);
            for (unsigned int k = 0; k < 8; ++k)
            {
                osg::Vec3d corner = c + unitBox.corner(k) * r;
                if (nonLinear && k == 7)
                    corner += osg::Vec3d(0.1, 0.1, 0.1) * r; // a little non-linear
                tt->setCorner(k, corner);
            }
            tt->addChild(sphere.get());
            g->addChild(tt.get());
            if (nonLinear)
                nonLinearNodes.push_back(tt);
        }
    };

    // The global non-linear grid over the helix: a twist of 90 degrees about z, 8x8x8 cells.
    const m::Box helixBox(
        m::Vec3(-helixRadius - 2 * r, -helixRadius - 2 * r, -0.5 * helixHeight - 2 * r),
        m::Vec3(helixRadius + 2 * r, helixRadius + 2 * r, 0.5 * helixHeight + 2 * r));
    m::Grid global;
    m::Grid::sample(m::IVec3(8), helixBox, m::twist(helixBox, m::Axis::Z, 0.5 * Pi), global);
    auto globalGrid = [&]()
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> d = new osgTrilinear::DeformationGrid;
        d->setGrid(global);
        return d;
    };

    osg::ref_ptr<osg::Group> plain = new osg::Group;
    matrixHelix(plain.get());
    osg::ref_ptr<osgTrilinear::DeformationGrid> gridMatrix = globalGrid();
    matrixHelix(gridMatrix.get());
    osg::ref_ptr<osgTrilinear::DeformationGrid> gridLinear = globalGrid();
    trilinearHelix(gridLinear.get(), false);
    osg::ref_ptr<osgTrilinear::DeformationGrid> gridNonLinear = globalGrid();
    trilinearHelix(gridNonLinear.get(), true);
    if (gridLinear->getNumChildren() > 0 &&
        !static_cast<osgTrilinear::DeformationNode*>(gridLinear->getChild(0))->isLinear())
        std::fprintf(stderr, "warning: the 'linear' TrilinearTransforms are not linear\n");
    if (!nonLinearNodes.empty() && nonLinearNodes[0]->isLinear())
        std::fprintf(stderr, "warning: the 'non-linear' TrilinearTransforms are linear\n");

    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    sw->getOrCreateStateSet()->setAttributeAndModes(makeMaterial().get());
    sw->addChild(plain.get());
    sw->addChild(gridMatrix.get());
    sw->addChild(gridLinear.get());
    sw->addChild(gridNonLinear.get());
    std::vector<Variant> variants(4);
    variants[0].key = "M";
    variants[0].description = "MatrixTransform per sphere, no deformation (plain OSG)";
    variants[1].key = "GM";
    variants[1].description = "MatrixTransform per sphere below the global grid";
    variants[2].key = "GL";
    variants[2].description = "linear TrilinearTransform per sphere below the global grid";
    variants[3].key = "GN";
    variants[3].description = "non-linear TrilinearTransform per sphere below the global grid";

    osgTrilinear::RenderOptions options;
    options.width = cfg.cullWidth;
    options.height = cfg.cullHeight;
    options.captureColor = false;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        g_failed = true;
        return;
    }
    enableStats(*viewer);
    // Home on the undeformed helix (the twist keeps it in the same cylinder).
    viewer->setSceneData(plain.get());
    viewer->setViewMatrix(viewer->getCamera()->getViewMatrix());
    viewer->setSceneData(sw.get());

    // The first frame of each variant: everything composes then (one warm-up frame each).
    std::vector<osgTrilinear::DeformationStatistics> firstStats(variants.size());
    for (std::size_t v = 0; v < variants.size(); ++v)
    {
        osgTrilinear::resetDeformationStatistics();
        runVariant(*viewer, sw.get(), unsigned(v), variants[v], 1, 0);
        firstStats[v] = osgTrilinear::getDeformationStatistics();
    }
    osgTrilinear::resetDeformationStatistics();
    for (int round = 0; round < cfg.cullRounds; ++round)
        for (std::size_t v = 0; v < variants.size(); ++v)
        {
            const std::size_t index = (v + std::size_t(round)) % variants.size();
            runVariant(*viewer, sw.get(), unsigned(index), variants[index], 1,
                       cfg.cullFramesPerRound);
        }
    const osgTrilinear::DeformationStatistics steadyStats =
        osgTrilinear::getDeformationStatistics();

    // Recomposition in steady state: every non-linear TrilinearTransform changed (the same
    // corner set again bumps its revision), then one frame.
    std::vector<double> recomposeCull;
    unsigned int recompositions = 0;
    const int recomposeFrames = std::max(1, cfg.cullRounds);
    sw->setSingleChildOn(3);
    renderTimed(*viewer);
    for (int i = 0; i < recomposeFrames; ++i)
    {
        for (const auto& tt : nonLinearNodes)
            tt->setCorner(7, tt->getCorner(7));
        osgTrilinear::resetDeformationStatistics();
        const FrameSample s = renderTimed(*viewer);
        recompositions = osgTrilinear::getDeformationStatistics().compositions;
        recomposeCull.push_back(s.cullMs);
    }
    releaseDefaultPrograms(*viewer);

    std::printf("## 2. Cull time of a helix of %d small spheres\n\n", count);
    std::printf("Scene: %d spheres (radius %.1f, %d rings x %d segments, %u triangles, one shared "
                "geometry) on a helix (radius %.0f, height %.0f, %.0f turns), each under its own "
                "transform; the global grid is a twist of 90 degrees about z on 8x8x8 cells; the "
                "non-linear TrilinearTransforms have corner 7 moved by 0.1 of the sphere radius. "
                "Viewport %dx%d, SingleThreaded, near/far computed. Cull = osgViewer camera stats "
                "\"Cull traversal time taken\". %d rounds x %d frames per variant, interleaved, "
                "after a first frame per variant.\n\n",
                count, r, cfg.helixRings, cfg.helixSegments, triangleCount(*sphere), helixRadius,
                helixHeight, turns, cfg.cullWidth, cfg.cullHeight, cfg.cullRounds,
                cfg.cullFramesPerRound);
    const double base = median(variants[0].cull);
    std::printf("| row | what | median cull ms | p10-p90 ms | cull / (M) | first-frame cull ms | "
                "compositions in first frame | median draw ms | median frame ms | drawables |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (std::size_t i = 0; i < variants.size(); ++i)
    {
        const Variant& v = variants[i];
        const double med = median(v.cull);
        std::printf("| %s | %s | %.3f | %.3f-%.3f | %.2f | %.2f | %u | %.2f | %.2f | %.0f%s |\n",
                    v.key.c_str(), v.description.c_str(), med, percentile(v.cull, 0.1),
                    percentile(v.cull, 0.9), base > 0.0 ? med / base : 0.0, v.first.cullMs,
                    firstStats[i].compositions, median(v.draw), median(v.wall), v.drawables,
                    v.countsDiffer ? " (varied!)" : "");
    }
    const double gn = median(variants[3].cull);
    const double perObjectFirst = (variants[3].first.cullMs - gn) / double(count) * 1000.0;
    const double perObjectRecompose = (median(recomposeCull) - gn) / double(count) * 1000.0;
    std::printf("\n| cull figure | value | note |\n|---|---:|---|\n");
    std::printf(
        "| (GN)/(M) non-linear TrilinearTransforms / MatrixTransforms | %.2f | goal <= 1.5: "
        "%s |\n",
        base > 0.0 ? gn / base : 0.0, base > 0.0 && gn / base <= 1.5 ? "met" : "NOT met");
    std::printf("| (GN)/(GM) | %.2f | same global grid above both |\n",
                median(variants[1].cull) > 0.0 ? gn / median(variants[1].cull) : 0.0);
    std::printf("| (GL)/(M) linear TrilinearTransforms / MatrixTransforms | %.2f | |\n",
                base > 0.0 ? median(variants[2].cull) / base : 0.0);
    std::printf("| steady cull per object, (GN) | %.2f us | (M): %.2f us |\n",
                gn / double(count) * 1000.0, base / double(count) * 1000.0);
    std::printf("| composition per object, first frame ((GN) first - steady) / %d | %.2f us | %u "
                "compositions |\n",
                count, perObjectFirst, firstStats[3].compositions);
    std::printf("| recomposition per object, all %zu changed ((GN) frame - steady) / %d | %.2f us "
                "| median of %d frames, %.2f ms cull, %u compositions per frame |\n",
                nonLinearNodes.size(), count, perObjectRecompose, recomposeFrames,
                median(recomposeCull), recompositions);
    std::printf("| compositions during the %d steady frames of all rows | %u | 0 expected |\n\n",
                cfg.cullRounds * (cfg.cullFramesPerRound + 1) * int(variants.size()),
                steadyStats.compositions);
    for (const Variant& v : variants)
        if (v.countsDiffer)
            std::printf("WARNING: the drawable count of %s varied between frames\n", v.key.c_str());
    for (std::size_t i = 1; i < variants.size(); ++i)
        if (variants[i].drawables != variants[0].drawables)
            std::printf("WARNING: %s drew %.0f drawables, M drew %.0f\n", variants[i].key.c_str(),
                        variants[i].drawables, variants[0].drawables);
}

void usage()
{
    std::printf(
        "usage: osgtrilinear_bench_render [--quick] [--frame-only | --cull-only] [--rounds N]\n"
        "  [--frames N] [--spheres-grid NX NZ] [--sphere-tessellation RINGS SEGMENTS]\n"
        "  [--frame-size W H] [--helix N] [--cull-size W H]\n");
}

bool parseInt(int argc, char** argv, int& i, int& out)
{
    if (i + 1 >= argc)
        return false;
    out = std::atoi(argv[++i]);
    return out > 0;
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
        bool ok = true;
        if (a == "--quick")
        {
            cfg.quick = true;
            cfg.gridX = cfg.gridZ = 2;
            cfg.rings = cfg.segments = 16;
            cfg.frameRounds = 1;
            cfg.framesPerRound = 2;
            cfg.warmupFrames = 1;
            cfg.helixCount = 50;
            cfg.cullRounds = 1;
            cfg.cullFramesPerRound = 2;
        }
        else if (a == "--frame-only")
            cfg.runCull = false;
        else if (a == "--cull-only")
            cfg.runFrame = false;
        else if (a == "--rounds")
        {
            ok = parseInt(argc, argv, i, cfg.frameRounds);
            cfg.cullRounds = cfg.frameRounds;
        }
        else if (a == "--frames")
        {
            ok = parseInt(argc, argv, i, cfg.framesPerRound);
            cfg.cullFramesPerRound = cfg.framesPerRound;
        }
        else if (a == "--spheres-grid")
            ok = parseInt(argc, argv, i, cfg.gridX) && parseInt(argc, argv, i, cfg.gridZ);
        else if (a == "--sphere-tessellation")
            ok = parseInt(argc, argv, i, cfg.rings) && parseInt(argc, argv, i, cfg.segments);
        else if (a == "--frame-size")
            ok =
                parseInt(argc, argv, i, cfg.frameWidth) && parseInt(argc, argv, i, cfg.frameHeight);
        else if (a == "--cull-size")
            ok = parseInt(argc, argv, i, cfg.cullWidth) && parseInt(argc, argv, i, cfg.cullHeight);
        else if (a == "--helix")
            ok = parseInt(argc, argv, i, cfg.helixCount);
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

    std::printf("# osgTrilinear rendering benchmark%s\n\n", cfg.quick ? " (--quick)" : "");
    std::printf("malloc: M_MMAP_THRESHOLD 32 MiB, M_TRIM_THRESHOLD 1 GiB, M_TOP_PAD 64 MiB (set "
                "before the first frame).\n\n");
    if (cfg.runFrame)
        runFrameBenchmark(cfg);
    if (cfg.runCull)
        runCullBenchmark(cfg);
    if (g_failed)
    {
        std::fprintf(stderr, "error: some frames were not drawn\n");
        return 1;
    }
    return 0;
}
