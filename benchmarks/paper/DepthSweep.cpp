// SPDX-License-Identifier: MIT
// Part 2 of osgtrilinear_bench_paper: one mesh below a chain of nested non-linear
// DeformationGrids, the nodekit's frame against a naive CPU deformation of every level, and the
// chart of it.
#include "PaperBenchmark.h"

#include "BenchSupport.h"
#include "HelixScene.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Grid>

#include <osg/Image>
#include <osg/MatrixTransform>
#include <osg/Switch>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace paperbench
{

namespace
{

using namespace benchsupport;
namespace m = osgTrilinear::math;

// Level k of the chain: a twist about z on 4x4x4 cells, alternating in sign (non-linear).
m::Grid levelGrid(int k, const m::Box& box)
{
    m::Grid g;
    m::Grid::sample(m::IVec3(4), box, m::twist(box, m::Axis::Z, (k % 2) ? -0.3 : 0.4), g);
    return g;
}

const m::Box LevelBox(m::Vec3(-1.2), m::Vec3(1.2));

// Child 0: the mesh under a MatrixTransform; child 1 + i: the mesh below depths[i] levels.
osg::ref_ptr<osg::Switch> buildChains(const Config& cfg, osg::Geometry* mesh, Sweep& sweep)
{
    osg::ref_ptr<osg::Switch> sw = new osg::Switch;
    osg::ref_ptr<osg::MatrixTransform> linear = new osg::MatrixTransform;
    linear->addChild(mesh);
    sw->addChild(linear.get());
    for (int depth : cfg.depths)
    {
        osg::ref_ptr<osg::Group> top = new osg::Group;
        osg::Group* parent = top.get();
        for (int k = 0; k < depth; ++k)
        {
            osg::ref_ptr<osgTrilinear::DeformationGrid> d = new osgTrilinear::DeformationGrid;
            d->setGrid(levelGrid(k, LevelBox));
            parent->addChild(d.get());
            parent = d.get();
        }
        parent->addChild(mesh);
        sw->addChild(top.get());
        DepthResult r;
        r.depth = depth;
        sweep.rows.push_back(r);
    }
    return sw;
}

// The naive CPU approach: every frame, the vertices through each level's grid, innermost
// first, one Grid::evaluate batch per level; the best of the repeats (the naive approach's own
// cost without other processes' noise).
void measureCpu(const Config& cfg, const osg::Vec3Array& v, Sweep& sweep)
{
    std::vector<m::Vec3> source(v.size()), a(v.size()), b(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        source[i] = m::Vec3(v[i].x(), v[i].y(), v[i].z());
    double checksum = 0.0;
    for (DepthResult& r : sweep.rows)
    {
        std::vector<m::Grid> levels;
        for (int k = 0; k < r.depth; ++k)
            levels.push_back(levelGrid(k, LevelBox));
        std::vector<double> times;
        for (int rep = 0; rep < cfg.cpuRepeats; ++rep)
        {
            const Clock::time_point t0 = Clock::now();
            const m::Vec3* in = source.data();
            for (int k = r.depth - 1; k >= 0; --k)
            {
                levels[std::size_t(k)].evaluate(in, a.data(), a.size());
                std::swap(a, b);
                in = b.data();
            }
            times.push_back(elapsedMs(t0, Clock::now()));
            checksum += b[b.size() / 2].x;
        }
        r.cpuMs = *std::min_element(times.begin(), times.end());
    }
    if (!std::isfinite(checksum))
        std::fprintf(stderr, "warning: the CPU deformation is not finite\n");
}

// The chart: grouped bars (our frame, naive frame = linear frame + CPU deformation) of ns per
// vertex by depth, linear scale, drawn
// into an osg::Image pixel by pixel.

void fillRect(osg::Image& img, int x0, int y0, int x1, int y1, const unsigned char c[3])
{
    x0 = std::max(0, x0);
    y0 = std::max(0, y0);
    x1 = std::min(img.s(), x1);
    y1 = std::min(img.t(), y1);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
        {
            unsigned char* p = img.data(x, y);
            p[0] = c[0];
            p[1] = c[1];
            p[2] = c[2];
            p[3] = 255;
        }
}

} // namespace

bool writeChart(const Sweep& sweep, const std::string& path)
{
    const int w = 640, h = 400, left = 50, right = 20, bottom = 40, top = 30;
    osg::ref_ptr<osg::Image> img = new osg::Image;
    img->allocateImage(w, h, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    const unsigned char white[3] = {255, 255, 255}, axis[3] = {40, 40, 40},
                        grid[3] = {215, 215, 215}, gpu[3] = {40, 110, 200}, cpu[3] = {220, 90, 40},
                        lin[3] = {60, 160, 60};
    fillRect(*img, 0, 0, w, h, white);
    const double n = std::max(1u, sweep.vertices);
    double maxNs = 1e-9;
    for (const DepthResult& r : sweep.rows)
        maxNs = std::max(
            {maxNs, median(r.gpu.wall) * 1e6 / n, (median(sweep.linear.wall) + r.cpuMs) * 1e6 / n});
    // A round top of the scale: 1, 2 or 5 times a power of ten, ten horizontal grid lines.
    const double p10 = std::pow(10.0, std::floor(std::log10(maxNs)));
    const double top10 = maxNs <= p10       ? p10
                         : maxNs <= 2 * p10 ? 2 * p10
                         : maxNs <= 5 * p10 ? 5 * p10
                                            : 10 * p10;
    const int plotH = h - bottom - top, plotW = w - left - right;
    // Image rows are bottom first (OSG), so y grows upwards.
    for (int g = 0; g <= 10; ++g)
        fillRect(*img, left, bottom + plotH * g / 10, w - right, bottom + plotH * g / 10 + 1, grid);
    const double linearNs = median(sweep.linear.wall) * 1e6 / n;
    const int linearY = bottom + int(plotH * std::min(1.0, linearNs / top10));
    const std::size_t groups = sweep.rows.size();
    const int groupW = plotW / int(std::max<std::size_t>(1, groups));
    for (std::size_t i = 0; i < groups; ++i)
    {
        const DepthResult& r = sweep.rows[i];
        const int x = left + int(i) * groupW + groupW / 6, barW = groupW / 3;
        const int gpuH = int(plotH * std::min(1.0, median(r.gpu.wall) * 1e6 / n / top10));
        const int cpuH =
            int(plotH * std::min(1.0, (median(sweep.linear.wall) + r.cpuMs) * 1e6 / n / top10));
        fillRect(*img, x, bottom, x + barW, bottom + std::max(1, gpuH), gpu);
        fillRect(*img, x + barW, bottom, x + 2 * barW, bottom + std::max(1, cpuH), cpu);
        // Depth marks under each group: one tick per nested level, up to 32.
        for (int k = 0; k < r.depth; ++k)
            fillRect(*img, x + k * 2 * barW / 32, bottom - 12, x + k * 2 * barW / 32 + 1,
                     bottom - 4, axis);
    }
    // The linear frame as a dashed line.
    for (int x = left; x < w - right; x += 8)
        fillRect(*img, x, linearY, x + 4, linearY + 2, lin);
    fillRect(*img, left - 1, bottom, left + 1, h - top, axis);
    fillRect(*img, left, bottom - 1, w - right, bottom + 1, axis);
    // Legend squares (top left): GPU, CPU, linear.
    fillRect(*img, left + 10, h - 22, left + 22, h - 10, gpu);
    fillRect(*img, left + 40, h - 22, left + 52, h - 10, cpu);
    fillRect(*img, left + 70, h - 17, left + 82, h - 15, lin);
    return osgTrilinear::writePNG(img.get(), path);
}

Sweep runSweep(const Config& cfg)
{
    Sweep sweep;
    // A unit sphere with normals, 32-bit indices (more than 65k vertices), in a VBO.
    osg::ref_ptr<osg::Geometry> mesh =
        makeSphere(cfg.sweepRings, cfg.sweepSegments, Poles::Degenerate);
    const osg::Vec3Array* v = static_cast<const osg::Vec3Array*>(mesh->getVertexArray());
    sweep.vertices = v->size();
    sweep.triangles = triangleCount(*mesh);

    osg::ref_ptr<osg::Switch> sw = buildChains(cfg, mesh.get(), sweep);
    osg::ref_ptr<osg::Group> lit = helix::createLitRoot();
    lit->addChild(sw.get());
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(
        fixedNearFarOptions(cfg.width, cfg.height, osg::BoundingSphere(osg::Vec3(), 1.6f)));
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        sweep.ok = false;
        return sweep;
    }
    enableStats(*viewer);
    viewer->setSceneData(lit.get());
    std::vector<Variant> vs(1 + sweep.rows.size());
    sweep.ok = runRounds(*viewer, sw.get(), vs, cfg.rounds, cfg.warmup, cfg.frames);
    sweep.linear = vs[0];
    for (std::size_t i = 0; i < sweep.rows.size(); ++i)
        sweep.rows[i].gpu = vs[i + 1];
    releaseDefaultPrograms(*viewer);
    measureCpu(cfg, *v, sweep);
    return sweep;
}

} // namespace paperbench
