// SPDX-License-Identifier: MIT
// The parts of osgtrilinear_bench_paper (see its main file): the experiment table
// (TableExperiment.cpp), the depth sweep and its chart (DepthSweep.cpp) and the markdown report
// (PaperReport.cpp).
#pragma once

#include "FrameTiming.h"

#include <string>
#include <vector>

namespace paperbench
{

struct Config
{
    bool quick = false;
    double scale = 1.0; // the paper's sizes: about 20-30 s here; --scale 0.1 for a quicker run
    int width = 640, height = 480;
    int rounds = 4, frames = 5, warmup = 1;
    int sweepRings = 160, sweepSegments = 320; // ~51k vertices, ~102k triangles
    std::vector<int> depths{1, 4, 16, 32};
    int cpuRepeats = 7;
    std::string out = ".";
};

using benchsupport::Variant;

/** A row of the paper's experiment table. */
struct PaperRow
{
    const char* name;
    int objects;   ///< the paper's
    int triangles; ///< the paper's
    int rings, segments;
    double sphere; ///< radius of a sphere in the helix layout
};

struct RowResult
{
    std::string name;
    int objects = 0;
    long triangles = 0;
    Variant linear, trilinear, minimal;
    Variant linearAnimated, trilinearAnimated; ///< the top node changes every frame
    Variant filtered;                          ///< the minimal shader with one filtered fetch
    bool ok = true;                            ///< every frame was drawn
};

/** The paper's attachment case. */
struct AttachResult
{
    int spheres = 0;
    Variant linear, attached;
    bool ok = true;
};

struct DepthResult
{
    int depth = 0;
    Variant gpu;
    double cpuMs = 0.0; ///< the naive CPU deformation of all levels, one frame (best of N)
};

struct Sweep
{
    unsigned int vertices = 0, triangles = 0;
    Variant linear;
    std::vector<DepthResult> rows;
    bool ok = true;
};

/** The backend and GL renderer of the first viewer, for the report's header. */
extern std::string g_renderer;

RowResult runRow(const Config& cfg, const PaperRow& row);
AttachResult runAttachRow(const Config& cfg);
Sweep runSweep(const Config& cfg);

/** The grouped bar chart of the sweep as a PNG; false when it could not be written. */
bool writeChart(const Sweep& sweep, const std::string& path);

/** printf to stdout and into the markdown report. */
void emit(const char* format, ...) __attribute__((format(printf, 1, 2)));
/** All that emit() wrote. */
const std::string& markdown();

void reportHeader(const Config& cfg);
void reportTable(const std::vector<PaperRow>& rows, const std::vector<RowResult>& results);
void reportAnimated(const std::vector<RowResult>& results, const AttachResult& attach);
void reportSweep(const Config& cfg, const Sweep& sweep);

} // namespace paperbench
