// SPDX-License-Identifier: MIT
// The experiments of osgtrilinear_bench_render (see its main file): the frame time of a lit
// scene (FrameExperiment.cpp), the cull time of a helix of small spheres (CullExperiment.cpp) and
// that of two cameras culling the helix on two threads (TwoCamerasExperiment.cpp), hidden paths
// beside the helix and the memory per object (HiddenExperiment.cpp).
#pragma once

#include <string>

namespace renderbench
{

struct Config
{
    bool quick = false;
    bool runFrame = true;
    bool runCull = true;
    bool runTwoCameras = false;
    // Part 1: a grid of gridX x gridZ spheres of rings x segments.
    int gridX = 4, gridZ = 4;
    int rings = 96, segments = 100;
    int frameWidth = 640, frameHeight = 480;
    int frameRounds = 5, framesPerRound = 10, warmupFrames = 2;
    std::string variant; ///< --variant: only this one (its key: a, b, c, ...)
    // Part 2: a helix of helixCount spheres.
    int helixCount = 2500;
    int helixRings = 6, helixSegments = 8;
    int cullWidth = 320, cullHeight = 240;
    int cullRounds = 5, cullFramesPerRound = 10;
    /** --shadowed: the cull part again with the helix in an osgShadow::ShadowedScene
     *  (ViewDependentShadowMap, a directional sun), as applications draw a sunlit scene. */
    bool shadowed = false;
    /** The cull variant whose steady frames callgrind instruments (--profile KEY). */
    std::string profileVariant;
    // Part 4 (--hidden N): N objects hidden by a Switch beside the visible helix.
    bool runHidden = false;
    int hiddenCount = 20000;
    int hiddenFrames = 20; ///< per round (within the grace period)
    // Part 5 (--memory N): resident memory of N objects, each kind in a process of its own.
    bool runMemory = false;
    int memoryCount = 22500;
};

/** Part 1: prints its tables; false when a frame was not drawn or the setup failed. */
bool runFrameBenchmark(const Config& cfg);

/** Part 2: prints its tables; false when a frame was not drawn or the setup failed. */
bool runCullBenchmark(const Config& cfg);

/** Part 4 (--hidden N): prints its tables; false when a frame was not drawn or the setup failed. */
bool runHiddenBenchmark(const Config& cfg);

/** Part 5 (--memory N): forks a process per kind; false when one failed. Runs before any viewer
 *  of this process. */
bool runMemoryBenchmark(const Config& cfg);

/** Part 3 (--two-cameras): prints its tables; false when a frame was not drawn, the setup failed
 *  or the viewer does not cull per camera. */
bool runTwoCamerasBenchmark(const Config& cfg);

} // namespace renderbench
