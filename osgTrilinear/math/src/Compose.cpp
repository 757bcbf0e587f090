// SPDX-License-Identifier: MIT
#include <osgTrilinear/math/Compose>

#include <algorithm>
#include <cmath>
#include <vector>

namespace osgTrilinear
{
namespace math
{

Status compose(const Mat4& g, const Grid& l, Grid& out)
{
    if (!isFinite(g))
        return Status::error("composition matrix is not finite");
    Grid c = l;
    c.transform(g);
    // A finite matrix can still overflow the points: keep the grid's range invariant.
    for (const Vec3& p : c.points())
        if (!isInRange(p))
            return Status::error("composition with the matrix takes a control point beyond "
                                 "+-1e30 (math::MaxCoordinate)");
    out = std::move(c);
    return Status();
}

Status composeRefined(const Grid& g, const Grid& l, const IVec3& factors, Grid& out)
{
    Grid c;
    if (Status s = l.refine(factors, c); !s)
        return s;
    std::vector<Vec3> pts(c.points().size());
    g.evaluate(c.points().data(), pts.data(), pts.size());
    for (const Vec3& p : pts)
        if (!isInRange(p))
            return Status::error("composition produced a control point that is not finite or "
                                 "beyond +-1e30 (math::MaxCoordinate)");
    if (Status s = c.setPoints(pts); !s)
        return s;
    out = std::move(c);
    return Status();
}

IVec3 requiredResolution(const Grid& g, const Grid& l)
{
    const Vec3 cellsPerUnit = Vec3(g.resolution()) / g.domain().size();
    const IVec3 n = l.resolution();
    IVec3 required(1);
    for (int axis = 0; axis < 3; ++axis)
    {
        // Step along this axis; iterate over every lattice line parallel to it.
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        double longest = 0.0;
        for (int v = 0; v <= n[a2]; ++v)
            for (int w = 0; w <= n[a1]; ++w)
            {
                double crossed = 0.0;
                IVec3 idx(0);
                idx[a1] = w;
                idx[a2] = v;
                Vec3 prev = l.point(idx.x, idx.y, idx.z);
                for (int s = 1; s <= n[axis]; ++s)
                {
                    idx[axis] = s;
                    const Vec3 cur = l.point(idx.x, idx.y, idx.z);
                    const Vec3 d = glm::abs(cur - prev) * cellsPerUnit;
                    crossed += std::max({d.x, d.y, d.z});
                    prev = cur;
                }
                longest = std::max(longest, crossed);
            }
        const double cells = std::ceil(longest - 1e-9);
        required[axis] = int(std::min(double(Grid::MaxResolutionPerAxis), std::max(1.0, cells)));
    }
    return required;
}

double compositionError(const Grid& g, const Grid& l, const Grid& c)
{
    // At a cell centre the trilinear map is the mean of the cell's eight control points; the
    // exact side G(L(q)) goes through the batch evaluation.
    const IVec3 n = c.resolution();
    const std::size_t count = std::size_t(n.x) * std::size_t(n.y) * std::size_t(n.z);
    std::vector<Vec3> centres(count), approximate(count);
    std::size_t m = 0;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i, ++m)
            {
                centres[m] =
                    c.domain().fromUnit(Vec3((i + 0.5) / n.x, (j + 0.5) / n.y, (k + 0.5) / n.z));
                Vec3 sum(0.0);
                for (int corner = 0; corner < 8; ++corner)
                    sum +=
                        c.point(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1));
                approximate[m] = sum * 0.125;
            }
    l.evaluate(centres.data(), centres.data(), count);
    g.evaluate(centres.data(), centres.data(), count);
    double worst = 0.0;
    for (std::size_t i = 0; i < count; ++i)
        worst = std::max(worst, glm::length(approximate[i] - centres[i]));
    return worst;
}

Status linearize(const Grid& grid, const ComposeOptions& options, ComposeResult& out)
{
    if (!(options.relativeTolerance > 0.0) || !std::isfinite(options.relativeTolerance))
        return Status::error("linearization tolerance must be positive and finite");
    ComposeResult r;
    if (!grid.isCubic())
    {
        r.grid = grid;
        out = std::move(r);
        return Status();
    }
    // The identity of the domain as the outer map: G o L = L, measured like a composition.
    Grid identity;
    if (Status s = Grid::create(IVec3(1), grid.domain(), identity); !s)
        return s;
    const IVec3 n = grid.resolution();
    IVec3 factors(1);
    for (;;)
    {
        if (Status s = grid.refine(factors, r.grid); !s)
            return s;
        r.tolerance = options.relativeTolerance * r.grid.bounds().diagonal();
        r.error = compositionError(identity, grid, r.grid);
        if (r.error <= r.tolerance)
            break;
        IVec3 next = factors * 2;
        for (int a = 0; a < 3; ++a)
            if (n[a] * next[a] > std::max(options.maxResolution, n[a]))
                next[a] = factors[a];
        if (next == factors || !Grid::checkResolution(n * next).ok())
        {
            r.capped = true;
            break;
        }
        factors = next;
    }
    out = std::move(r);
    return Status();
}

Status compose(const Grid& g, const Grid& l, const ComposeOptions& options, ComposeResult& out)
{
    if (!(options.relativeTolerance > 0.0) || !std::isfinite(options.relativeTolerance))
        return Status::error("composition tolerance must be positive and finite");
    if (options.maxResolution < 1 || options.maxResolution > Grid::MaxResolutionPerAxis)
        return Status::error("composition maxResolution must be in 1.." +
                             std::to_string(Grid::MaxResolutionPerAxis));

    Mat4 affine;
    if (g.isAffine(Cuboid::DefaultLinearTolerance, &affine))
    {
        ComposeResult r;
        if (Status s = compose(affine, l, r.grid); !s)
            return s;
        r.tolerance = options.relativeTolerance * r.grid.bounds().diagonal();
        out = std::move(r);
        return Status();
    }

    const IVec3 n = l.resolution();
    // The largest factor per axis that keeps the refined resolution within the cap (L's own
    // resolution is kept when it already exceeds the cap).
    IVec3 maxFactor;
    for (int a = 0; a < 3; ++a)
        maxFactor[a] = std::max(1, options.maxResolution / n[a]);
    const IVec3 required = requiredResolution(g, l);
    IVec3 factors;
    for (int a = 0; a < 3; ++a)
        factors[a] = std::min(maxFactor[a], std::max(1, (required[a] + n[a] - 1) / n[a]));
    // The point count is capped too (Grid::MaxControlPoints): a refinement past it is the
    // cap being reached, not an error. Halve the finest axis until the start fits.
    auto fits = [&](const IVec3& f) { return Grid::checkResolution(n * f).ok(); };
    while (!fits(factors) && factors != IVec3(1))
    {
        int a = -1;
        for (int b = 0; b < 3; ++b)
            if (factors[b] > 1 && (a < 0 || n[b] * factors[b] > n[a] * factors[a]))
                a = b;
        factors[a] /= 2;
    }

    ComposeResult r;
    for (;;)
    {
        if (Status s = composeRefined(g, l, factors, r.grid); !s)
            return s;
        r.tolerance = options.relativeTolerance * r.grid.bounds().diagonal();
        r.error = compositionError(g, l, r.grid);
        if (r.error <= r.tolerance)
            break;
        const IVec3 next = glm::min(factors * 2, maxFactor);
        if (next == factors || !fits(next))
        {
            r.capped = true;
            break;
        }
        factors = next;
    }
    out = std::move(r);
    return Status();
}

} // namespace math
} // namespace osgTrilinear
