// SPDX-License-Identifier: MIT
// The paper's experiments on this machine (llvmpipe), in one run:
//
// 1. The experiment table: the paper's three scenes, spheres (185 objects, 1.5M triangles),
//    helix (4617 objects, 164k triangles) and helix (2566 objects, 656k triangles), all built by
//    the helix example's scene (examples/osgtrilinear_helix/HelixScene.h: each sphere under its
//    own non-linear TrilinearTransform, all below one global bending DeformationGrid), scaled by
//    --scale (object count; the triangles per object stay the paper's). Frame rate with linear
//    transforms (a MatrixTransform per sphere, plain OSG), with the trilinear deformation (the
//    nodekit) and with a bare minimal trilinear shader (eight texelFetch and the polynomial, the
//    global grid only: the limit), cull time (the composition's home) apart from draw time.
// 2. The depth sweep: one mesh below a chain of 1, 4, 16, 32 nested non-linear DeformationGrids,
//    per-vertex cost of a frame against a naive CPU approach that deforms the vertices once per
//    hierarchy level per frame (math::Grid::evaluate batch per level).
//
// Writes a markdown table to stdout and to <out>/paper_table.md, and a PNG bar chart of the
// depth sweep to <out>/paper_depth.png. Not a test: run it in Release. --quick is what the smoke
// test runs. The parts are in paper/, what the benchmarks share in common/.
#include "PaperBenchmark.h"

#include "BenchSupport.h"
#include "CommandLine.h"

#include <osgDB/FileUtils>

#include <cstdio>
#include <string>
#include <vector>

namespace
{

// Writes the report's markdown into path; false when it cannot.
bool writeMarkdown(const std::string& path)
{
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f)
        return false;
    std::fputs(paperbench::markdown().c_str(), f);
    std::fclose(f);
    return true;
}

// Reads the command line into cfg: -1 to go on, else the exit status.
int parseArguments(int argc, char** argv, paperbench::Config& cfg)
{
    benchsupport::CommandLine line(
        argc, argv,
        "usage: osgtrilinear_bench_paper [--quick] [--scale S] [--out DIR] [--rounds N]\n"
        "  [--frames N] [--size W H] [--sweep-mesh RINGS SEGMENTS]");
    return line.parse(
        [&](const std::string& a)
        {
            if (a == "--quick")
            {
                cfg.quick = true;
                cfg.scale = 0.01;
                cfg.width = 160;
                cfg.height = 120;
                cfg.rounds = 1;
                cfg.frames = 1;
                cfg.sweepRings = 16;
                cfg.sweepSegments = 32;
                cfg.depths = {1, 4};
                cfg.cpuRepeats = 1;
                return true;
            }
            if (a == "--scale")
                return line.real(cfg.scale, 0.0, 1.0);
            if (a == "--out")
                return line.text(cfg.out);
            if (a == "--rounds")
                return line.integer(cfg.rounds);
            if (a == "--frames")
                return line.integer(cfg.frames);
            if (a == "--size")
                return line.integer(cfg.width) && line.integer(cfg.height);
            if (a == "--sweep-mesh")
                return line.integer(cfg.sweepRings) && line.integer(cfg.sweepSegments);
            return false;
        });
}

} // namespace

int main(int argc, char** argv)
{
    // Before the first frame and before any viewer.
    benchsupport::applyMallocSettings();

    paperbench::Config cfg;
    const int status = parseArguments(argc, argv, cfg);
    if (status >= 0)
        return status;
    if (!osgDB::makeDirectory(cfg.out))
    {
        std::fprintf(stderr, "error: cannot create %s\n", cfg.out.c_str());
        return 1;
    }
    const benchsupport::Clock::time_point start = benchsupport::Clock::now();

    // The paper's rows; tessellations that give its triangles per object (2 * rings * segments).
    const std::vector<paperbench::PaperRow> rows = {{"spheres", 185, 1500000, 64, 63, 0.5},
                                                    {"helix", 4617, 164000, 3, 6, 0.5},
                                                    {"helix", 2566, 656000, 8, 16, 0.5}};
    std::vector<paperbench::RowResult> results;
    bool ok = true;
    for (const paperbench::PaperRow& row : rows)
    {
        results.push_back(paperbench::runRow(cfg, row));
        ok = ok && results.back().ok;
    }
    const paperbench::AttachResult attach = paperbench::runAttachRow(cfg);
    const paperbench::Sweep sweep = paperbench::runSweep(cfg);
    ok = ok && attach.ok && sweep.ok;

    paperbench::reportHeader(cfg);
    paperbench::reportTable(rows, results);
    paperbench::reportAnimated(results, attach);
    paperbench::reportSweep(cfg, sweep);
    const std::string chart = cfg.out + "/paper_depth.png";
    const bool chartOk = paperbench::writeChart(sweep, chart);
    paperbench::emit("\nChart: %s (bars per depth 1, 4, 16, 32 left to right, ticks = levels: "
                     "blue = our frame ns/vertex, orange = naive frame ns/vertex (linear frame + "
                     "CPU deformation), green dashes = linear frame).\n\n",
                     chart.c_str());
    paperbench::emit("Total run time: %.1f s.\n",
                     benchsupport::elapsedMs(start, benchsupport::Clock::now()) / 1000.0);

    const std::string table = cfg.out + "/paper_table.md";
    if (!writeMarkdown(table))
    {
        std::fprintf(stderr, "error: cannot write %s\n", table.c_str());
        return 1;
    }
    if (!chartOk)
    {
        std::fprintf(stderr, "error: cannot write %s\n", chart.c_str());
        return 1;
    }
    if (!ok)
    {
        std::fprintf(stderr, "error: some frames were not drawn\n");
        return 1;
    }
    return 0;
}
