// SPDX-License-Identifier: MIT
// The border rules of cubic grids (docs/DESIGN.md section 3a) and the strength's blend with the
// identity, against an oracle written here from the definitions: the displacement D = P - X of
// each control point from its lattice point X, per axis an index beyond the lattice taking the
// rule's ghost (LINEAR: linear extrapolation of the points, CLAMPED: the displacement of the
// nearest lattice index, Blender's rule, ZERO: no displacement), and the cubic weights spelled
// out from their formulas. Random grids displaced far beyond their undeformed bounds, points far
// outside the domain.
#include <osgTrilinear/math/Compose>
#include <osgTrilinear/math/Grid>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

using namespace osgTrilinear::math;

namespace
{

// The four uniform cubic weights at t (DESIGN.md section 3a), written out.
void weights(Interpolation kind, double t, double w[4])
{
    const double t2 = t * t, t3 = t2 * t;
    if (kind == Interpolation::CatmullRom)
    {
        w[0] = 0.5 * (-t + 2.0 * t2 - t3);
        w[1] = 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3);
        w[2] = 0.5 * (t + 4.0 * t2 - 3.0 * t3);
        w[3] = 0.5 * (-t2 + t3);
    }
    else
    {
        w[0] = (1.0 - t) * (1.0 - t) * (1.0 - t) / 6.0;
        w[1] = (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0;
        w[2] = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0;
        w[3] = t3 / 6.0;
    }
}

// The oracle's own grid: resolution, domain, control points as given (x fastest).
struct Oracle
{
    IVec3 n;
    Vec3 lo, hi;
    std::vector<Vec3> p;
    Interpolation kind;
    BorderRule rule;

    Vec3 lattice(int i, int j, int k) const
    {
        const Vec3 h = (hi - lo) / Vec3(n);
        return lo + Vec3(i, j, k) * h;
    }
    Vec3 at(int i, int j, int k) const
    {
        return p[std::size_t(i + (n.x + 1) * (j + (n.y + 1) * k))];
    }
    // Control point of index (i, j, k), each index in -1..n+1.
    Vec3 extended(int i, int j, int k) const
    {
        const IVec3 idx(i, j, k);
        bool inside = true;
        IVec3 c = idx;
        for (int a = 0; a < 3; ++a)
        {
            c[a] = std::min(std::max(idx[a], 0), n[a]);
            inside = inside && c[a] == idx[a];
        }
        if (inside)
            return at(i, j, k);
        if (rule == BorderRule::Zero)
            return lattice(i, j, k); // D = 0
        if (rule == BorderRule::Clamped)
            return lattice(i, j, k) + (at(c.x, c.y, c.z) - lattice(c.x, c.y, c.z));
        // Linear: per axis P[-1] = 2 P[0] - P[1], P[n+1] = 2 P[n] - P[n-1], axis by axis.
        for (int a = 0; a < 3; ++a)
            if (idx[a] < 0 || idx[a] > n[a])
            {
                IVec3 b = idx, d = idx;
                b[a] = idx[a] < 0 ? 0 : n[a];
                d[a] = idx[a] < 0 ? 1 : n[a] - 1;
                return 2.0 * extended(b.x, b.y, b.z) - extended(d.x, d.y, d.z);
            }
        return at(i, j, k);
    }
    Vec3 evaluate(const Vec3& q) const
    {
        IVec3 c;
        Vec3 t;
        for (int a = 0; a < 3; ++a)
        {
            const double s = (q[a] - lo[a]) / (hi[a] - lo[a]) * n[a];
            c[a] = int(std::min(std::max(std::floor(s), 0.0), double(n[a] - 1)));
            t[a] = s - c[a];
        }
        double wx[4], wy[4], wz[4];
        weights(kind, t.x, wx);
        weights(kind, t.y, wy);
        weights(kind, t.z, wz);
        Vec3 r(0.0);
        for (int z = 0; z < 4; ++z)
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 4; ++x)
                    r += wx[x] * wy[y] * wz[z] * extended(c.x - 1 + x, c.y - 1 + y, c.z - 1 + z);
        return r;
    }
};

const BorderRule Rules[3] = {BorderRule::Linear, BorderRule::Clamped, BorderRule::Zero};
const Interpolation Kinds[2] = {Interpolation::CatmullRom, Interpolation::CubicBSpline};

