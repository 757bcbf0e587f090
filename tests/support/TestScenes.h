// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#pragma once

// Meshes, textures and deformation nodes shared by the tests: geometry built the way OSG's own
// plugins build it (vertex, normal, colour and texture coordinate arrays, DrawElements).

#include <osgTrilinear/TrilinearTransform>

#include <osg/BoundingBox>
#include <osg/Geometry>
#include <osg/Texture2D>

namespace testsupport
{

/** A lat-long sphere (or the band from polar angle phi0 to phi1) with unit per-vertex normals,
 *  (u, v) texture coordinates on unit 0 and, when colors is true, per-vertex colours that vary
 *  over the surface. */
osg::ref_ptr<osg::Geometry> makeLatLongSphere(float radius, int slices, int stacks,
                                              double phi0 = 0.0, double phi1 = 3.14159265358979,
                                              bool colors = true);

/** A lat-long sphere of slices x stacks quads around centre: vertices and unit per-vertex
 *  normals only, indexed triangles (32-bit). */
osg::ref_ptr<osg::Geometry> makeSphere(const osg::Vec3& centre, float radius,
                                       unsigned int slices = 16, unsigned int stacks = 10);

/** A finely tessellated square at height z facing +z, with texture coordinates and colours (per
 *  vertex lighting needs the vertices). */
osg::ref_ptr<osg::Geometry> makeFloor(float half, float z, int cells);

/** A 64x64 RGBA checker texture (8x8 squares, red on cream), LINEAR filtered, REPEAT wrap. */
osg::ref_ptr<osg::Texture2D> makeCheckerTexture();

/** A non-linear TrilinearTransform over box (never linear for amount > 0): corner 7 pulled by
 *  (0.2, -0.1, 0.15) * amount and, for taper > 0, the four top corners (z max) first drawn towards
 *  the z axis by the factor 1 - taper * amount. */
osg::ref_ptr<osgTrilinear::TrilinearTransform> bentCuboid(const osg::BoundingBoxd& box,
                                                          double amount, double taper = 0.0);

} // namespace testsupport
