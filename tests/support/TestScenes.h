/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#pragma once

// Meshes and textures shared by the fidelity GL tests: built the way OSG's own plugins build
// geometry (vertex, normal, colour and texture coordinate arrays, DrawElements).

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

/** A finely tessellated square at height z facing +z, with texture coordinates and colours (per
 *  vertex lighting needs the vertices). */
osg::ref_ptr<osg::Geometry> makeFloor(float half, float z, int cells);

/** A 64x64 RGBA checker texture (8x8 squares, red on cream), LINEAR filtered, REPEAT wrap. */
osg::ref_ptr<osg::Texture2D> makeCheckerTexture();

} // namespace testsupport