// A random grid of 1-5 cells per axis whose points move up to twice the domain's size.
Grid randomGrid(std::mt19937& rng, Interpolation kind, BorderRule rule)
{
    std::uniform_int_distribution<int> cells(1, 5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Box box(Vec3(-1.0, 0.5, 2.0), Vec3(3.0, 2.5, 3.0));
    Grid g;
    EXPECT_TRUE(Grid::create(IVec3(cells(rng), cells(rng), cells(rng)), box, g).ok());
    std::vector<Vec3> pts = g.points();
    for (Vec3& p : pts)
        p += 2.0 * box.size() * Vec3(u(rng), u(rng), u(rng));
    EXPECT_TRUE(g.setPoints(pts).ok());
    g.setInterpolation(kind);
    g.setBorderRule(rule);
    return g;
}

Oracle oracleOf(const Grid& g)
{
    return Oracle{g.resolution(), g.domain().min,    g.domain().max,
                  g.points(),     g.interpolation(), g.borderRule()};
}

// Far outside, a cubic grows with the cube of the distance and its weights cancel: rounding is
// relative to the size of what is evaluated. The error of a against b, relative to the domain's
// diagonal plus |b|.
double relativeError(const Vec3& a, const Vec3& b, double diag)
{
    return glm::length(a - b) / (diag + glm::length(b));
}

// Points in the domain widened by its size on each side (far outside).
std::vector<Vec3> probes(std::mt19937& rng, const Box& box, int count)
{
    std::uniform_real_distribution<double> u(-1.0, 2.0);
    std::vector<Vec3> q;
    for (int i = 0; i < count; ++i)
        q.push_back(box.min + box.size() * Vec3(u(rng), u(rng), u(rng)));
    // The faces, edges and corners themselves.
    for (int c = 0; c < 8; ++c)
        q.push_back(box.fromUnit(Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1)));
    return q;
}

} // namespace

TEST(BorderRuleTest, EveryRuleMatchesTheDisplacementOracleFarOutside)
{
    std::mt19937 rng(32);
    for (Interpolation kind : Kinds)
        for (BorderRule rule : Rules)
        {
            double worst = 0.0;
            for (int trial = 0; trial < 20; ++trial)
            {
                const Grid g = randomGrid(rng, kind, rule);
                const Oracle o = oracleOf(g);
                const double diag = g.domain().diagonal();
                for (const Vec3& q : probes(rng, g.domain(), 200))
                {
                    worst = std::max(worst, relativeError(g.evaluate(q), o.evaluate(q), diag));
                }
                // The batch evaluation as well.
                const std::vector<Vec3> q = probes(rng, g.domain(), 50);
                std::vector<Vec3> out(q.size());
                g.evaluate(q.data(), out.data(), q.size());
                for (std::size_t i = 0; i < q.size(); ++i)
                    worst = std::max(worst, relativeError(out[i], o.evaluate(q[i]), diag));
            }
            std::printf("%s %s: max |grid - oracle| %.3g of (diagonal + |value|)\n",
                        interpolationName(kind), borderRuleName(rule), worst);
            EXPECT_LE(worst, 1e-10) << interpolationName(kind) << " " << borderRuleName(rule);
        }
}

// The rules differ where they should: near the faces, not in a cell whose 4x4x4 neighbourhood
// lies in the lattice.
TEST(BorderRuleTest, RulesDifferAtTheFacesOnlyAndAgreeInTheInterior)
{
    std::mt19937 rng(5);
    for (Interpolation kind : Kinds)
    {
        Grid g = randomGrid(rng, kind, BorderRule::Linear);
        ASSERT_TRUE(g.setResolution(IVec3(4, 4, 4)).ok());
        std::vector<Vec3> pts = g.points();
        std::uniform_real_distribution<double> u(-0.5, 0.5);
        for (Vec3& p : pts)
            p += Vec3(u(rng), u(rng), u(rng));
        ASSERT_TRUE(g.setPoints(pts).ok());
        Grid clamped = g, zero = g;
        clamped.setBorderRule(BorderRule::Clamped);
        zero.setBorderRule(BorderRule::Zero);
        // Interior: unit coordinates in the middle two cells of every axis.
        const Vec3 interior = g.domain().fromUnit(Vec3(0.4, 0.55, 0.6));
        EXPECT_NEAR(glm::length(g.evaluate(interior) - clamped.evaluate(interior)), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(g.evaluate(interior) - zero.evaluate(interior)), 0.0, 1e-12);
        const Vec3 border = g.domain().fromUnit(Vec3(0.1, 0.5, 0.5));
        EXPECT_GT(glm::length(g.evaluate(border) - clamped.evaluate(border)), 1e-4);
        EXPECT_GT(glm::length(clamped.evaluate(border) - zero.evaluate(border)), 1e-4);
    }
}

