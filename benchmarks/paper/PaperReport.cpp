// SPDX-License-Identifier: MIT
// The markdown report of osgtrilinear_bench_paper: what emit() writes goes to stdout and into
// <out>/paper_table.md.
#include "PaperBenchmark.h"

#include "BenchSupport.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

namespace paperbench
{

using namespace benchsupport;

namespace
{

std::string g_markdown;

} // namespace

void emit(const char* format, ...)
{
    char buffer[4096];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buffer, sizeof(buffer), format, args);
    va_end(args);
    std::fputs(buffer, stdout);
    g_markdown += buffer;
}

const std::string& markdown()
{
    return g_markdown;
}

void reportHeader(const Config& cfg)
{
    emit("# osgTrilinear: the paper's experiments on this machine%s\n\n",
         cfg.quick ? " (--quick)" : "");
    emit("Headless %s; SingleThreaded, viewport %dx%d, fixed near/far, malloc %s. "
         "**Scale %.3g**: "
         "every scene has %.3g times the paper's objects (and so triangles); the triangles per "
         "object are the paper's. %d rounds, variants interleaved, %d warm-up + %d timed frames "
         "per variant per round, medians. Frame = wall clock of one viewer frame (update, cull, "
         "draw, glFinish); cull and draw from osgViewer's camera stats.\n\n",
         g_renderer.c_str(), cfg.width, cfg.height, MallocSettingsNote, cfg.scale, cfg.scale,
         cfg.rounds, cfg.warmup, cfg.frames);
}

