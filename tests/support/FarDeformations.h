// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#pragma once

// A bar and deformations that move it far beyond its undeformed box (bent, wound, lifted): the
// content of the tests of what frames cameras and shadows from bounds.

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/math/Grid>

#include <osg/BoundingBox>
#include <osg/Geometry>

namespace testsupport
{

/** The bar: 10 x 1 x 1 along x, 0.5 above the plane z = 0. */
const osg::BoundingBox BarBox(-5.0f, -0.5f, 0.5f, 5.0f, 0.5f, 1.5f);

/** The bar as a mesh of 100 segments along x (per-vertex normals, indexed triangles). */
osg::ref_ptr<osg::Geometry> makeBar();

osgTrilinear::math::Box domainOf(const osg::BoundingBox& b);

/** Bends the bar's x extent upwards into an arc of angle (radians): it rises far above its
 *  box (7 above it at 120 degrees). */
osgTrilinear::math::Function bendUp(double angle);

/** Winds the bar three quarters round the z axis at radius 3, rising by 3 and turning about its
 *  own axis by 90 degrees on the way. */
osgTrilinear::math::Vec3 helix(const osgTrilinear::math::Vec3& p);

/** Lifts the bar by 2.5 (two and a half times its height), its ends by 1 more. */
osgTrilinear::math::Vec3 lift(const osgTrilinear::math::Vec3& p);

/** Twists the bar by 90 degrees about its axis along its length. */
osgTrilinear::math::Vec3 twist(const osgTrilinear::math::Vec3& p);

/** A DeformationGrid over BarBox sampling f with cells cells; null when sampling fails. */
osg::ref_ptr<osgTrilinear::DeformationGrid>
sampledGrid(const osgTrilinear::math::IVec3& cells, const osgTrilinear::math::Function& f,
            osgTrilinear::math::Interpolation kind = osgTrilinear::math::Interpolation::Trilinear);

} // namespace testsupport
