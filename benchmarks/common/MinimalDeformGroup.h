// SPDX-License-Identifier: MIT
// The bare minimal trilinear shader of the benchmarks (benchmarks/shaders/bench_minimal.vert):
// eight texelFetch and the polynomial, position only, set up outside the nodekit. It is the
// limit any implementation can reach on the same mesh (issues 6 and 7), so the frame benchmarks
// measure the nodekit against it.
#pragma once

#include <osgTrilinear/math/Grid>

#include <osg/Group>
#include <osg/Matrixd>

namespace benchsupport
{

/** A group that draws its children through the minimal shader with grid g, the grid's space
 *  mapped to clip space by outerMVP (OSG's row-vector convention: view * projection); filtered:
 *  one filtered fetch (bench_minimal_filtered.vert, the paper's way) instead of the eight
 *  texelFetch. Below the group the model-view matrix is the linear part only (as below the
 *  nodekit's deformations) and culling is off, since the shader deforms later. */
osg::ref_ptr<osg::Group> makeMinimalDeformGroup(const osgTrilinear::math::Grid& g,
                                                const osg::Matrixd& outerMVP,
                                                bool filtered = false);

/** The same group with the lit minimal shader (bench_minimal_lit.vert): the normal by the
 *  grid's Jacobian and one directional light with the material, the grid's space mapped to eye
 *  space by outerModelView (the view matrix) and to clip space by projection. */
osg::ref_ptr<osg::Group> makeMinimalLitDeformGroup(const osgTrilinear::math::Grid& g,
                                                   const osg::Matrixd& outerModelView,
                                                   const osg::Matrixd& projection);

} // namespace benchsupport
