// SPDX-License-Identifier: MIT
// Parts 4 and 5 of osgtrilinear_bench_render: what hidden paths cost (--hidden N) and what a
// deformed object holds in memory (--memory N).
//
// 4. The cull of the visible helix (non-linear TrilinearTransforms below the global grid, GN;
//    MatrixTransforms, M, as the control) with N more objects of the same kind beside it under
//    an osg::Switch that was on for two frames and is off since (their paths kept for the grace
//    period), against the same helix without them: rounds alternate the two, the hidden objects
//    added again for each round (and removed after it, so their paths go). The mean over the
//    frames is compared (a sweep that visits hidden paths every few frames shows in the mean,
//    not in the median).
// 5. Resident memory (VmRSS) of a process holding N objects of one kind (M, GN) after its first
//    frames, less the same process before the scene was made: each kind in a process of its own
//    (forked before any GL context of this process exists).
#include "RenderBenchmark.h"

#include "HelixScene.h"

#include "BenchSupport.h"
#include "FrameTiming.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/Switch>

#include <valgrind/callgrind.h>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

namespace renderbench
{

namespace
{

using namespace benchsupport;

double mean(const std::vector<double>& v)
{
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

// The mean without the slowest 5% of the frames (a frame the shared machine took the core from;
// work done every few frames stays in it).
double trimmedMean(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    v.resize(v.size() - v.size() / 20);
    return mean(v);
}

// count objects of the kind (GN: below a grid of their own, M: in a group) on the helix's
// centres, repeated as needed.
osg::ref_ptr<osg::Group> makeObjects(const HelixScene& helix, bool deformed, int count)
{
    HelixScene scene;
    scene.sphere = helix.sphere;
    for (int i = 0; i < count; ++i)
        scene.centres.push_back(helix.centres[std::size_t(i) % helix.centres.size()]);
    osg::ref_ptr<osg::Group> g;
    if (deformed)
    {
        // The global grid of the helix (child GridN of its switch), copied: the same twist.
        const auto* global =
            dynamic_cast<const osgTrilinear::DeformationGrid*>(helix.sw->getChild(GridN));
        osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
        if (global)
            grid->setGrid(global->getGrid());
        scene.addTrilinearHelix(grid.get(), true);
        g = grid;
    }
    else
    {
        g = new osg::Group;
        scene.addMatrixHelix(g.get());
    }
    return g;
}

struct HiddenRow
{
    const char* key = "";
    std::vector<double> without, with;
    unsigned int cachedWith = 0, cachedAfter = 0;
};

bool measureHidden(const Config& cfg, osgTrilinear::HeadlessViewer& viewer, const HelixScene& scene,
                   HiddenRow& row, unsigned int child)
{
    const bool deformed = child == GridN;
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->setStateSet(scene.sw->getStateSet());
    root->addChild(scene.sw->getChild(child));
    viewer.setSceneData(root.get());
    bool ok = true;
    for (int i = 0; i < 3; ++i)
        ok = renderTimed(viewer).ok && ok;
    const int frames = cfg.quick ? 2 : cfg.hiddenFrames;
    // --profile KEY-alone, KEY-with: the frames of the first round's phase, the only ones
    // callgrind instruments (valgrind --tool=callgrind --instr-atstart=no).
    const std::string key = row.key;
    auto profiled = [&](const char* phase, int round)
    { return round == 0 && cfg.profileVariant == key + "-" + phase; };
    for (int round = 0; round < cfg.cullRounds; ++round)
    {
        if (profiled("alone", round))
            CALLGRIND_START_INSTRUMENTATION;
        for (int i = 0; i < frames; ++i)
        {
            const FrameSample s = renderTimed(viewer);
            ok = s.ok && ok;
            row.without.push_back(s.cullMs);
        }
        if (profiled("alone", round))
        {
            CALLGRIND_STOP_INSTRUMENTATION;
            std::printf("Profiled %d frames of %s alone\n\n", frames, row.key);
        }
        osg::ref_ptr<osg::Switch> hidden = new osg::Switch;
        hidden->addChild(makeObjects(scene, deformed, cfg.hiddenCount).get());
        root->addChild(hidden.get());
        // Seen in two frames, hidden since: their paths are kept for the grace period.
        ok = renderTimed(viewer).ok && ok;
        ok = renderTimed(viewer).ok && ok;
        hidden->setAllChildrenOff();
        ok = renderTimed(viewer).ok && ok;
        ok = renderTimed(viewer).ok && ok;
        if (profiled("with", round))
            CALLGRIND_START_INSTRUMENTATION;
        for (int i = 0; i < frames; ++i)
        {
            const FrameSample s = renderTimed(viewer);
            ok = s.ok && ok;
            row.with.push_back(s.cullMs);
        }
        if (profiled("with", round))
        {
            CALLGRIND_STOP_INSTRUMENTATION;
            std::printf("Profiled %d frames of %s with %d hidden\n\n", frames, row.key,
                        cfg.hiddenCount);
        }
        row.cachedWith = osgTrilinear::getDeformationStatistics().cachedPaths;
        // Out of the graph (and released): their paths go.
        root->removeChild(hidden.get());
        hidden = nullptr;
        for (int i = 0; i < 10; ++i)
            ok = renderTimed(viewer).ok && ok;
        row.cachedAfter = osgTrilinear::getDeformationStatistics().cachedPaths;
    }
    // Alone once more after the last round: each phase with hidden objects lies between two alone.
    for (int i = 0; i < frames; ++i)
    {
        const FrameSample s = renderTimed(viewer);
        ok = s.ok && ok;
        row.without.push_back(s.cullMs);
    }
    return ok;
}

// The heap in use (malloc's arenas and its mmapped blocks), KiB.
long heapKiB()
{
    const struct mallinfo2 m = mallinfo2();
    return long((m.uordblks + m.hblkhd) / 1024);
}

long residentKiB()
{
    FILE* f = std::fopen("/proc/self/status", "r");
    if (!f)
        return -1;
    char line[256];
    long kib = -1;
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, "VmRSS:", 6) == 0)
            kib = std::strtol(line + 6, nullptr, 10);
    std::fclose(f);
    return kib;
}

struct Growth
{
    long resident = -1, heap = -1; ///< KiB
};

// In a child process: the resident and heap growth of a scene of count objects of the kind
// after its first frames; -1 on failure.
Growth growthInChild(const Config& cfg, bool deformed, int count)
{
    Growth growth;
    int fds[2];
    if (pipe(fds) != 0)
        return growth;
    const pid_t pid = fork();
    if (pid < 0)
        return growth;
    if (pid == 0)
    {
        close(fds[0]);
        {
            Config small = cfg;
            small.helixCount = 2500;
            HelixScene scene = buildHelix(small);
            osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
                makeHelixViewer(small, scene, osgViewer::ViewerBase::SingleThreaded);
            if (viewer)
            {
                // The viewer's own first frame (context, programs) before the baseline.
                osg::ref_ptr<osg::Group> root = new osg::Group;
                root->setStateSet(scene.sw->getStateSet());
                viewer->setSceneData(root.get());
                renderTimed(*viewer);
                renderTimed(*viewer);
                const long before = residentKiB();
                const long heapBefore = heapKiB();
                root->addChild(makeObjects(scene, deformed, count).get());
                bool ok = true;
                for (int i = 0; i < 4; ++i)
                    ok = renderTimed(*viewer).ok && ok;
                const long after = residentKiB();
                if (ok && before >= 0 && after >= 0)
                {
                    growth.resident = after - before;
                    growth.heap = heapKiB() - heapBefore;
                }
            }
        }
        const ssize_t written = write(fds[1], &growth, sizeof growth);
        (void)written;
        close(fds[1]);
        _exit(0); // (no teardown: the figure is taken)
    }
    close(fds[1]);
    if (read(fds[0], &growth, sizeof growth) != ssize_t(sizeof growth))
        growth = Growth();
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return growth;
}

} // namespace

