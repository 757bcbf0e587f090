// SPDX-License-Identifier: MIT
// Part 3 of osgtrilinear_bench_render (--two-cameras): the cull of row GN of part 2 (non-linear
// TrilinearTransforms below the global grid) by two cameras culled on two threads at once
// (CullThreadPerCameraDrawThreadPerContext, a slave camera on the master's context) against one
// camera (the same viewer, the slave's cull mask 0: it culls nothing), in interleaved rounds;
// row M of part 2 (plain MatrixTransforms, no lock of the nodekit) the same way, as the control.
// Culls that wait for each other (one lock for every deformation's cull step) show as a span of
// the two culls nearer the sum of their times than the control's; what the machine costs (two
// cores shared with the draw threads and whatever else runs) shows in the control too.
#include "RenderBenchmark.h"

#include "HelixScene.h"

#include "BenchSupport.h"
#include "FrameTiming.h"

#include <osgTrilinear/headless/Headless>

#include <osg/Stats>

#include <OpenThreads/Thread>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace renderbench
{

namespace
{

using namespace benchsupport;

// One camera's cull in one frame, as osgViewer's Renderer records it (seconds).
struct CameraCull
{
    double begin = 0.0, end = 0.0, taken = 0.0;
    bool ok = false;
};

CameraCull cullOf(osg::Camera& camera, unsigned int frame)
{
    CameraCull c;
    osg::Stats* stats = camera.getStats();
    c.ok = stats && stats->getAttribute(frame, "Cull traversal begin time", c.begin) &&
           stats->getAttribute(frame, "Cull traversal end time", c.end) &&
           stats->getAttribute(frame, "Cull traversal time taken", c.taken);
    return c;
}

struct Row
{
    const char* key;
    const char* description;
    unsigned int variant; ///< child of the helix's switch
    bool twoCameras;
    std::vector<double> master, slave, span, frame; ///< ms per timed frame
    unsigned int compositions = 0;
};

// A second camera on the master's context with a view turned a little about the line of sight
// (both see the whole helix), its cull timed as the master's.
osg::Camera* addSlave(osgTrilinear::HeadlessViewer& viewer)
{
    osg::Camera* slave = viewer.addSlaveCamera(osg::Matrixd::rotate(0.2, 0.0, 0.0, 1.0));
    if (!slave->getStats())
        slave->setStats(new osg::Stats("slave camera"));
    slave->getStats()->collectStats("rendering", true);
    return slave;
}

bool timeRow(osgTrilinear::HeadlessViewer& viewer, osg::Switch& sw, osg::Camera& slave, Row& row,
             int frames)
{
    osg::Camera& master = *viewer.getCamera();
    sw.setSingleChildOn(row.variant);
    slave.setCullMask(row.twoCameras ? master.getCullMask() : 0u);
    // (The first frame after a switch makes the slave's per-view state anew.)
    bool ok = renderTimed(viewer).ok;
    for (int i = 0; i < frames; ++i)
    {
        const FrameSample s = renderTimed(viewer);
        const unsigned int frame = viewer.getViewer()->getFrameStamp()->getFrameNumber();
        const CameraCull m = cullOf(master, frame);
        const CameraCull c = cullOf(slave, frame);
        ok = ok && s.ok && m.ok && c.ok;
        row.master.push_back(1000.0 * m.taken);
        row.slave.push_back(1000.0 * c.taken);
        row.span.push_back(1000.0 * (std::max(m.end, c.end) - std::min(m.begin, c.begin)));
        row.frame.push_back(s.wallMs);
        row.compositions += s.compositions;
    }
    return ok;
}

} // namespace

bool runTwoCamerasBenchmark(const Config& cfg)
{
    HelixScene scene = buildHelix(cfg);
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        makeHelixViewer(cfg, scene, osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext);
    if (!viewer)
        return false;
    osg::Camera* slave = addSlave(*viewer);
    viewer->setSceneData(scene.sw.get());

    const int RowCount = 4;
    const std::vector<double> none;
    Row rows[RowCount] = {{"M1", "(M) plain MatrixTransforms, one camera (the slave's cull mask 0)",
                           PlainM, false, none, none, none, none},
                          {"M2",
                           "(M) plain MatrixTransforms, two cameras, each culled on its own thread",
                           PlainM, true, none, none, none, none},
                          {"GN1", "(GN) non-linear TrilinearTransforms, one camera", GridN, false,
                           none, none, none, none},
                          {"GN2", "(GN) non-linear TrilinearTransforms, two cameras", GridN, true,
                           none, none, none, none}};
    bool ok = true;
    for (unsigned int v : {unsigned(PlainM), unsigned(GridN)})
    {
        // (The programs are made and the inner stages composed in the first frames.)
        scene.sw->setSingleChildOn(v);
        ok = renderTimed(*viewer).ok && renderTimed(*viewer).ok && ok;
    }
    for (int round = 0; round < cfg.cullRounds; ++round)
        for (int k = 0; k < RowCount; ++k)
            ok = timeRow(*viewer, *scene.sw, *slave, rows[(k + round) % RowCount],
                         cfg.cullFramesPerRound) &&
                 ok;
    const bool threaded = viewer->getViewer()->getThreadingModel() ==
                          osgViewer::ViewerBase::CullThreadPerCameraDrawThreadPerContext;
    releaseDefaultPrograms(*viewer);

    std::printf("## 3. Two cameras culled on two threads\n\n");
    std::printf("Scene: rows M and GN of part 2 (%d spheres). Viewport %dx%d, %s, a slave camera "
                "on the master's context turned 0.2 rad about "
                "the line of sight; %d processors. Cull = each camera's \"Cull traversal time "
                "taken\"; span = from the first camera's cull begin to the last one's end. %d "
                "rounds x %d frames per row, interleaved, after a first frame per row.\n\n",
                cfg.helixCount, cfg.cullWidth, cfg.cullHeight,
                threaded ? "CullThreadPerCameraDrawThreadPerContext" : "NOT threaded per camera",
                OpenThreads::GetNumberOfProcessors(), cfg.cullRounds, cfg.cullFramesPerRound);
    std::printf("| row | what | median cull ms, master | median cull ms, slave | median span ms | "
                "p10-p90 span ms | span / (1) | median frame ms |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows)
    {
        const double span = median(r.span);
        const double one = median(rows[r.variant == PlainM ? 0 : 2].span);
        std::printf("| %s | %s | %.3f | %.3f | %.3f | %.3f-%.3f | %.2f | %.2f |\n", r.key,
                    r.description, median(r.master), median(r.slave), span, percentile(r.span, 0.1),
                    percentile(r.span, 0.9), one > 0.0 ? span / one : 0.0, median(r.frame));
    }
    auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
    const double m = ratio(median(rows[1].span), median(rows[0].span));
    const double gn = ratio(median(rows[3].span), median(rows[2].span));
    std::printf("\n| two-camera figure | value | note |\n|---|---:|---|\n");
    std::printf("| (GN2)/(GN1) span of two cameras / one camera | %.2f | 1: the culls overlap "
                "fully, 2: one waits for the other |\n",
                gn);
    std::printf("| (M2)/(M1), the same for plain OSG | %.2f | what the machine gives two cull "
                "threads |\n",
                m);
    std::printf("| ((GN2)/(GN1)) / ((M2)/(M1)) | %.2f | 1: the deformations' culls wait for "
                "each other no more than plain OSG's |\n",
                ratio(gn, m));
    std::printf("| (GN2) span / its two summed culls | %.2f | 0.5: fully parallel, 1: "
                "serialised |\n",
                ratio(median(rows[3].span), median(rows[3].master) + median(rows[3].slave)));
    unsigned int compositions = 0;
    for (const Row& r : rows)
        compositions += r.compositions;
    std::printf("| compositions during the timed frames | %u | 0 expected |\n\n", compositions);
    return ok && threaded;
}

} // namespace renderbench