void reportTable(const std::vector<PaperRow>& rows, const std::vector<RowResult>& results)
{
    emit("## The experiment table\n\n");
    emit("Scenes: the helix example (HelixScene.h): each sphere under its own non-linear "
         "TrilinearTransform, all below one global bending DeformationGrid (the 'spheres' row is "
         "the same layout with the paper's count of highly tessellated spheres; the paper attached "
         "them to "
         "an animated model). Linear = a MatrixTransform per sphere, plain OSG. Minimal = a bare "
         "trilinear shader (eight texelFetch and the polynomial, the global grid only) over the "
         "linear transforms: the limit of any implementation here.\n\n");
    emit("| scene | paper objects | paper triangles | objects | triangles | fps linear | fps "
         "trilinear | ratio | fps minimal | minimal / linear | trilinear / minimal | cull ms "
         "linear | cull ms trilinear | first-frame cull ms (composition) | compositions | draw "
         "ms linear | draw ms trilinear |\n");
    emit("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (std::size_t i = 0; i < results.size(); ++i)
    {
        const RowResult& r = results[i];
        const double fl = fpsOf(r.linear), ft = fpsOf(r.trilinear), fm = fpsOf(r.minimal);
        emit("| %s | %d | %d | %d | %ld | %.1f | %.1f | %.3f | %.1f | %.3f | %.3f | %.2f | %.2f | "
             "%.2f | %u | %.2f | %.2f |\n",
             r.name.c_str(), rows[i].objects, rows[i].triangles, r.objects, r.triangles, fl, ft,
             fl > 0 ? ft / fl : 0.0, fm, fl > 0 ? fm / fl : 0.0, fm > 0 ? ft / fm : 0.0,
             median(r.linear.cull), median(r.trilinear.cull), r.trilinear.first.cullMs,
             r.trilinear.first.compositions, median(r.linear.draw), median(r.trilinear.draw));
    }
    emit("\nThe paper's ratio (trilinear / linear) is 0.75-0.80. Goal: trilinear / minimal >= "
         "0.95 on every row.\n\n");
    emit("Minimal with one filtered fetch (the paper's evaluation) instead of eight texelFetch: ");
    for (const RowResult& r : results)
        emit("%s %d: %.1f fps, %.3f of linear, %.3f of the eight-fetch minimal; ", r.name.c_str(),
             r.objects, fpsOf(r.filtered),
             fpsOf(r.linear) > 0 ? fpsOf(r.filtered) / fpsOf(r.linear) : 0.0,
             fpsOf(r.minimal) > 0 ? fpsOf(r.filtered) / fpsOf(r.minimal) : 0.0);
}

void reportAnimated(const std::vector<RowResult>& results, const AttachResult& attach)
{
    emit("\n\n### Animated\n\n");
    emit("The global grid takes one of eight precomputed bends every frame (every control point "
         "moves); the linear counterpart turns one MatrixTransform above all the spheres every "
         "frame. First frame: the trilinear variant's very first frame (compositions, StateSets, "
         "shader compilation), per deformed object.\n\n");
    emit("| scene | objects | fps linear animated | fps trilinear animated | animated ratio | "
         "trilinear animated / static | cull ms linear animated | cull ms trilinear animated | "
         "cull animated / linear animated | compositions per animated frame | uploads per "
         "animated frame | first-frame cull us / object |\n");
    emit("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const RowResult& r : results)
    {
        const double fla = fpsOf(r.linearAnimated), fta = fpsOf(r.trilinearAnimated),
                     ft = fpsOf(r.trilinear);
        const double frames = std::max<std::size_t>(1, r.trilinearAnimated.wall.size());
        const double cla = median(r.linearAnimated.cull), cta = median(r.trilinearAnimated.cull);
        emit("| %s | %d | %.1f | %.1f | %.3f | %.3f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f |\n",
             r.name.c_str(), r.objects, fla, fta, fla > 0 ? fta / fla : 0.0,
             ft > 0 ? (1000.0 / fta) / (1000.0 / ft) : 0.0, cla, cta, cla > 0 ? cta / cla : 0.0,
             r.trilinearAnimated.timedCompositions / frames,
             r.trilinearAnimated.timedUploads / frames,
             r.objects > 0 ? 1000.0 * r.trilinear.first.cullMs / r.objects : 0.0);
    }
    emit("\nGoals: animated / static frame time <= 1.15; compositions per animated frame 0; "
         "first-frame cull <= 20 us per object (helix 4617).\n\n");
    {
        const double fl = fpsOf(attach.linear), fa = fpsOf(attach.attached);
        emit("Attachment (the paper's case): %d spheres along the back of the attachment "
             "example's skinned figure, its pose changing every frame: fps with the spheres under "
             "a MatrixTransform %.1f, attached (one Attachment on the animated host) %.1f, ratio "
             "%.3f; cull %.2f / %.2f ms; compositions per frame %.2f, uploads per frame %.2f.\n\n",
             attach.spheres, fl, fa, fl > 0 ? fa / fl : 0.0, median(attach.linear.cull),
             median(attach.attached.cull),
             double(attach.attached.timedCompositions) /
                 double(std::max<std::size_t>(1, attach.attached.wall.size())),
             double(attach.attached.timedUploads) /
                 double(std::max<std::size_t>(1, attach.attached.wall.size())));
    }
}

void reportSweep(const Config& cfg, const Sweep& sweep)
{
    emit("## Depth sweep: nested non-linear deformations\n\n");
    emit("One unit sphere mesh (%u vertices, %u triangles) below a chain of N nested "
         "DeformationGrids (twists about z of +0.4/-0.3 rad alternating, 4x4x4 cells each). GPU: "
         "the nodekit composes the chain during cull into one grid, the vertex shader evaluates it "
         "once per vertex. Naive CPU: every frame, the vertices through each level's grid "
         "(math::Grid::evaluate batch, innermost first), N passes over the mesh, best of %d runs; "
         "its time does not include the upload and the draw. Linear frame (MatrixTransform, no "
         "deformation): %.2f "
         "ms.\n\n",
         sweep.vertices, sweep.triangles, cfg.cpuRepeats, median(sweep.linear.wall));
    emit("| depth | GPU frame ms | GPU ns/vertex | GPU / depth 1 | cull ms | first-frame cull ms "
         "(composition) | CPU naive ms | CPU ns/vertex | CPU / depth 1 | naive frame ms (linear + "
         "CPU) "
         "| naive frame ns/vertex |\n");
    emit("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    const double nv = std::max(1u, sweep.vertices);
    const double gpu1 = sweep.rows.empty() ? 0.0 : median(sweep.rows[0].gpu.wall);
    const double cpu1 = sweep.rows.empty() ? 0.0 : sweep.rows[0].cpuMs;
    for (const DepthResult& r : sweep.rows)
    {
        const double g = median(r.gpu.wall);
        const double naive = median(sweep.linear.wall) + r.cpuMs;
        emit("| %d | %.2f | %.1f | %.3f | %.3f | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f |\n",
             r.depth, g, g * 1e6 / nv, gpu1 > 0 ? g / gpu1 : 0.0, median(r.gpu.cull),
             r.gpu.first.cullMs, r.cpuMs, r.cpuMs * 1e6 / nv, cpu1 > 0 ? r.cpuMs / cpu1 : 0.0,
             naive, naive * 1e6 / nv);
    }
    if (!sweep.rows.empty())
    {
        const double g = median(sweep.rows.back().gpu.wall);
        emit("\nGoal: GPU per-vertex cost at depth %d within 1.1x of depth 1: %.3f, %s.\n",
             sweep.rows.back().depth, gpu1 > 0 ? g / gpu1 : 0.0,
             gpu1 > 0 && g / gpu1 <= 1.1 ? "met" : "NOT met");
    }
}

} // namespace paperbench