// The identity lattice is the identity under every rule and interpolation, and the strength's
// blend P_s = X + s (P - X) is exactly (1 - s) id + s f (the claim behind a strength at no cost
// per vertex), checked against the oracle of the unblended grid.
TEST(BorderRuleTest, BlendWithTheIdentityIsTheBlendOfTheMaps)
{
    std::mt19937 rng(11);
    for (Interpolation kind : {Interpolation::Trilinear, Kinds[0], Kinds[1]})
        for (BorderRule rule : Rules)
            for (double s : {0.0, 0.25, 0.5, 0.9, 1.0})
            {
                const Grid g = randomGrid(rng, kind, rule);
                Grid identity = g;
                identity.resetToIdentity();
                Grid blended = g;
                ASSERT_TRUE(blended.blendWithIdentity(s).ok());
                Oracle o = oracleOf(g);
                if (kind == Interpolation::Trilinear)
                    o.kind = Interpolation::CubicBSpline; // not used below
                const double diag = g.domain().diagonal();
                double worst = 0.0, worstIdentity = 0.0;
                for (const Vec3& q : probes(rng, g.domain(), 100))
                {
                    const Vec3 f = kind == Interpolation::Trilinear ? g.evaluate(q) : o.evaluate(q);
                    const Vec3 expected = (1.0 - s) * q + s * f;
                    worst = std::max(worst, relativeError(blended.evaluate(q), expected, diag));
                    worstIdentity =
                        std::max(worstIdentity, relativeError(identity.evaluate(q), q, diag));
                }
                EXPECT_LE(worst, 1e-10)
                    << interpolationName(kind) << " " << borderRuleName(rule) << " s " << s;
                EXPECT_LE(worstIdentity, 1e-10)
                    << interpolationName(kind) << " " << borderRuleName(rule);
            }
    Grid g;
    EXPECT_FALSE(g.blendWithIdentity(std::nan("")).ok());
    EXPECT_FALSE(g.blendWithIdentity(std::numeric_limits<double>::infinity()).ok());
}

// The B-spline fit passes through the sampled function at every lattice point under each rule.
TEST(BorderRuleTest, BSplineFitInterpolatesTheSamplesUnderEveryRule)
{
    const Box box(Vec3(0.0, -1.0, 0.0), Vec3(2.0, 1.0, 0.5));
    const Function f = [](const Vec3& q)
    { return Vec3(q.x + 0.3 * std::sin(2.0 * q.y), q.y + 0.2 * q.x * q.x, q.z + 0.1 * q.x * q.y); };
    for (const IVec3& res : {IVec3(1, 1, 1), IVec3(2, 3, 1), IVec3(5, 4, 3)})
        for (BorderRule rule : Rules)
        {
            Grid g;
            ASSERT_TRUE(Grid::sample(res, box, f, Interpolation::CubicBSpline, rule, g).ok());
            EXPECT_EQ(g.borderRule(), rule);
            double worst = 0.0;
            for (int k = 0; k <= res.z; ++k)
                for (int j = 0; j <= res.y; ++j)
                    for (int i = 0; i <= res.x; ++i)
                    {
                        const Vec3 x = g.latticePoint(i, j, k);
                        worst = std::max(worst, glm::length(oracleOf(g).evaluate(x) - f(x)));
                    }
            EXPECT_LE(worst, 1e-12) << borderRuleName(rule) << " " << res.x << res.y << res.z;
        }
    Grid g;
    EXPECT_FALSE(
        Grid::sample(IVec3(2), box, f, Interpolation::CubicBSpline, BorderRule(7), g).ok());
}

