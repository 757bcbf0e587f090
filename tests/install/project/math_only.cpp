// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Built against osgTrilinear::math alone (no OpenSceneGraph on its include or link line):
// evaluates a sampled bend and its inverse. Exits non-zero on any mismatch.
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Grid>
#include <osgTrilinear/math/Inverse>

#include <cstdio>

using namespace osgTrilinear::math;

int main()
{
    const Box box(Vec3(-1.0, -1.0, -1.0), Vec3(1.0, 1.0, 1.0));
    Grid grid;
    if (!Grid::sample(IVec3(4), box, twist(box, Axis::Z, 0.5), grid).ok())
    {
        std::printf("FAILED: Grid::sample\n");
        return 1;
    }
    const Vec3 p(0.3, -0.2, 0.4);
    const Vec3 q = grid.evaluate(p);
    const InverseResult back = inverse(grid, q);
    const bool ok = back.converged() && glm::length(back.local - p) < 1e-9;
    std::printf("%s: the math core alone (inverse of a twisted point)\n", ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
}
