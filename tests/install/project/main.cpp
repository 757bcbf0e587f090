// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Built against an installed osgTrilinear: the math core, a node and the version must all be
// usable through find_package(osgTrilinear) alone; a node saved and read back through osgDB with
// no OSG_LIBRARY_PATH (the nodekit finds its installed plugin). Exits non-zero on any mismatch.
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/Version>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Grid>

#include <osg/ref_ptr>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include <cstdio>
#include <cstring>

using namespace osgTrilinear::math;

namespace
{

int failures = 0;

void check(bool ok, const char* what)
{
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what);
    if (!ok)
        ++failures;
}

bool near(const Vec3& a, const Vec3& b)
{
    return glm::length(a - b) < 1e-12;
}

} // namespace

int main()
{
    check(std::strcmp(osgTrilinearGetVersion(), EXPECTED_VERSION) == 0,
          "library version matches the package");

    // A twist by 90 degrees about z over [-1,1]^2 x [0,2], sampled on a 2x2x2 grid: the node at
    // (1, 0, 2) (top, +x) goes to (0, 1, 2); the bottom is not rotated.
    const Box box(Vec3(-1.0, -1.0, 0.0), Vec3(1.0, 1.0, 2.0));
    Grid grid;
    const Status s = Grid::sample(IVec3(2), box, twist(box, Axis::Z, 1.5707963267948966), grid);
    check(s.ok(), "Grid::sample");
    check(grid.pointCount() == 27, "3x3x3 control points");
    check(near(grid.evaluate(Vec3(1.0, 0.0, 2.0)), Vec3(0.0, 1.0, 2.0)), "twisted top node");
    check(near(grid.evaluate(Vec3(1.0, 0.0, 0.0)), Vec3(1.0, 0.0, 0.0)), "untwisted bottom node");

    // Bad input is refused through the installed library too.
    check(!Grid::create(IVec3(0, 1, 1), box, grid).ok(), "resolution 0 refused");

    // The scene-graph layer links and behaves: a default node is the linear identity.
    osg::ref_ptr<osgTrilinear::TrilinearTransform> node = new osgTrilinear::TrilinearTransform;
    check(node->isLinear(), "identity TrilinearTransform is linear");
    check(node->getCorner(7) == osg::Vec3d(1.0, 1.0, 1.0), "corner 7 of the unit cube");

    // Saved and read back: the corner must come back (a missing wrapper writes an empty node).
    node->setCorner(7, osg::Vec3d(1.5, 1.25, 2.0));
    check(osgDB::writeNodeFile(*node, "install_check.osgt"), "writeNodeFile");
    osg::ref_ptr<osgTrilinear::TrilinearTransform> back =
        dynamic_cast<osgTrilinear::TrilinearTransform*>(
            osgDB::readRefNodeFile("install_check.osgt").get());
    check(back.valid() && back->getCorner(7) == osg::Vec3d(1.5, 1.25, 2.0),
          "corner 7 read back from .osgt");

    return failures == 0 ? 0 : 1;
}
