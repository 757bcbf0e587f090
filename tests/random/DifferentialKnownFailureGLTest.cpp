// A failing case of the differential test that the nodekit does not pass yet, kept apart from
// CI (ctest label known-failure) until it is fixed; see the issue 24 notes.

#include "DifferentialRun.h"

#include <gtest/gtest.h>

using namespace randomgraph;

// Seed 9 then seed 10, each in new viewers (contexts 0, 1, 2 again). Seed 9 removes its only
// deformation from the graph at frame 1 and its viewers close with no deformation in their
// graphs: DeformationNode::releaseGLObjects, the only place that releases the nodekit's shared
// programs for a context, is not reached, and the default programs keep the per-context program
// of the closed context 0. Seed 10's new context 0 reuses it: glLinkProgram of
// "osgTrilinear_default_precise" fails ("vertex shader lacks `main'") and its deformed content
// is not drawn (24 pixels missing at frame 0). runScenario() otherwise releases every node's
// GL objects before its viewers close, which hides this from the random run.
TEST(DifferentialKnownFailureGLTest, SharedProgramsOfAClosedContextWithoutDeformations)
{
    Scenario first = keepOps(generateScenario(9), {0, 1, 2, 3, 4, 5, 11});
    first.frames = 2;
    const RunResult a = runScenario(first, -1, false);
    EXPECT_FALSE(a.failed);
    const RunResult b = runScenario(generateScenario(10), -1, false);
    EXPECT_FALSE(b.failed) << b.failedPath << " picture of frame " << b.failedFrame
                           << ": silhouette " << b.difference.silhouette;
}
