// SPDX-License-Identifier: MIT
// Part 2 of osgtrilinear_bench_render: the cull time of a helix of small spheres, each under its
// own transform (MatrixTransform, linear TrilinearTransform, non-linear TrilinearTransform)
// below one global non-linear DeformationGrid, against plain MatrixTransforms (bare, and with a
// StateSet holding one uniform each), with the composition time per object.
#include "RenderBenchmark.h"

#include "HelixScene.h"

#include "BenchSupport.h"
#include "FrameTiming.h"

#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>

#include <osg/LightSource>
#include <osg/Switch>
#include <osgShadow/ShadowedScene>
#include <osgShadow/ViewDependentShadowMap>

#include <valgrind/callgrind.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace renderbench
{

namespace
{

using namespace benchsupport;

std::vector<Variant> cullVariants()
{
    const char* const table[VariantCount][2] = {
        {"M", "MatrixTransform per sphere, no deformation (plain OSG)"},
        {"MU", "MatrixTransform per sphere with a StateSet of one vec3[10] uniform, one shared "
               "small program (plain OSG's per-object state)"},
        {"GM", "MatrixTransform per sphere below the global grid"},
        {"GL", "linear TrilinearTransform per sphere below the global grid"},
        {"GN", "non-linear TrilinearTransform per sphere below the global grid"}};
    std::vector<Variant> variants(VariantCount);
    for (std::size_t i = 0; i < VariantCount; ++i)
    {
        variants[i].key = table[i][0];
        variants[i].description = table[i][1];
    }
    return variants;
}

// What the measurement found besides the variants' samples.
struct CullRun
{
    osgTrilinear::DeformationStatistics steady; ///< over the interleaved rounds
    std::vector<double> recomposeCull;          ///< cull ms of the recomposition frames
    unsigned int recompositions = 0;            ///< compositions in the last of them
    bool ok = true;
};

CullRun measureCull(const Config& cfg, osgTrilinear::HeadlessViewer& viewer, HelixScene& scene,
                    std::vector<Variant>& variants, bool profile)
{
    CullRun run;
    // The first frame of each variant: everything composes then (one warm-up frame each).
    for (std::size_t v = 0; v < variants.size(); ++v)
        run.ok = runVariant(viewer, scene.sw.get(), unsigned(v), variants[v], 1, 0) && run.ok;
    osgTrilinear::resetDeformationStatistics();
    run.ok =
        runRounds(viewer, scene.sw.get(), variants, cfg.cullRounds, 1, cfg.cullFramesPerRound) &&
        run.ok;
    run.steady = osgTrilinear::getDeformationStatistics();

    // Steady frames of one variant, the only ones callgrind instruments
    // (valgrind --tool=callgrind --instr-atstart=no; a no-op otherwise).
    for (std::size_t v = 0; v < variants.size(); ++v)
        if (profile && variants[v].key == cfg.profileVariant)
        {
            scene.sw->setSingleChildOn(unsigned(v));
            renderTimed(viewer);
            renderTimed(viewer);
            CALLGRIND_START_INSTRUMENTATION;
            for (int i = 0; i < cfg.cullFramesPerRound; ++i)
                renderTimed(viewer);
            CALLGRIND_STOP_INSTRUMENTATION;
            std::printf("Profiled %d steady frames of %s (%d objects each)\n\n",
                        cfg.cullFramesPerRound, variants[v].key.c_str(), cfg.helixCount);
        }

    // Recomposition in steady state: every non-linear TrilinearTransform changed (the same
    // corner set again bumps its revision), then one frame.
    const int recomposeFrames = std::max(1, cfg.cullRounds);
    scene.sw->setSingleChildOn(GridN);
    renderTimed(viewer);
    for (int i = 0; i < recomposeFrames; ++i)
    {
        for (const auto& tt : scene.nonLinearNodes)
            tt->setCorner(7, tt->getCorner(7));
        const FrameSample s = renderTimed(viewer);
        run.recompositions = s.compositions;
        run.recomposeCull.push_back(s.cullMs);
    }
    return run;
}

void printCullTable(const Config& cfg, const HelixScene& scene,
                    const std::vector<Variant>& variants)
{
    std::printf("## 2. Cull time of a helix of %d small spheres\n\n", cfg.helixCount);
    std::printf("Scene: %d spheres (radius %.1f, %d rings x %d segments, %u triangles, one shared "
                "geometry) on a helix (radius %.0f, height %.0f, %.0f turns), each under its own "
                "transform; the global grid is a twist of 90 degrees about z on 8x8x8 cells; the "
                "non-linear TrilinearTransforms have corner 7 moved by 0.1 of the sphere radius. "
                "Viewport %dx%d, SingleThreaded, near/far computed. Cull = osgViewer camera stats "
                "\"Cull traversal time taken\". %d rounds x %d frames per variant, interleaved, "
                "after a first frame per variant.\n\n",
                cfg.helixCount, SphereRadius, cfg.helixRings, cfg.helixSegments,
                triangleCount(*scene.sphere), HelixRadius, HelixHeight, Turns, cfg.cullWidth,
                cfg.cullHeight, cfg.cullRounds, cfg.cullFramesPerRound);
    const double base = median(variants[0].cull);
    std::printf("| row | what | median cull ms | p10-p90 ms | cull / (M) | first-frame cull ms | "
                "compositions in first frame | median draw ms | median frame ms | drawables |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const Variant& v : variants)
    {
        const double med = median(v.cull);
        std::printf("| %s | %s | %.3f | %.3f-%.3f | %.2f | %.2f | %u | %.2f | %.2f | %.0f%s |\n",
                    v.key.c_str(), v.description.c_str(), med, percentile(v.cull, 0.1),
                    percentile(v.cull, 0.9), base > 0.0 ? med / base : 0.0, v.first.cullMs,
                    v.first.compositions, median(v.draw), median(v.wall), v.drawables,
                    v.countsDiffer ? " (varied!)" : "");
    }
}

void printCullFigures(const Config& cfg, const HelixScene& scene,
                      const std::vector<Variant>& variants, const CullRun& run)
{
    const int count = cfg.helixCount;
    const double base = median(variants[0].cull);
    const double mu = median(variants[PlainMU].cull);
    const double gm = median(variants[GridM].cull);
    const double gn = median(variants[GridN].cull);
    const double perObjectFirst = (variants[GridN].first.cullMs - gn) / double(count) * 1000.0;
    const double perObjectRecompose = (median(run.recomposeCull) - gn) / double(count) * 1000.0;
    std::printf("\n| cull figure | value | note |\n|---|---:|---|\n");
    std::printf(
        "| (GN)/(M) non-linear TrilinearTransforms / MatrixTransforms | %.2f | goal <= 1.5: "
        "%s |\n",
        base > 0.0 ? gn / base : 0.0, base > 0.0 && gn / base <= 1.5 ? "met" : "NOT met");
    std::printf("| (GN)/(MU) against plain OSG's per-object uniform | %.2f | goal <= 1.5: %s |\n",
                mu > 0.0 ? gn / mu : 0.0, mu > 0.0 && gn / mu <= 1.5 ? "met" : "NOT met");
    std::printf("| (GN)/(GM) | %.2f | same global grid above both |\n", gm > 0.0 ? gn / gm : 0.0);
    std::printf("| (GL)/(M) linear TrilinearTransforms / MatrixTransforms | %.2f | |\n",
                base > 0.0 ? median(variants[GridL].cull) / base : 0.0);
    std::printf("| steady cull per object, (GN) | %.2f us | (M): %.2f us, (MU): %.2f us |\n",
                gn / double(count) * 1000.0, base / double(count) * 1000.0,
                mu / double(count) * 1000.0);
    std::printf("| composition per object, first frame ((GN) first - steady) / %d | %.2f us | %u "
                "compositions |\n",
                count, perObjectFirst, variants[GridN].first.compositions);
    const double firstOverMatrices =
        (variants[GridN].first.cullMs - variants[0].first.cullMs) / double(count) * 1000.0;
    std::printf("| first frame per object against the matrices' first frame ((GN) first - (M) "
                "first) / %d | %.2f us | goal <= 20 us: %s |\n",
                count, firstOverMatrices, firstOverMatrices <= 20.0 ? "met" : "NOT met");
    std::printf("| recomposition per object, all %zu changed ((GN) frame - steady) / %d | %.2f us "
                "| median of %zu frames, %.2f ms cull, %u compositions per frame |\n",
                scene.nonLinearNodes.size(), count, perObjectRecompose, run.recomposeCull.size(),
                median(run.recomposeCull), run.recompositions);
    // The rounds interleave the variants (a Switch), so each row comes back after the others'
    // frames with its paths hidden: these are the comebacks.
    std::printf("| compositions during the %d steady frames of all rows, each row hidden during "
                "the other rows' frames between its rounds | %u | goal 0 on comeback: %s |\n\n",
                cfg.cullRounds * (cfg.cullFramesPerRound + 1) * int(variants.size()),
                run.steady.compositions, run.steady.compositions == 0 ? "met" : "NOT met");
    for (const Variant& v : variants)
        if (v.countsDiffer)
            std::printf("WARNING: the drawable count of %s varied between frames\n", v.key.c_str());
    for (std::size_t i = 1; i < variants.size(); ++i)
        if (variants[i].drawables != variants[0].drawables)
            std::printf("WARNING: %s drew %.0f drawables, M drew %.0f\n", variants[i].key.c_str(),
                        variants[i].drawables, variants[0].drawables);
}

// The helix's Switch in a ShadowedScene with a ViewDependentShadowMap, lit by a directional sun
// on light 1 (the shadows follow that light only, not the viewer's headlight).
osg::ref_ptr<osg::Group> shadowedScene(osg::Node* content)
{
    osg::ref_ptr<osg::LightSource> sun = new osg::LightSource;
    sun->getLight()->setLightNum(1);
    sun->getLight()->setPosition(osg::Vec4(0.3f, -0.3f, 1.0f, 0.0f));
    osg::ref_ptr<osgShadow::ShadowedScene> shadowed = new osgShadow::ShadowedScene;
    shadowed->getShadowSettings()->setLightNum(1);
    shadowed->setShadowTechnique(new osgShadow::ViewDependentShadowMap);
    shadowed->addChild(content);
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(sun.get());
    sun->setStateSetModes(*root->getOrCreateStateSet(), osg::StateAttribute::ON);
    root->addChild(shadowed.get());
    return root;
}

} // namespace

bool runCullBenchmark(const Config& cfg)
{
    HelixScene scene = buildHelix(cfg);
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        makeHelixViewer(cfg, scene, osgViewer::ViewerBase::SingleThreaded);
    if (!viewer)
        return false;
    viewer->setSceneData(scene.sw.get());

    std::vector<Variant> variants = cullVariants();
    // (--profile: the frames of the last scene measured, the shadowed one with --shadowed.)
    const CullRun run = measureCull(cfg, *viewer, scene, variants, !cfg.shadowed);
    printCullTable(cfg, scene, variants);
    printCullFigures(cfg, scene, variants, run);
    bool ok = run.ok;
    if (cfg.shadowed)
    {
        viewer->setSceneData(shadowedScene(scene.sw.get()).get());
        std::vector<Variant> shadowedVariants = cullVariants();
        const CullRun shadowedRun = measureCull(cfg, *viewer, scene, shadowedVariants, true);
        std::printf("## 2b. The same in a ShadowedScene (ViewDependentShadowMap, a directional "
                    "sun; the cull holds the shadow camera's)\n\n");
        printCullTable(cfg, scene, shadowedVariants);
        printCullFigures(cfg, scene, shadowedVariants, shadowedRun);
        std::printf("| shadowed / unshadowed cull, same run | value |\n|---|---:|\n");
        for (std::size_t v = 0; v < variants.size(); ++v)
        {
            const double plain = median(variants[v].cull);
            std::printf("| %s | %.2f |\n", variants[v].key.c_str(),
                        plain > 0.0 ? median(shadowedVariants[v].cull) / plain : 0.0);
        }
        std::printf("\n");
        ok = shadowedRun.ok && ok;
    }
    releaseDefaultPrograms(*viewer);
    return ok;
}

} // namespace renderbench
