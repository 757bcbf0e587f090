// SPDX-License-Identifier: MIT
// Part 1 of osgtrilinear_bench_render: the frame time of a ~300k-triangle lit scene under
// linear transforms, under one non-linear DeformationGrid and under the bare minimal trilinear
// shader, lit and unlit, and the per-vertex cost of each interpolation.
#include "RenderBenchmark.h"

#include "BenchSupport.h"
#include "FrameTiming.h"
#include "MinimalDeformGroup.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/MatrixTransform>
#include <osg/Switch>

#include <cstdio>
#include <vector>

namespace renderbench
{

namespace
{

using namespace benchsupport;
namespace m = osgTrilinear::math;

// The interpolations (docs/DESIGN.md section 3a), unlit like (b0), so that the difference to
// (a0) is the deformation's per-vertex cost: variants 5 to 8.
struct Interpolated
{
    const char* key;
    const char* description;
    osgTrilinear::DeformationGrid::Interpolation kind;
    osgTrilinear::DeformationNode::EvaluationMode mode;
};

const Interpolated InterpolatedVariants[4] = {
    {"b0-cr", "Catmull-Rom, PRECISE (64 texelFetch), unlit",
     osgTrilinear::DeformationGrid::CATMULL_ROM, osgTrilinear::DeformationNode::PRECISE},
    {"b0-bs", "cubic B-spline, PRECISE (64 texelFetch), unlit",
     osgTrilinear::DeformationGrid::CUBIC_BSPLINE, osgTrilinear::DeformationNode::PRECISE},
    {"h0", "trilinear, HARDWARE (4 filtered fetches), unlit",
     osgTrilinear::DeformationGrid::TRILINEAR, osgTrilinear::DeformationNode::HARDWARE},
    {"h0-bs", "cubic B-spline, HARDWARE (8 + 24 filtered fetches), unlit",
     osgTrilinear::DeformationGrid::CUBIC_BSPLINE, osgTrilinear::DeformationNode::HARDWARE}};

// The variant table: child i of the switch is variant i. (c1), last so that the indices of the
// others stay, is the lit limit (b) is measured against.
const std::size_t MinimalLitIndex = 9;

std::vector<Variant> frameVariants()
{
    const char* const table[5][2] = {
        {"a", "linear: MatrixTransforms, fixed-function lighting"},
        {"b", "DeformationGrid, default PRECISE program (lit)"},
        {"c", "bare minimal trilinear shader (8 texelFetch + polynomial)"},
        {"b0", "DeformationGrid, default program, GL_LIGHTING OFF"},
        {"a0", "linear, GL_LIGHTING OFF"}};
    std::vector<Variant> variants(10);
    for (int i = 0; i < 5; ++i)
    {
        variants[std::size_t(i)].key = table[i][0];
        variants[std::size_t(i)].description = table[i][1];
    }
    for (int i = 0; i < 4; ++i)
    {
        variants[std::size_t(5 + i)].key = InterpolatedVariants[i].key;
        variants[std::size_t(5 + i)].description = InterpolatedVariants[i].description;
    }
    variants[MinimalLitIndex].key = "c1";
    variants[MinimalLitIndex].description =
        "minimal lit trilinear shader (8 texelFetch, polynomial, Jacobian normal, one light)";
    return variants;
}

osg::ref_ptr<osg::Group> unlit(osg::Node* child)
{
    osg::ref_ptr<osg::Group> g = new osg::Group;
    g->addChild(child);
    g->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    return g;
}

// The scene of every variant and what the report says of it.
struct FrameScene
{
    osg::ref_ptr<osg::Geometry> sphere;
    std::vector<osg::ref_ptr<osg::MatrixTransform>> placed; ///< shared by every variant
    m::Grid grid;
    osgTrilinear::RenderOptions options;
    osg::ref_ptr<osg::Switch> sw;
    bool linearGrid = false; ///< the deformation came out linear (the benchmark is void)

