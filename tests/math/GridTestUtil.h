// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// What the grid tests share (GridTest.cpp, GridInputTest.cpp).
#pragma once

#include <osgTrilinear/math/Grid>

#include "MathTestUtil.h"

#include <gtest/gtest.h>

#include <vector>

namespace gridtest
{

using namespace osgTrilinear::math;
using testutil::Rng;

// A grid with random (possibly folded) control points: evaluation must not care.
inline Grid randomGrid(Rng& rng, const IVec3& res, const Box& domain)
{
    Grid g;
    EXPECT_TRUE(Grid::create(res, domain, g).ok());
    std::vector<Vec3> pts(g.pointCount());
    for (Vec3& p : pts)
        p = rng.vec(-3.0, 3.0);
    EXPECT_TRUE(g.setPoints(pts).ok());
    return g;
}

// Everything a failed call must leave untouched.
struct Snapshot
{
    IVec3 res;
    Box domain;
    std::vector<Vec3> points;

    explicit Snapshot(const Grid& g) : res(g.resolution()), domain(g.domain()), points(g.points())
    {
    }

    bool same(const Grid& g) const
    {
        return g.resolution() == res && g.domain().min == domain.min &&
               g.domain().max == domain.max && g.points() == points;
    }
};

} // namespace gridtest
