// Failing cases of the differential test that the nodekit does not pass yet, kept apart from CI
// (ctest label known-failure) until they are fixed.

#include "DifferentialRun.h"

#include <gtest/gtest.h>

using namespace randomgraph;

// Seeds 816 and 1077 (the second 10-minute run): one non-linear TrilinearTransform (PRECISE,
// DIRECT normals) over a sphere, its domain grown unevenly at the last frame (half extents
// 1.14, 1.00, 0.81 for 816). The GPU picture's silhouette is exact but its shading differs from
// plain OSG drawing the exact evaluation (J n normals) by a mean colour of 0.023 (limit 0.02);
// the CPU path's picture passes, and the graph built at once fails the same way (not a stale
// state). Cause not found: the GPU path's lighting of strongly anisotropic Jacobians, or the
// tail of the limit.
TEST(DifferentialKnownFailureGLTest, Seed816ShadingOfAnUnevenlyGrownDomain)
{
    Scenario s = keepOps(generateScenario(816), {0, 1, 10, 16, 17});
    s.frames = 3;
    const RunResult r = runScenario(s);
    EXPECT_FALSE(r.failed) << r.failedPath << " picture of frame " << r.failedFrame
                           << ": mean colour " << r.difference.meanColour;
}

TEST(DifferentialKnownFailureGLTest, Seed1077ShadingOfAnUnevenlyGrownDomain)
{
    Scenario s = keepOps(generateScenario(1077), {0, 1, 2, 3, 6, 7, 12, 13, 18});
    s.frames = 2;
    const RunResult r = runScenario(s);
    EXPECT_FALSE(r.failed) << r.failedPath << " picture of frame " << r.failedFrame
                           << ": mean colour " << r.difference.meanColour;
}