bool runMemoryBenchmark(const Config& cfg)
{
    const int count = cfg.quick ? 200 : cfg.memoryCount;
    // Three processes of each kind in turn; the medians (resident memory varies from process to
    // process by what the driver's threads hold at the moment it is read).
    std::vector<double> resident[2], heap[2];
    bool ok = true;
    for (int run = 0; run < (cfg.quick ? 1 : 3); ++run)
        for (int kind = 0; kind < 2; ++kind)
        {
            const Growth g = growthInChild(cfg, kind == 1, count);
            ok = ok && g.resident >= 0 && g.heap >= 0;
            resident[kind].push_back(double(g.resident));
            heap[kind].push_back(double(g.heap));
        }
    std::printf("## 5. Resident memory per object\n\n");
    std::printf("Scene: %d spheres of the helix's geometry (one shared), each under a "
                "MatrixTransform (M) or under a non-linear TrilinearTransform below one global "
                "grid (GN); each kind in processes of its own (forked, %d of each, in turn): "
                "VmRSS and the heap in use (mallinfo2) after 4 frames less before the objects "
                "were added (the viewer's first frames drawn); medians.\n\n",
                count, cfg.quick ? 1 : 3);
    std::printf("| row | resident growth KiB (each process) | resident per object KiB | heap per "
                "object KiB |\n|---|---|---:|---:|\n");
    const char* keys[2] = {"M", "GN"};
    for (int kind = 0; kind < 2; ++kind)
    {
        std::string each;
        for (double r : resident[kind])
            each += (each.empty() ? "" : ", ") + std::to_string(long(r));
        std::printf("| %s | %s | %.3f | %.3f |\n", keys[kind], each.c_str(),
                    median(resident[kind]) / count, median(heap[kind]) / count);
    }
    const double over = (median(resident[1]) - median(resident[0])) / count;
    const double overHeap = (median(heap[1]) - median(heap[0])) / count;
    std::printf("\n| memory figure | value | note |\n|---|---:|---|\n");
    std::printf("| (GN - M) resident per object | %.3f KiB | goal <= 2 KiB: %s |\n", over,
                ok && over <= 2.0 ? "met" : "NOT met");
    std::printf("| (GN - M) heap per object | %.3f KiB | |\n\n", overHeap);
    return ok;
}