    void addPlaced(osg::Group* g) const
    {
        for (const auto& mt : placed)
            g->addChild(mt.get());
    }
    osg::ref_ptr<osgTrilinear::DeformationGrid> makeDeformed() const
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> d = new osgTrilinear::DeformationGrid;
        d->setGrid(grid);
        addPlaced(d.get());
        return d;
    }
};

// The spheres (radius 1) in the x-z plane, each under its own MatrixTransform; the same
// transforms (and the same geometry, so the same VBOs) are shared by every variant. The
// non-linear deformation: a twist about the vertical axis (z), sampled on 8x8x8 cells.
void placeSpheres(const Config& cfg, FrameScene& scene)
{
    scene.sphere = makeSphere(cfg.rings, cfg.segments);
    const double spacing = 2.5;
    for (int i = 0; i < cfg.gridX; ++i)
        for (int k = 0; k < cfg.gridZ; ++k)
        {
            osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform(
                osg::Matrixd::translate((i - 0.5 * (cfg.gridX - 1)) * spacing, 0.0,
                                        (k - 0.5 * (cfg.gridZ - 1)) * spacing));
            mt->addChild(scene.sphere.get());
            scene.placed.push_back(mt);
        }
    osg::BoundingBox domainBox(
        -0.5f * cfg.gridX * float(spacing), -1.2f, -0.5f * cfg.gridZ * float(spacing),
        0.5f * cfg.gridX * float(spacing), 1.2f, 0.5f * cfg.gridZ * float(spacing));
    const m::Box domain = toMath(domainBox);
    m::Grid::sample(m::IVec3(8), domain, m::twist(domain, m::Axis::Z, 0.25 * osg::PI), scene.grid);
}

FrameScene buildFrameScene(const Config& cfg)
{
    FrameScene scene;
    placeSpheres(cfg, scene);
    osg::ref_ptr<osg::Group> linear = new osg::Group;
    scene.addPlaced(linear.get());
    osg::ref_ptr<osgTrilinear::DeformationGrid> deformed = scene.makeDeformed();
    scene.linearGrid = deformed->isLinear();

    // Fixed near/far for all variants (the minimal shader's group computes none).
    scene.options = fixedNearFarOptions(cfg.frameWidth, cfg.frameHeight, linear->getBound());
    osg::ref_ptr<osg::Group> minimal =
        makeMinimalDeformGroup(scene.grid, *scene.options.viewMatrix * projectionOf(scene.options));
    scene.addPlaced(minimal.get());
    osg::ref_ptr<osg::Group> linearUnlit = new osg::Group;
    scene.addPlaced(linearUnlit.get());
    linearUnlit->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);

    scene.sw = new osg::Switch;
    scene.sw->getOrCreateStateSet()->setAttributeAndModes(makeMaterial().get());
    scene.sw->addChild(linear.get());
    scene.sw->addChild(deformed.get());
    scene.sw->addChild(minimal.get());
    scene.sw->addChild(unlit(scene.makeDeformed().get()).get());
    scene.sw->addChild(linearUnlit.get());
    for (const Interpolated& v : InterpolatedVariants)
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> d = scene.makeDeformed();
        d->setInterpolation(v.kind);
        d->setEvaluationMode(v.mode);
        scene.sw->addChild(unlit(d.get()).get());
    }
    osg::ref_ptr<osg::Group> minimalLit = makeMinimalLitDeformGroup(
        scene.grid, *scene.options.viewMatrix, projectionOf(scene.options));
    scene.addPlaced(minimalLit.get());
    scene.sw->addChild(minimalLit.get());
    return scene;
}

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

void printFrameHeader(const Config& cfg, const FrameScene& scene,
                      osgTrilinear::HeadlessViewer& viewer)
{
    const unsigned int triangles = triangleCount(*scene.sphere);
    const unsigned int vertices =
        static_cast<const osg::Vec3Array*>(scene.sphere->getVertexArray())->size();
    const unsigned int objects = unsigned(scene.placed.size());
    const osgTrilinear::GLInfo gl = viewer.getGLInfo();
    std::printf("## 1. Frame time of a %u-triangle scene\n\n", triangles * objects);
    std::printf("Scene: %u spheres (%dx%d grid, %d rings x %d segments each: %u triangles, %u "
                "vertices per sphere; %u triangles, %u vertices in all), lit by the headlight, "
                "one osg::Material, per-vertex normals, indexed VBOs. Viewport %dx%d, fixed "
                "near/far. Deformation: twist of 45 degrees about z sampled on 8x8x8 cells "
                "(non-linear). %d rounds, variants interleaved (order rotated each round), %d "
                "warm-up + %d timed frames per variant per round; frame time = wall-clock of "
                "one viewer frame (update + cull + draw + glFinish).\n\n",
                objects, cfg.gridX, cfg.gridZ, cfg.rings, cfg.segments, triangles, vertices,
                triangles * objects, vertices * objects, cfg.frameWidth, cfg.frameHeight,
                cfg.frameRounds, cfg.warmupFrames, cfg.framesPerRound);
    std::printf("GL: %s / %s / %s\nheadless: %s\n\n", gl.vendor.c_str(), gl.renderer.c_str(),
                gl.version.c_str(), viewer.getContext()->describe().c_str());
}

