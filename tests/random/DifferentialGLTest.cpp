// SPDX-License-Identifier: MIT
// The randomized differential test of whole graphs (issue 24, point 1): random DAGs of
// transforms, deformations (cuboids, trilinear, Catmull-Rom and B-spline grids), Switches and
// LODs with shared children and the drop-in corpus's state, edited frame after frame, against
// the exact evaluation of every path drawn by plain OSG (DifferentialRun.h, PathOracle.h).
//
// CI runs a fixed list of seeds (RandomGraphs); scripts/differential.sh runs more for a given
// time or count through OSGTRILINEAR_DIFFERENTIAL_{SEED,COUNT,SECONDS}, or one case through
// OSGTRILINEAR_DIFFERENTIAL_CASE. A failing seed is shrunk and printed as a regression case to
// add below.

#include "DifferentialRun.h"

#include <support/ImageCompare.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using namespace randomgraph;

namespace
{

long envNumber(const char* name, long fallback)
{
    const char* v = std::getenv(name);
    return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

std::string explain(const RunResult& r)
{
    std::ostringstream o;
    o << r.failedPath << " picture of frame " << r.failedFrame << ": silhouette "
      << r.difference.silhouette << ", mean colour " << r.difference.meanColour << " (covered "
      << r.difference.coveredExpected << " expected, " << r.difference.coveredActual << " drawn, "
      << r.difference.coveredOne << " in one only, " << r.difference.coveredBoth
      << " in both); compositions " << r.compositions << " (" << r.cappedCompositions
      << " capped), largest composition error " << r.largestCompositionError;
    return o.str();
}

// A shrunk scenario: the seed's operations with these ids, over frames frames.
Scenario regressionCase(std::uint32_t seed, int frames, const std::vector<int>& ids)
{
    Scenario s = keepOps(generateScenario(seed), ids);
    s.frames = frames;
    return s;
}

// A case given as OSGTRILINEAR_DIFFERENTIAL_CASE="seed frames id,id,..." (a regression case's
// numbers) or "seed" (the whole scenario of a seed).
bool givenCase(Scenario& s)
{
    const char* spec = std::getenv("OSGTRILINEAR_DIFFERENTIAL_CASE");
    if (!spec || !*spec)
        return false;
    std::istringstream in(spec);
    std::uint32_t seed = 0;
    int frames = 0;
    std::string list;
    in >> seed >> frames >> list;
    std::vector<int> ids;
    std::istringstream items(list);
    for (std::string item; std::getline(items, item, ',');)
        ids.push_back(std::atoi(item.c_str()));
    s = list.empty() ? generateScenario(seed) : regressionCase(seed, frames, ids);
    return true;
}

// The CI budget: 120 graphs took 23 s on llvmpipe (EGL) on an idle two-core machine, 80 s on a
// busy one (measured), 11 s of CPU time. Attachments and PagedLODs made a graph 17 % dearer
// (12.9 s of CPU for the 120): 104 graphs keep the budget. The sanitizer build (several times
// slower) runs the first 20 of them: what it adds is memory and undefined behaviour checks of
// the same code paths, not more pictures.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
const long CiGraphs = 20;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
const long CiGraphs = 20;
#else
const long CiGraphs = 104;
#endif
#else
const long CiGraphs = 104;
#endif

} // namespace

TEST(DifferentialGLTest, RandomGraphs)
{
    const long first = envNumber("OSGTRILINEAR_DIFFERENTIAL_SEED", 1);
    const long count = envNumber("OSGTRILINEAR_DIFFERENTIAL_COUNT", CiGraphs);
    const long seconds = envNumber("OSGTRILINEAR_DIFFERENTIAL_SECONDS", 0);
    const auto start = std::chrono::steady_clock::now();
    Scenario given;
    if (givenCase(given))
    {
        std::printf("%s", describe(given).c_str());
        const RunResult r = runScenario(given);
        if (r.failed)
        {
            testsupport::writeOracleImages(r.outcome, "case");
            const RunResult fresh = runScenario(builtAtOnce(given, r.failedFrame));
            std::printf("[differential] the graph of frame %d built at once: %s\n", r.failedFrame,
                        fresh.failed ? explain(fresh).c_str() : "passes");
        }
        EXPECT_FALSE(r.failed) << explain(r);
        return;
    }
    unsigned int graphs = 0, frames = 0, paths = 0, deformed = 0, nested = 0, failures = 0;
    unsigned int attached = 0, paged = 0, pagerFrames = 0, twisted = 0, morphed = 0,
                 shadowedTwisted = 0, controlled = 0;
    double worstSilhouette = 0.0, worstColour = 0.0;
    for (long seed = first;; ++seed)
    {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (seconds > 0 ? elapsed >= double(seconds) : seed >= first + count)
            break;
        const Scenario s = generateScenario(std::uint32_t(seed));
        const RunResult r = runScenario(s);
        ++graphs;
        frames += r.frames;
        paths += r.paths;
        deformed += r.deformedPaths;
        nested += r.nestedPaths;
        attached += r.attachedPaths;
        paged += r.pagedPaths;
        twisted += r.twistedPaths;
        morphed += r.morphedPaths;
        controlled += r.controlledPaths;
        shadowedTwisted += r.shadowedTwistedPaths;
        pagerFrames += r.pagerFrames;
        worstSilhouette = std::max(worstSilhouette, r.worstSilhouette);
        worstColour = std::max(worstColour, r.worstMeanColour);
        if (!r.failed)
            continue;
        ++failures;
        testsupport::writeOracleImages(r.outcome, "seed" + std::to_string(seed));
        // The first failures are shrunk (each costs up to a few hundred reruns); the others are
        // reported as they are.
        if (failures > 3)
        {
            ADD_FAILURE() << "seed " << seed << " fails: " << explain(r) << " (not shrunk)";
            continue;
        }
        const Scenario shrunk = shrinkScenario(s);
        const RunResult again = runScenario(shrunk);
        ADD_FAILURE() << "seed " << seed << " fails: " << explain(r) << "\nshrunk to "
                      << shrunk.ops.size() << " ops, " << shrunk.frames
                      << " frames (fails: " << (again.failed ? explain(again) : "no") << "):\n"
                      << describe(shrunk) << "regression case: seed " << seed << ", frames "
                      << shrunk.frames << ", ops " << idList(shrunk);
    }
    std::printf(
        "[differential] %u graphs, %u frames (each: GPU and CPU pictures against the "
        "oracle), %u paths drawn (%u deformed, %u nested, %u below an attachment, %u "
        "below a morph-hosted UpdateAttachment, %u below a twist, %u of them shadowed, %u below a "
        "strength or border rule, %u "
        "through a PagedLOD; %u frames waited for the pager), %u failed; worst passing "
        "silhouette %.4f, mean colour %.4f\n",
        graphs, frames, paths, deformed, nested, attached, morphed, twisted, shadowedTwisted,
        controlled, paged, pagerFrames, failures, worstSilhouette, worstColour);
    EXPECT_EQ(failures, 0u);
    EXPECT_GT(deformed, 0u);
    EXPECT_GT(nested, 0u);
    EXPECT_GT(attached, 0u);
    EXPECT_GT(paged, 0u);
    EXPECT_GT(morphed, 0u);
    EXPECT_GT(shadowedTwisted, 0u);
    EXPECT_GT(controlled, 0u);
}

// The comparison sees an ignored edit: the edit reaches the oracle's graph but not the rendered
// ones. A grid below the root over one sphere, reshaped at frame 1.
TEST(DifferentialGLTest, IgnoredEditFails)
{
    Scenario s;
    s.frames = 2;
    Op grid;
    grid.id = 0;
    grid.kind = NodeKind::Grid;
    grid.seed = 7;
    Op geode;
    geode.id = 1;
    geode.kind = NodeKind::Geode;
    geode.seed = 11;
    Op link1;
    link1.id = 2;
    link1.type = OpType::Link;
    link1.a = -1;
    link1.b = 0;
    Op link2;
    link2.id = 3;
    link2.type = OpType::Link;
    link2.a = 0;
    link2.b = 1;
    Op reshape;
    reshape.id = 4;
    reshape.type = OpType::Reshape;
    reshape.frame = 1;
    reshape.a = 0;
    reshape.seed = 5;
    s.ops = {grid, geode, link1, link2, reshape};
    const RunResult honest = runScenario(s);
    EXPECT_FALSE(honest.failed) << explain(honest);
    EXPECT_EQ(honest.frames, 2u);
    const RunResult ignored = runScenario(s, reshape.id);
    EXPECT_TRUE(ignored.failed);
    EXPECT_EQ(ignored.failedFrame, 1);
}

// Regression cases: failing seeds shrunk by shrinkScenario().

// Seed 24: BentCuboid > Grid > Group > Switch > Geode, the Switch's child turned off at frame 1.
// The CPU path still drew it: the bake (Bake.cpp) copied a Switch (or an LOD) and added the
// baked children again, which reset the values to on (and an LOD's ranges).
TEST(DifferentialGLTest, Seed24SwitchedOffChildInCpuBake)
{
    const RunResult r = runScenario(regressionCase(24, 2, {0, 1, 2, 3, 4, 5, 10, 11, 22, 23, 26}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 2u);
}

// Seed 3: five nested non-linear deformations (Grid > linear cuboid > Grid > Grid > Grid >
// sphere) after a re-parent at frame 1. Composed within the tolerance (error 0.0019), yet 3 of
// the 166 covered pixels flip: the case that sets the edge-shift budget (DifferentialRun.cpp).
TEST(DifferentialGLTest, Seed3FiveNestedDeformations)
{
    const RunResult r = runScenario(regressionCase(3, 2, {0, 1, 2, 3, 4, 5, 6, 8, 9, 12, 13, 20}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 2u);
    EXPECT_GT(r.compositions, 0u);
}

// Seed 220 (the 10-minute run): a checker-textured square below a non-linear cuboid over a grid
// made Catmull-Rom at frame 2, a corner moved at frame 3. Composed within the tolerance; the
// texture's edges move with the silhouette's: the case that sets the nested mean colour limit.
TEST(DifferentialGLTest, Seed220TexturedSquareBelowNestedCubicGrid)
{
    const RunResult r =
        runScenario(regressionCase(220, 4, {0, 1, 2, 3, 6, 7, 8, 9, 10, 11, 14, 16}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 4u);
    EXPECT_GT(r.compositions, 0u);
}

// Seed 636 (the 10-minute run): MatrixTransform > Group > Grid > LOD > Geode, the LOD's child
// put out of range at frame 1. The CPU path still drew it: the signature of the baked copy
// (SubgraphSignature.cpp) held Switch values but no LOD ranges, so the copy was not made again.
TEST(DifferentialGLTest, Seed636LodChildOutOfRangeInCpuBake)
{
    const RunResult r = runScenario(regressionCase(636, 2, {0, 1, 2, 3, 6, 7, 8, 9, 10, 11, 20}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 2u);
}

// Seeds 816 and 1077 (the second 10-minute run): a TrilinearTransform over a sphere, its domain
// grown unevenly at the last frame (half extents 1.14, 1.00, 0.81 for 816). The GPU picture's
// shading differed by a mean colour of 0.023 (limit 0.02). The generator's "bent" cuboid is
// affine (the corners of its shape, a rotation plus one wave per axis along one other axis,
// form a parallelepiped), so the node takes OSG's matrix path, where normals follow the normal
// matrix, the inverse transpose (DESIGN.md section 1: osg::Transform's semantics); the oracle
// transformed them as vectors (J n), which differs once the map is not conformal (read back per
// vertex: up to 0.16 rad). The oracle now treats linear parts outside the non-linear
// deformations as OSG's matrix path does.
TEST(DifferentialGLTest, Seed816NormalsOfANonConformalLinearCuboid)
{
    const RunResult r = runScenario(regressionCase(816, 3, {0, 1, 10, 16, 17}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 3u);
}

TEST(DifferentialGLTest, Seed1077NormalsOfANonConformalLinearCuboid)
{
    const RunResult r = runScenario(regressionCase(1077, 2, {0, 1, 2, 3, 6, 7, 12, 13, 18}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 2u);
}

// Seed 1 (the first run with PagedLODs): DeformationGrid > PagedLOD, its child a file. On the
// CPU path the bake's copy of the PagedLOD requested the file and the DatabasePager merged the
// child into the copy, where it was drawn undeformed (1414 pixels drawn, 915 expected); the
// original never got it, so the subgraph was never baked again. The copy now hands the loaded
// child to the original (Bake.cpp, PagedCopy).
TEST(DifferentialGLTest, Seed1PagedChildBelowAGridOnTheCpuPath)
{
    const RunResult r = runScenario(regressionCase(1, 1, {2, 3, 31, 32}));
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 1u);
    EXPECT_GT(r.pagedPaths, 0u);
}

// Seed 77 (the first run with shadow casting masks): DeformationGrid > DeformationGrid > Switch >
// sphere, through ViewDependentShadowMap; the sphere's node mask leaves out the ShadowedScene's
// casting bit, so nothing casts. Plain OSG draws the floor and sphere lit; the nodekit drew both
// black (mean colour 0.35): the outermost deformation's box-only leaf (which lets VDSM's
// perspective fit read the deformed box) went into the shadow camera's render stage although the
// traversal mask had left every drawable below out, VDSM fitted its shadow map to that box, and
// every receiver lay beyond the fit's far plane. The leaf now goes in only when the step drew
// something below (NonLinearImplementation.cpp).
TEST(DifferentialGLTest, Seed77NoCasterBelowTwoGridsThroughVdsm)
{
    const Scenario s = regressionCase(77, 2, {0, 1, 2, 3, 4, 5, 18, 19, 31});
    ASSERT_EQ(s.pass, Pass::ViewDependentShadowMap);
    const RunResult r = runScenario(s);
    EXPECT_FALSE(r.failed) << explain(r);
    EXPECT_EQ(r.frames, 2u);
    EXPECT_GT(r.deformedPaths, 0u);
}

// Seed 341 (the first long run with attachments): BentTrilinearTransform (linear) and an
// Attachment over one shared sphere, a DeformationGrid over another; at frame 1 the grid's point
// moves and the attachment's host is posed, so both CPU-path copies are baked again in one cull.
// The CPU picture's draw crashed inside llvmpipe (OSMesa and EGL alike), reading 0x3cc, the
// normals' offset in the 81-vertex square's buffer object. OSG 3.6's VertexArrayState skips
// setting an array whose address and modified count equal those of the array it set last: the
// first copy's old arrays were freed, the second copy's new arrays took their addresses, and the
// second copy was drawn through the freed arrays' pointers into a deleted buffer object (a GL
// trace showed its vertex and normal pointers never set). The CPU path's copies now set every
// array at their first draw (cpu/CpuDeformation.cpp, FirstDrawSetsArrays). The bare viewers
// (HeadlessViewer's own resync at each frame's draw taken away, as in an application's viewer)
// crash without it; the run with HeadlessViewer's resync checks that one as well.
TEST(DifferentialGLTest, Seed341TwoCpuCopiesBakedAgainInOneCull)
{
    for (const bool bare : {true, false})
    {
        const RunResult r = runScenario(generateScenario(341), -1, true, bare);
        EXPECT_FALSE(r.failed) << (bare ? "bare viewers: " : "") << explain(r);
        EXPECT_GT(r.frames, 1u);
        EXPECT_GT(r.attachedPaths, 0u);
    }
}

// Seed 9 then seed 10, each in new viewers (contexts 0, 1, 2 again). Seed 9 removes its only
// deformation from the graph at frame 1 and its viewers close with no deformation in their
// graphs. DeformationNode::releaseGLObjects was the only place that released the nodekit's
// shared programs for a context: the default programs kept the per-context program of the
// closed context 0, and seed 10's new context 0 reused it (glLinkProgram of
// "osgTrilinear_default_precise" failed, "vertex shader lacks `main'", and its deformed content
// was not drawn: 24 pixels missing at frame 0). Now a closing context releases its share of the
// shared programs itself. runScenario() otherwise releases every node's GL objects before its
// viewers close, which hides this from the random run.
TEST(DifferentialGLTest, SharedProgramsOfAClosedContextWithoutDeformations)
{
    Scenario first = keepOps(generateScenario(9), {0, 1, 2, 3, 4, 5, 11});
    first.frames = 2;
    const RunResult a = runScenario(first, -1, false);
    EXPECT_FALSE(a.failed);
    const RunResult b = runScenario(generateScenario(10), -1, false);
    EXPECT_FALSE(b.failed) << b.failedPath << " picture of frame " << b.failedFrame
                           << ": silhouette " << b.difference.silhouette;
}
