// SPDX-License-Identifier: MIT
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
//    ("Cull traversal time taken"), with the composition time per object. --shadowed: the same
//    again in a ViewDependentShadowMap scene lit by a directional sun.
// 3. --two-cameras: the cull of the non-linear row of 2 by two cameras on two threads
//    (CullThreadPerCameraDrawThreadPerContext) against one camera.
// 4. --hidden N: the cull of the helix's rows M and GN with N more objects of the row's kind
//    beside it, hidden by a Switch after they were seen (their paths kept for the grace
//    period), against the helix alone. (Alone, or with --cull-only etc.)
// 5. --memory N: resident memory per object of N objects under MatrixTransforms and under
//    non-linear TrilinearTransforms below a grid, each kind in a process of its own.
//
// The experiments are in render/ (FrameExperiment.cpp, CullExperiment.cpp,
// TwoCamerasExperiment.cpp, HiddenExperiment.cpp; the helix scene in HelixScene.cpp), what the
// benchmarks share in common/. Not a test: run it in Release. --quick (a few frames, small scenes)
// is what the smoke test runs.
#include "RenderBenchmark.h"

#include "BenchSupport.h"
#include "CommandLine.h"

#include <osgTrilinear/Statistics>

#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
    // Before the first frame and before any viewer.
    benchsupport::applyMallocSettings();

    renderbench::Config cfg;
    benchsupport::CommandLine line(
        argc, argv,
        "usage: osgtrilinear_bench_render [--quick] [--frame-only | --cull-only | --two-cameras]\n"
        "  [--rounds N]\n"
        "  [--frames N] [--spheres-grid NX NZ] [--sphere-tessellation RINGS SEGMENTS]\n"
        "  [--frame-size W H] [--helix N] [--cull-size W H] [--grace FRAMES] [--shadowed]\n"
        "  [--hidden N [--hidden-frames N]] [--memory N]   (parts 4 and 5; only these when given)\n"
        "  [--variant KEY] [--warmup N]   (frame part: only that variant, e.g. under callgrind)\n"
        "  [--profile M|MU|GM|GL|GN]   (cull part: steady frames of one variant for\n"
        "                               valgrind --tool=callgrind --instr-atstart=no;\n"
        "                               with --hidden: M-alone|M-with|GN-alone|GN-with, the\n"
        "                               frames of that phase of the first round)");
    const int status = line.parse(
        [&](const std::string& a)
        {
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
                return true;
            }
            if (a == "--frame-only" || a == "--cull-only")
            {
                cfg.runFrame = a == "--frame-only";
                cfg.runCull = a == "--cull-only";
                return true;
            }
            if (a == "--shadowed")
            {
                cfg.shadowed = true;
                return true;
            }
            if (a == "--two-cameras")
            {
                cfg.runFrame = cfg.runCull = false;
                cfg.runTwoCameras = true;
                return true;
            }
            if (a == "--hidden" || a == "--memory")
            {
                // (Only the parts asked for, unless others are asked for too.)
                if (!cfg.runHidden && !cfg.runMemory && !cfg.runTwoCameras)
                    cfg.runFrame = cfg.runCull = false;
                if (a == "--hidden")
                    cfg.runHidden = true;
                else
                    cfg.runMemory = true;
                return line.integer(a == "--hidden" ? cfg.hiddenCount : cfg.memoryCount);
            }
            if (a == "--hidden-frames")
                return line.integer(cfg.hiddenFrames);
            if (a == "--rounds")
            {
                const bool read = line.integer(cfg.frameRounds);
                cfg.cullRounds = cfg.frameRounds;
                return read;
            }
            if (a == "--frames")
            {
                const bool read = line.integer(cfg.framesPerRound);
                cfg.cullFramesPerRound = cfg.framesPerRound;
                return read;
            }
            if (a == "--spheres-grid")
                return line.integer(cfg.gridX) && line.integer(cfg.gridZ);
            if (a == "--sphere-tessellation")
                return line.integer(cfg.rings) && line.integer(cfg.segments);
            if (a == "--frame-size")
                return line.integer(cfg.frameWidth) && line.integer(cfg.frameHeight);
            if (a == "--cull-size")
                return line.integer(cfg.cullWidth) && line.integer(cfg.cullHeight);
            if (a == "--variant")
                return line.text(cfg.variant);
            if (a == "--warmup")
                return line.integer(cfg.warmupFrames, 0);
            if (a == "--helix")
                return line.integer(cfg.helixCount);
            if (a == "--profile")
                return line.text(cfg.profileVariant);
            if (a == "--grace")
            {
                // The frames a path unseen keeps its state (0: the behaviour before it existed).
                int frames = 0;
                if (!line.integer(frames, 0))
                    return false;
                osgTrilinear::setPathGraceFrames(unsigned(frames));
                return true;
            }
            return false;
        });
    if (status >= 0)
        return status;

    std::printf("# osgTrilinear rendering benchmark%s\n\n", cfg.quick ? " (--quick)" : "");
    std::printf("malloc: %s (set before the first frame).\n\n", benchsupport::MallocSettingsNote);
    bool ok = true;
    if (cfg.runMemory) // (first: its processes are forked before this one makes a context)
        ok = renderbench::runMemoryBenchmark(cfg) && ok;
    if (cfg.runFrame)
        ok = renderbench::runFrameBenchmark(cfg) && ok;
    if (cfg.runCull)
        ok = renderbench::runCullBenchmark(cfg) && ok;
    if (cfg.runTwoCameras)
        ok = renderbench::runTwoCamerasBenchmark(cfg) && ok;
    if (cfg.runHidden)
        ok = renderbench::runHiddenBenchmark(cfg) && ok;
    if (!ok)
    {
        std::fprintf(stderr, "error: some frames were not drawn\n");
        return 1;
    }
    return 0;
}
