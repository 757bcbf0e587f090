// SPDX-License-Identifier: MIT
// Throughput of the math core: one million points through a 16x16x16 grid against the same
// points through a 4x4 matrix (the baseline a scene graph's transform node costs), and
// composition of grids (control points composed per second). Prints the grid/matrix ratio.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/math/Compose>
#include <osgTrilinear/math/Deformations>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace osgTrilinear::math;

namespace
{

constexpr int PointsPerAxis = 100; // 100^3 = one million points
constexpr double Pi = 3.14159265358979323846;

const Box& domain()
{
    static const Box box(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 4.0));
    return box;
}

// A 16x16x16 grid sampled from a non-linear deformation (a bar twisted, then bent).
const Grid& deformationGrid()
{
    static const Grid grid = []
    {
        const Function tw = twist(domain(), Axis::Z, 0.5 * Pi);
        const Function bn = bend(domain(), Axis::Z, 0.5 * Pi);
        Grid g;
        Grid::sample(
            IVec3(16), domain(), [&](const Vec3& q) { return bn(tw(q)); }, g);
        return g;
    }();
    return grid;
}

// A mesh-like coherent order: the lattice scanned x fastest, each point jittered a little
// so that few of them sit exactly on cell borders.
const std::vector<Vec3>& coherentPoints()
{
    static const std::vector<Vec3> points = []
    {
        std::mt19937_64 rng(42);
        std::uniform_real_distribution<double> jitter(-0.4, 0.4);
        const Vec3 step = domain().size() / double(PointsPerAxis);
        std::vector<Vec3> p;
        p.reserve(std::size_t(PointsPerAxis) * PointsPerAxis * PointsPerAxis);
        for (int k = 0; k < PointsPerAxis; ++k)
            for (int j = 0; j < PointsPerAxis; ++j)
                for (int i = 0; i < PointsPerAxis; ++i)
                {
                    const Vec3 cell(i + 0.5 + jitter(rng), j + 0.5 + jitter(rng),
                                    k + 0.5 + jitter(rng));
                    p.push_back(domain().min + cell * step);
                }
        return p;
    }();
    return points;
}

// The same points in a random order: every point's cell is a cache miss candidate.
const std::vector<Vec3>& shuffledPoints()
{
    static const std::vector<Vec3> points = []
    {
        std::vector<Vec3> p = coherentPoints();
        std::shuffle(p.begin(), p.end(), std::mt19937_64(7));
        return p;
    }();
    return points;
}

const std::vector<Vec3>& pointsFor(int order)
{
    return order == 0 ? coherentPoints() : shuffledPoints();
}

const Mat4& baselineMatrix()
{
    static const Mat4 m = []
    {
        Mat4 r(1.0);
        const double c = std::cos(0.3), s = std::sin(0.3);
        r[0] = glm::dvec4(c, s, 0.0, 0.0);
        r[1] = glm::dvec4(-s, c, 0.0, 0.0);
        r[2] = glm::dvec4(0.0, 0.0, 1.5, 0.0);
        r[3] = glm::dvec4(0.25, -2.0, 3.0, 1.0);
        return r;
    }();
    return m;
}

void labelOrder(benchmark::State& state)
{
    state.SetLabel(state.range(0) == 0 ? "coherent" : "shuffled");
}