// Affine control points are the affine map only under the linear rule; under CLAMPED a
// translation stays affine, under ZERO only the identity.
TEST(BorderRuleTest, AffineOnlyWhereTheRuleKeepsTheMapAffine)
{
    const Box box(Vec3(0.0), Vec3(1.0, 2.0, 1.0));
    const double c = std::cos(0.3), sn = std::sin(0.3);
    const Function rotate = [&](const Vec3& q)
    { return Vec3(c * q.x - sn * q.y, sn * q.x + c * q.y, q.z) + Vec3(1.0, 2.0, 3.0); };
    const Function shift = [](const Vec3& q) { return q + Vec3(1.0, 2.0, 3.0); };
    for (Interpolation kind : Kinds)
        for (const IVec3& res : {IVec3(1), IVec3(3, 2, 2)})
        {
            Grid g;
            ASSERT_TRUE(Grid::sample(res, box, rotate, g).ok());
            g.setInterpolation(kind);
            EXPECT_TRUE(g.isAffine());
            g.setBorderRule(BorderRule::Clamped);
            EXPECT_FALSE(g.isAffine());
            // And it is not: near a face the clamped ghosts bend the rotated lattice.
            const Vec3 q = box.fromUnit(Vec3(0.02, 0.5, 0.5));
            EXPECT_GT(glm::length(g.evaluate(q) - rotate(q)), 1e-4);
            g.setBorderRule(BorderRule::Zero);
            EXPECT_FALSE(g.isAffine());
            ASSERT_TRUE(Grid::sample(res, box, shift, g).ok());
            g.setInterpolation(kind);
            g.setBorderRule(BorderRule::Clamped);
            EXPECT_TRUE(g.isAffine());
            g.setBorderRule(BorderRule::Zero);
            EXPECT_FALSE(g.isAffine());
            g.resetToIdentity();
            EXPECT_TRUE(g.isAffine());
        }
}

// Composition with an affine map (Grid::transform, compose(Mat4, ...)) stays exact under every
// rule: the rule's displacements are measured from the transformed lattice (the base map).
TEST(BorderRuleTest, AffineCompositionIsExactUnderEveryRule)
{
    std::mt19937 rng(3);
    Mat4 m(1.0);
    m[0] = glm::dvec4(0.8, 0.3, -0.2, 0.0);
    m[1] = glm::dvec4(-0.4, 1.1, 0.1, 0.0);
    m[2] = glm::dvec4(0.1, 0.2, 0.9, 0.0);
    m[3] = glm::dvec4(4.0, -2.0, 7.0, 1.0);
    for (Interpolation kind : Kinds)
        for (BorderRule rule : Rules)
        {
            const Grid g = randomGrid(rng, kind, rule);
            Grid c;
            ASSERT_TRUE(compose(m, g, c).ok());
            EXPECT_EQ(c.borderRule(), rule);
            EXPECT_FALSE(c.isIdentity());
            const Oracle o = oracleOf(g);
            double worst = 0.0;
            for (const Vec3& q : probes(rng, g.domain(), 200))
                worst =
                    std::max(worst, relativeError(c.evaluate(q), transformPoint(m, o.evaluate(q)),
                                                  g.domain().diagonal()));
            EXPECT_LE(worst, 1e-10) << interpolationName(kind) << " " << borderRuleName(rule);
            // Refined into trilinear cells, the cubic is met at the new nodes.
            Grid fine;
            ASSERT_TRUE(c.refine(IVec3(2), fine).ok());
            for (int i = 0; i <= fine.resolution().x; ++i)
            {
                const Vec3 x = fine.latticePoint(i, 1, 0);
                EXPECT_LE(glm::length(fine.point(i, 1, 0) - transformPoint(m, o.evaluate(x))),
                          1e-10 * g.domain().diagonal());
            }
        }
}

// bounds() holds the image of the domain under every rule (B-spline: the ghost points join the
// hull; Catmull-Rom: the cells' Bezier boxes of the rule's taps).
TEST(BorderRuleTest, BoundsHoldTheImageOfTheDomain)
{
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (Interpolation kind : Kinds)
        for (BorderRule rule : Rules)
            for (int trial = 0; trial < 10; ++trial)
            {
                const Grid g = randomGrid(rng, kind, rule);
                const Box b = g.bounds();
                const double slack = 1e-12 * g.domain().diagonal();
                for (int i = 0; i < 2000; ++i)
                {
                    const Vec3 p = g.evaluate(g.domain().fromUnit(Vec3(u(rng), u(rng), u(rng))));
                    for (int a = 0; a < 3; ++a)
                    {
                        ASSERT_GE(p[a], b.min[a] - slack) << borderRuleName(rule);
                        ASSERT_LE(p[a], b.max[a] + slack) << borderRuleName(rule);
                    }
                }
            }
}
