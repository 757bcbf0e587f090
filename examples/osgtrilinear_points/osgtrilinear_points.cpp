// SPDX-License-Identifier: MIT
// Deforms a set of points with grids sampled from analytic deformations and prints what
// happened to them: the math core alone, no scene graph.
#include <osgTrilinear/math/Compose>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Inverse>

#include <cstdio>

using namespace osgTrilinear::math;

int main()
{
    const Box box(Vec3(0.0), Vec3(4.0, 1.0, 0.25));
    const Vec3 points[] = {
        {0.0, 0.0, 0.0}, {1.0, 0.5, 0.1}, {2.0, 0.5, 0.25}, {4.0, 1.0, 0.0}, {5.0, 0.5, 0.1}};

    Grid torusGrid;
    if (Status s =
            Grid::sample(IVec3(32, 16, 1), box,
                         torus(box, 2.0, 0.5, 6.283185307179586, 6.283185307179586), torusGrid);
        !s)
    {
        std::fprintf(stderr, "error: %s\n", s.message().c_str());
        return 1;
    }
    std::printf(
        "torus grid %dx%dx%d over [0,4]x[0,1]x[0,0.25], %zu control points, %zu folded cells\n",
        torusGrid.resolution().x, torusGrid.resolution().y, torusGrid.resolution().z,
        torusGrid.pointCount(), torusGrid.foldedCells().size());
    for (const Vec3& q : points)
    {
        const Vec3 p = torusGrid.evaluate(q);
        const InverseResult back = inverse(torusGrid, p);
        std::printf("  (%6.3f %6.3f %6.3f) -> (%7.4f %7.4f %7.4f)  det J %8.4f  inverse %s (%6.3f "
                    "%6.3f %6.3f)\n",
                    q.x, q.y, q.z, p.x, p.y, p.z, glm::determinant(torusGrid.jacobian(q)),
                    back.converged() ? "ok" : "failed", back.local.x, back.local.y, back.local.z);
    }

    // A twisted bar, bent afterwards: the composition of two grids, error-bounded.
    const Box bar(Vec3(-0.5, -0.5, 0.0), Vec3(0.5, 0.5, 4.0));
    Grid twisted, bent;
    Grid::sample(IVec3(2, 2, 8), bar, twist(bar, Axis::Z, 1.5707963267948966), twisted);
    const Box bentDomain(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 4.0));
    Grid::sample(IVec3(2, 2, 16), bentDomain, bend(bentDomain, Axis::Z, 1.5707963267948966), bent);
    ComposeResult composed;
    if (Status s = compose(bent, twisted, ComposeOptions(), composed); !s)
    {
        std::fprintf(stderr, "error: %s\n", s.message().c_str());
        return 1;
    }
    std::printf("bend o twist: composed %dx%dx%d, measured error %.3g (tolerance %.3g)%s\n",
                composed.grid.resolution().x, composed.grid.resolution().y,
                composed.grid.resolution().z, composed.error, composed.tolerance,
                composed.capped ? ", capped" : "");
    for (const Vec3& q : {Vec3(0.5, 0.5, 0.0), Vec3(0.5, 0.5, 2.0), Vec3(0.5, 0.5, 4.0)})
    {
        const Vec3 exact = bent.evaluate(twisted.evaluate(q));
        const Vec3 p = composed.grid.evaluate(q);
        std::printf(
            "  (%4.1f %4.1f %4.1f) -> (%7.4f %7.4f %7.4f), exact nested (%7.4f %7.4f %7.4f)\n", q.x,
            q.y, q.z, p.x, p.y, p.z, exact.x, exact.y, exact.z);
    }
    return 0;
}
