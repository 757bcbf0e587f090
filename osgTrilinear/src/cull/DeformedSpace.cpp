// SPDX-License-Identifier: MIT
#include "cull/DeformedSpace.h"

#include <osgTrilinear/Convert>

namespace osgTrilinear
{

osg::Matrixd localAffineMap(const math::Grid& grid, const osg::Vec3d& q)
{
    const math::Vec3 mq = convert::toMath(q);
    const math::Vec3 g = grid.evaluate(mq);
    const math::Mat3 J = grid.jacobian(mq);
    const math::Vec3 t = g - J * mq;
    osg::Matrixd m;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            m(r, c) = J[r][c]; // row r: the image of axis r
    m(3, 0) = t.x;
    m(3, 1) = t.y;
    m(3, 2) = t.z;
    m(0, 3) = m(1, 3) = m(2, 3) = 0.0;
    m(3, 3) = 1.0;
    return m;
}

osg::Vec3d DeformedSpace::toEye(const osg::Vec3d& p, const osg::Matrixd& m) const
{
    math::Vec3 q = convert::toMath(p * m + origin);
    if (inner)
        q = inner->evaluate(q);
    return convert::toOsg(outer->evaluate(q)) * outerModelView;
}

osg::Matrixd DeformedSpace::affineAt(const osg::Vec3d& p, const osg::Matrixd& m) const
{
    osg::Matrixd a = m * osg::Matrixd::translate(origin);
    osg::Vec3d q = p * a;
    if (inner)
    {
        a = a * localAffineMap(*inner, q);
        q = convert::toOsg(inner->evaluate(convert::toMath(q)));
    }
    return a * localAffineMap(*outer, q) * outerModelView;
}

osg::Matrixd DeformedSpace::undeformed(const osg::Matrixd& m) const
{
    osg::Matrixd a = m * osg::Matrixd::translate(origin);
    if (inner)
        a = a * innerLinear;
    return a * outerModelView;
}

} // namespace osgTrilinear