void BM_GridEvaluate(benchmark::State& state)
{
    const Grid& grid = deformationGrid();
    const std::vector<Vec3>& in = pointsFor(int(state.range(0)));
    std::vector<Vec3> out(in.size());
    for (auto _ : state)
    {
        grid.evaluate(in.data(), out.data(), in.size());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(in.size()));
    labelOrder(state);
}
BENCHMARK(BM_GridEvaluate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The baseline: what an osg::MatrixTransform costs per point on the CPU, a plain loop.
void BM_MatrixTransform(benchmark::State& state)
{
    const Mat4& m = baselineMatrix();
    const std::vector<Vec3>& in = pointsFor(int(state.range(0)));
    std::vector<Vec3> out(in.size());
    for (auto _ : state)
    {
        const std::size_t count = in.size();
        for (std::size_t n = 0; n < count; ++n)
            out[n] = Vec3(m * glm::dvec4(in[n], 1.0));
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(in.size()));
    labelOrder(state);
}
BENCHMARK(BM_MatrixTransform)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The more local node of a composition: a 16x16x16 twist whose image lies inside G's domain.
const Grid& localGrid()
{
    static const Grid grid = []
    {
        const Box box(Vec3(-0.5, -0.5, 0.5), Vec3(0.5, 0.5, 3.5));
        Grid g;
        Grid::sample(IVec3(16), box, twist(box, Axis::Z, Pi), g);
        return g;
    }();
    return grid;
}

// G o L at a fixed refinement of L: the sampling step, state.range(0) = factor per axis.
void BM_ComposeRefined(benchmark::State& state)
{
    const Grid& g = deformationGrid();
    const Grid& l = localGrid();
    const IVec3 factors(int(state.range(0)));
    Grid c;
    for (auto _ : state)
    {
        if (Status s = composeRefined(g, l, factors, c); !s)
        {
            state.SkipWithError(s.message().c_str());
            break;
        }
        benchmark::DoNotOptimize(c.points().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(c.pointCount()));
    state.counters["points"] = double(c.pointCount());
}
BENCHMARK(BM_ComposeRefined)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

// The full error-bounded composition (resolution rule, refinement, error measurement).
void BM_Compose(benchmark::State& state)
{
    const Grid& g = deformationGrid();
    const Grid& l = localGrid();
    ComposeOptions options;
    options.relativeTolerance = 1e-3;
    ComposeResult r;
    for (auto _ : state)
    {
        if (Status s = compose(g, l, options, r); !s)
        {
            state.SkipWithError(s.message().c_str());
            break;
        }
        benchmark::DoNotOptimize(r.grid.points().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(r.grid.pointCount()));
    state.counters["points"] = double(r.grid.pointCount());
    state.counters["error"] = r.error;
    state.counters["tolerance"] = r.tolerance;
    state.counters["capped"] = r.capped ? 1.0 : 0.0;
}
BENCHMARK(BM_Compose)->Unit(benchmark::kMillisecond);

// G affine: L's control points through a matrix; exact and the cheapest composition.
void BM_ComposeAffine(benchmark::State& state)
{
    const Grid& l = localGrid();
    Grid c;
    for (auto _ : state)
    {
        compose(baselineMatrix(), l, c);
        benchmark::DoNotOptimize(c.points().data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(c.pointCount()));
}
BENCHMARK(BM_ComposeAffine)->Unit(benchmark::kMicrosecond);

// Editing a node: one control point of an n^3 DeformationGrid per call (what an animated lattice
// does a few times per frame). The cost must not grow with the grid.
void BM_SetControlPoint(benchmark::State& state)
{
    const int n = int(state.range(0));
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->setResolution(n, n, n);
    int i = 0;
    for (auto _ : state)
    {
        const int x = i % (n + 1), y = (i / (n + 1)) % (n + 1);
        grid->setControlPoint(x, y, n / 2, osg::Vec3d(x + 0.1 * (i & 1), y, 0.5 * n));
        ++i;
    }
    benchmark::DoNotOptimize(grid->isLinear());
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetControlPoint)->Arg(8)->Arg(64);

// The derived state once per frame: one edit, then isLinear() (the cull asks once per frame).
// Worst case: an affine grid whose edit keeps it affine, so the whole lattice is checked;
// a non-linear grid stops at its first deviating point.
void BM_EditAndDeriveLinearity(benchmark::State& state)
{
    const int n = int(state.range(0));
    const bool affine = state.range(1) != 0;
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->setResolution(n, n, n);
    if (!affine)
        grid->setControlPoint(1, 0, 0, osg::Vec3d(1.3, 0.2, 0.1));
    for (auto _ : state)
    {
        grid->setControlPoint(n / 2, n / 2, n / 2, osg::Vec3d(n / 2, n / 2, n / 2));
        benchmark::DoNotOptimize(grid->isLinear());
    }
}
BENCHMARK(BM_EditAndDeriveLinearity)
    ->Args({8, 1})
    ->Args({64, 1})
    ->Args({8, 0})
    ->Args({64, 0})
    ->Unit(benchmark::kMicrosecond);

// Filling a 64^3 grid point by point (274,625 points), then asking whether it is linear.
void BM_FillGridPointByPoint(benchmark::State& state)
{
    const int n = 64;
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->setResolution(n, n, n);
    for (auto _ : state)
    {
        for (int k = 0; k <= n; ++k)
            for (int j = 0; j <= n; ++j)
                for (int i = 0; i <= n; ++i)
                    grid->setControlPoint(i, j, k, osg::Vec3d(i + 0.01 * j * k, j, k));
        benchmark::DoNotOptimize(grid->isLinear());
    }
}
BENCHMARK(BM_FillGridPointByPoint)->Unit(benchmark::kMillisecond);

// The console output plus the items per second of every run, for the closing summary.
class SummaryReporter : public benchmark::ConsoleReporter
{
public:
    void ReportRuns(const std::vector<Run>& runs) override
    {
        ConsoleReporter::ReportRuns(runs);
        for (const Run& run : runs)
        {
            if (run.error_occurred || run.run_type != Run::RT_Iteration)
                continue;
            const auto it = run.counters.find("items_per_second");
            if (it != run.counters.end())
                _rates[run.benchmark_name()].push_back(it->second.value);
        }
    }

    /** The median items per second of a benchmark over its repetitions; 0 when it did not run. */
    double rate(const std::string& name) const
    {
        const auto it = _rates.find(name);
        if (it == _rates.end() || it->second.empty())
            return 0.0;
        std::vector<double> v = it->second;
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        return v[v.size() / 2];
    }

private:
    std::map<std::string, std::vector<double>> _rates;
};

// The batch evaluation must give evaluateUnit()'s results; a faster wrong answer is no answer.
bool checkBatchMatchesReference()
{
    const Grid& grid = deformationGrid();
    std::vector<Vec3> in = coherentPoints();
    // Points outside the domain too (extrapolation) and on its faces.
    for (const Vec3& q : {Vec3(-3.0, 0.2, -1.0), Vec3(1.0, 1.0, 4.0), Vec3(-1.0, -1.0, 0.0),
                          Vec3(2.5, -2.5, 9.0), Vec3(0.0, 0.0, 2.0)})
        in.push_back(q);
    std::vector<Vec3> out(in.size());
    grid.evaluate(in.data(), out.data(), in.size());
    double worst = 0.0;
    for (std::size_t n = 0; n < in.size(); ++n)
        worst =
            std::max(worst, glm::length(out[n] - grid.evaluateUnit(grid.domain().toUnit(in[n]))));
    std::printf("batch evaluate vs evaluateUnit: max deviation %.3g over %zu points\n", worst,
                in.size());
    return worst <= 1e-12;
}

} // namespace

int main(int argc, char** argv)
{
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    if (!checkBatchMatchesReference())
    {
        std::fprintf(
            stderr, "error: Grid::evaluate(batch) deviates from evaluateUnit by more than 1e-12\n");
        return 1;
    }
    SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();

    for (const char* order : {"0", "1"})
    {
        const double grid = reporter.rate(std::string("BM_GridEvaluate/") + order);
        const double matrix = reporter.rate(std::string("BM_MatrixTransform/") + order);
        if (grid > 0.0 && matrix > 0.0)
            std::printf("grid/matrix throughput ratio (%s order): %.3f  (grid %.1f M points/s, "
                        "matrix %.1f M "
                        "points/s; aim >= 0.333)\n",
                        order[0] == '0' ? "coherent" : "shuffled", grid / matrix, grid * 1e-6,
                        matrix * 1e-6);
    }
    for (const char* name :
         {"BM_ComposeRefined/1", "BM_ComposeRefined/2", "BM_ComposeRefined/4", "BM_Compose"})
        if (const double r = reporter.rate(name); r > 0.0)
            std::printf("composition throughput %-20s %.2f M control points/s\n", name, r * 1e-6);
    return 0;
}
