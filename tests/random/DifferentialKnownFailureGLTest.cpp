// Failing cases of the differential test that the nodekit does not pass yet, kept apart from CI
// (ctest label known-failure) until they are fixed.

#include "DifferentialRun.h"

#include <gtest/gtest.h>

using namespace randomgraph;

// Seed 341 (the first long run with attachments): BentTrilinearTransform (linear) and an
// Attachment over one shared sphere, a DeformationGrid over another; at frame 1 the grid's point
// moves and the attachment's host is posed, so both CPU-path copies are baked again in one cull.
// The CPU picture's draw then crashes: SIGSEGV inside llvmpipe's JIT code (OSMesa and EGL
// alike) reading address 0x3cc = 972 = 81 * 12, the offset of the normals in the buffer object of
// the baked 81-vertex square (its vertices come first), so an array drawn from a buffer offset
// with no buffer bound. The baked copies draw from buffer objects (their sources from display
// lists); with OSG_VERTEX_BUFFER_HINT=VERTEX_BUFFER_OBJECT or VERTEX_ARRAY_OBJECT it passes, and
// so it does under valgrind (no error reported). Ops that run nothing here (an unlinked Geode, a
// refused Toggle) are needed for it: memory reuse matters, as with a binding osg::State skips
// because a new GL buffer object has the address of one the replaced copy released (unbinding
// the buffer before each frame does not avoid it, so not only across frames). Cause not found.
// The whole scenario of the seed: the shrunk one (ops 0, 1, 6, 7, 10, 11, 12, 13, 16, 19, 20,
// 27-30, 2 frames) crashed too until main's cull changes of issue 21 moved the allocations.
TEST(DifferentialKnownFailureGLTest, Seed341CrashWhenTwoCpuCopiesAreBakedAgainInOneFrame)
{
    const RunResult r = runScenario(generateScenario(341));
    EXPECT_FALSE(r.failed) << r.failedPath << " picture of frame " << r.failedFrame;
}
