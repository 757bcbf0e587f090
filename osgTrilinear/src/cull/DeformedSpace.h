// SPDX-License-Identifier: MIT
// Where the frames below an active non-linear deformation land in eye space, evaluated on the
// CPU during cull (internal): the nodes that OpenSceneGraph places from the model-view matrix
// (LODs, billboards, AutoTransforms, depth-sorted drawables) are placed with it.
#pragma once

#include <osgTrilinear/math/Grid>

#include <osg/Matrixd>
#include <osg/Vec3d>

namespace osgTrilinear
{

/** x -> g(q) + J (x - q), the local affine map of grid at q, as an OSG (row-vector) matrix. */
osg::Matrixd localAffineMap(const math::Grid& grid, const osg::Vec3d& q);

/**
 * Below an active deformation the cull visitor's model-view matrix M maps a frame into the
 * innermost deformation's local space (less its domain origin, for precision); from there the
 * inner stage (nested paths) maps into the outermost deformation's local space, its grid
 * deforms, and the model-view matrix at the outermost deformation carries to eye space.
 */
struct DeformedSpace
{
    const math::Grid* outer = nullptr; ///< the outermost deformation's grid
    osg::Matrixd outerModelView;       ///< the model-view matrix at the outermost deformation
    osg::Vec3d referenceViewPoint;     ///< the cull's reference view point there (eye space)
    const math::Grid* inner = nullptr; ///< nested paths: the inner stage
    /** Nested paths: the linear transforms between this node's local space and the outermost
     *  deformation's (what the inner stage is without the deformations). */
    osg::Matrixd innerLinear;
    osg::Vec3d origin; ///< the translation pushed below the innermost deformation

    bool valid() const { return outer != nullptr; }

    /** The deformed eye-space position of p, a point of the frame whose model-view matrix is m. */
    osg::Vec3d toEye(const osg::Vec3d& p, const osg::Matrixd& m) const;

    /** The affine map from that frame to eye space that agrees with the deformation at p to
     *  first order (what the model-view matrix would be if the deformation were linear there). */
    osg::Matrixd affineAt(const osg::Vec3d& p, const osg::Matrixd& m) const;

    /** The frame's map to eye space with the deformations left out (its linear transforms). */
    osg::Matrixd undeformed(const osg::Matrixd& m) const;
};

} // namespace osgTrilinear
