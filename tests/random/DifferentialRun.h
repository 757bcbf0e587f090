// SPDX-License-Identifier: MIT
// Runs a scenario frame by frame and compares every frame's pictures with the path oracle:
// the GPU path (each deformation in its own evaluation mode, PRECISE or HARDWARE) and the CPU
// path (setCpuDeformationForced), each in its own headless viewer that keeps the graph across
// the frames (so that a stale composition or an ignored edit shows), against plain OSG drawing
// the oracle of the same frame. A failing scenario is shrunk to a small one that still fails.
#pragma once

#include "RandomScenario.h"

#include <support/DropInOracle.h>

#include <string>
#include <vector>

namespace randomgraph
{

/** Where a scenario stopped matching, or what it checked. */
struct RunResult
{
    bool failed = false;
    int failedFrame = -1;
    std::string failedPath; ///< "gpu" or "cpu"
    testsupport::OracleDifference difference;
    testsupport::OracleOutcome outcome; ///< of the failed comparison, for its images
    unsigned int frames = 0;            ///< frames compared (each: GPU and CPU pictures)
    unsigned int paths = 0, deformedPaths = 0, nestedPaths = 0; ///< summed over frames
    unsigned int attachedPaths = 0, pagedPaths = 0;             ///< summed over frames
    unsigned int twistedPaths = 0, morphedPaths = 0;            ///< summed over frames
    unsigned int controlledPaths = 0;                           ///< summed over frames
    unsigned int shadowedTwistedPaths = 0; ///< twisted paths drawn in a shadowed pass
    unsigned int opsRun = 0, opsRefused = 0;
    unsigned int pagerFrames = 0; ///< frames drawn while the pager loaded PagedLOD children
    double worstSilhouette = 0.0, worstMeanColour = 0.0;   ///< over the frames that passed
    unsigned int compositions = 0, cappedCompositions = 0; ///< DeformationStatistics of the run
    double largestCompositionError = 0.0;
};

/** The measures that count a frame as failed (see DifferentialRun.cpp for their reasons). */
testsupport::OracleThresholds differentialThresholds();

/** The view: the content ball of the graph's root filling a small viewport. */
testsupport::OracleView differentialView();

/** Runs the scenario; oracleOnly, when given, is run on the oracle's copy of the graph but not
 *  on the rendered one (to show that an ignored edit fails). releaseAtEnd releases the GL
 *  objects of every node made before the viewers close (see DifferentialRun.cpp). bareViewers
 *  takes the initial draw callback of the GPU and CPU pictures' viewers away (HeadlessViewer's
 *  array resync at each frame's draw), so that they draw as an application's own viewer does. */
RunResult runScenario(const Scenario& s, int oracleOnly = -1, bool releaseAtEnd = true,
                      bool bareViewers = false);

/** Removes operations from a failing scenario while it still fails (at most maxRuns reruns). */
Scenario shrinkScenario(const Scenario& failing, int maxRuns = 400);

/** The graph of the scenario's frame built at once: every operation up to that frame moved into
 *  the build, one frame. When it passes where the scenario failed, the failure is the nodekit's
 *  state across frames (an edit not followed), not the graph. */
Scenario builtAtOnce(const Scenario& s, int frame);

/** The ids of a scenario's operations, as a regression case lists them. */
std::string idList(const Scenario& s);

} // namespace randomgraph