void printFrameTable(const std::vector<Variant>& variants)
{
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
}

void printFrameRatios(const std::vector<Variant>& variants)
{
    auto fps = [&](int i) { return fpsOf(variants[std::size_t(i)]); };
    auto ratio = [](double x, double y) { return y > 0.0 ? x / y : 0.0; };
    std::printf("\n| frame-rate ratio | value | note |\n|---|---:|---|\n");
    std::printf("| (b)/(a) nodekit / linear | %.3f | |\n", ratio(fps(1), fps(0)));
    std::printf("| (c)/(a) limit / linear | %.3f | issue: about 0.82-0.86 measured before |\n",
                ratio(fps(2), fps(0)));
    std::printf("| (b)/(c) nodekit / limit | %.3f | goal >= 0.95: %s |\n", ratio(fps(1), fps(2)),
                ratio(fps(1), fps(2)) >= 0.95 ? "met" : "NOT met");
    std::printf("| (b)/(c1) nodekit lit / lit limit | %.3f | goal >= 0.90: %s |\n",
                ratio(fps(1), fps(9)), ratio(fps(1), fps(9)) >= 0.90 ? "met" : "NOT met");
    std::printf("| (b0)/(c) nodekit unlit / limit | %.3f | |\n", ratio(fps(3), fps(2)));
    std::printf("| (h0)/(b0) HARDWARE / PRECISE, unlit | %.3f | |\n", ratio(fps(7), fps(3)));
    std::printf("| (b0)/(a0) nodekit unlit / linear unlit | %.3f | |\n", ratio(fps(3), fps(4)));
    std::printf("| (b)/(b0) cost of the lighting emulation | %.3f | lighting adds %.2f ms |\n",
                ratio(fps(1), fps(3)), median(variants[1].wall) - median(variants[3].wall));
    std::printf("| (a)/(a0) cost of fixed-function lighting | %.3f | lighting adds %.2f ms |\n\n",
                ratio(fps(0), fps(4)), median(variants[0].wall) - median(variants[4].wall));
}

// --variant KEY: only that variant's frames (for instruction counts of one program, e.g. under
// callgrind), its row alone.
bool runOneVariant(const Config& cfg, const FrameScene& scene, osgTrilinear::HeadlessViewer& viewer,
                   std::vector<Variant>& variants)
{
    for (std::size_t i = 0; i < variants.size(); ++i)
        if (variants[i].key == cfg.variant)
        {
            bool ok = true;
            for (int round = 0; round < cfg.frameRounds; ++round)
                ok = runVariant(viewer, scene.sw.get(), unsigned(i), variants[i], cfg.warmupFrames,
                                cfg.framesPerRound) &&
                     ok;
            printFrameHeader(cfg, scene, viewer);
            printFrameTable(std::vector<Variant>(1, variants[i]));
            releaseDefaultPrograms(viewer);
            return ok;
        }
    std::fprintf(stderr, "error: no frame variant %s\n", cfg.variant.c_str());
    return false;
}

} // namespace

bool runFrameBenchmark(const Config& cfg)
{
    const FrameScene scene = buildFrameScene(cfg);
    bool ok = true;
    if (scene.linearGrid)
    {
        std::fprintf(stderr, "error: the benchmark's deformation grid is linear\n");
        ok = false;
    }
    // The viewer (and its OSMesa context) is created after the malloc settings, in main().
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(scene.options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        return false;
    }
    enableStats(*viewer);
    viewer->setSceneData(scene.sw.get());
    std::vector<Variant> variants = frameVariants();
    if (!cfg.variant.empty())
        return runOneVariant(cfg, scene, *viewer, variants) && ok;
    ok = runRounds(*viewer, scene.sw.get(), variants, cfg.frameRounds, cfg.warmupFrames,
                   cfg.framesPerRound) &&
         ok;

    printFrameHeader(cfg, scene, *viewer);
    printFrameTable(variants);
    printFrameRatios(variants);
    const unsigned int verticesPerSphere =
        static_cast<const osg::Vec3Array*>(scene.sphere->getVertexArray())->size();
    printInterpolationCost(variants, double(scene.placed.size()) * verticesPerSphere);
    releaseDefaultPrograms(*viewer);
    for (const Variant& v : variants)
        if (v.countsDiffer)
            std::printf("WARNING: the drawable count of (%s) varied between frames\n",
                        v.key.c_str());
    if (variants[0].drawables != variants[1].drawables ||
        variants[0].drawables != variants[2].drawables)
        std::printf("WARNING: the variants drew different numbers of drawables\n\n");
    return ok;
}

} // namespace renderbench