bool runHiddenBenchmark(const Config& cfg)
{
    HelixScene scene = buildHelix(cfg);
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        makeHelixViewer(cfg, scene, osgViewer::ViewerBase::SingleThreaded);
    if (!viewer)
        return false;
    HiddenRow rows[2];
    rows[0].key = "M";
    rows[1].key = "GN";
    bool ok = true;
    // (--profile of one row's phase: that row only.)
    const std::string& profile = cfg.profileVariant;
    if (profile.empty() || profile.compare(0, 2, "M-") == 0)
        ok = measureHidden(cfg, *viewer, scene, rows[0], PlainM) && ok;
    if (profile.empty() || profile.compare(0, 3, "GN-") == 0)
        ok = measureHidden(cfg, *viewer, scene, rows[1], GridN) && ok;
    const int frames = cfg.quick ? 2 : cfg.hiddenFrames;
    std::printf("## 4. Hidden paths beside the visible helix\n\n");
    std::printf("Scene: the helix of %d spheres (row M: MatrixTransforms; row GN: non-linear "
                "TrilinearTransforms below the global grid), alone, then with %d more objects of "
                "the same kind under an osg::Switch that was on for two frames and is off since "
                "(grace period %u frames), %d rounds x %d frames each, alternating; the hidden "
                "objects are made anew for each round and removed after it. Cull = osgViewer "
                "camera stats; mean: over the frames without the slowest 5%% (what the shared "
                "machine took; "
                "work done every few frames stays in it).\n\n",
                cfg.helixCount, cfg.hiddenCount, osgTrilinear::getPathGraceFrames(), cfg.cullRounds,
                frames);
    std::printf("| row | mean cull ms alone | mean cull ms with %d hidden | with / alone (mean) | "
                "median alone | median with | with / alone (median) | untrimmed mean alone, "
                "with | cached paths with, after |\n",
                cfg.hiddenCount);
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const HiddenRow& r : rows)
    {
        const double alone = trimmedMean(r.without);
        const double medAlone = median(r.without);
        std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f, %.3f | %u, %u |\n",
                    r.key, alone, trimmedMean(r.with),
                    alone > 0.0 ? trimmedMean(r.with) / alone : 0.0, medAlone, median(r.with),
                    medAlone > 0.0 ? median(r.with) / medAlone : 0.0, mean(r.without), mean(r.with),
                    r.cachedWith, r.cachedAfter);
    }
    const double gnAlone = trimmedMean(rows[1].without);
    const double ratio = gnAlone > 0.0 ? trimmedMean(rows[1].with) / gnAlone : 0.0;
    std::printf("\n| hidden figure | value | note |\n|---|---:|---|\n");
    std::printf("| (GN) cull with %d hidden / alone | %.3f | goal <= 1.10: %s |\n\n",
                cfg.hiddenCount, ratio, ratio > 0.0 && ratio <= 1.10 ? "met" : "NOT met");
    releaseDefaultPrograms(*viewer);
    return ok;
}

} // namespace renderbench
