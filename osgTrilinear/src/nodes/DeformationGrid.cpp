// SPDX-License-Identifier: MIT
#include <osgTrilinear/DeformationGrid>

#include <osgTrilinear/Convert>

#include <osg/Notify>

namespace osgTrilinear
{

using namespace convert;

DeformationGrid::DeformationGrid() = default;

DeformationGrid::DeformationGrid(const DeformationGrid& node, const osg::CopyOp& copyop)
    : DeformationNode(node, copyop)
{
}

bool DeformationGrid::setResolution(int nx, int ny, int nz)
{
    return editResolution("setResolution", math::IVec3(nx, ny, nz));
}

osg::Vec3i DeformationGrid::getResolution() const
{
    const math::IVec3 r = getControlGrid().resolution();
    return osg::Vec3i(r.x, r.y, r.z);
}

bool DeformationGrid::setControlPoint(int i, int j, int k, const osg::Vec3d& point)
{
    // O(1): the linearity is derived again only when asked for.
    return editPoint("setControlPoint", i, j, k, point);
}

osg::Vec3d DeformationGrid::getControlPoint(int i, int j, int k) const
{
    osg::Vec3d point;
    getControlPoint(i, j, k, point);
    return point;
}

bool DeformationGrid::getControlPoint(int i, int j, int k, osg::Vec3d& point) const
{
    if (!getControlGrid().isValidIndex(i, j, k))
    {
        const math::IVec3 r = getControlGrid().resolution();
        OSG_WARN << "osgTrilinear::" << className() << "::getControlPoint: point " << i << "," << j
                 << "," << k << " is outside the lattice (indices up to " << r.x << "," << r.y
                 << "," << r.z << ")" << std::endl;
        return false;
    }
    point = toOsg(getControlGrid().point(i, j, k));
    return true;
}

bool DeformationGrid::setControlPoints(const std::vector<osg::Vec3d>& points)
{
    std::vector<math::Vec3> pts(points.size());
    for (std::size_t n = 0; n < points.size(); ++n)
        pts[n] = toMath(points[n]);
    return editPoints("setControlPoints", pts);
}

std::vector<osg::Vec3d> DeformationGrid::getControlPoints() const
{
    std::vector<osg::Vec3d> pts(getControlGrid().pointCount());
    for (std::size_t n = 0; n < pts.size(); ++n)
        pts[n] = toOsg(getControlGrid().points()[n]);
    return pts;
}

bool DeformationGrid::setInterpolation(Interpolation kind)
{
    return editInterpolation("setInterpolation", math::Interpolation(int(kind)));
}

DeformationGrid::Interpolation DeformationGrid::getInterpolation() const
{
    return Interpolation(int(getControlGrid().interpolation()));
}

bool DeformationGrid::setBorderRule(BorderRule rule)
{
    return editBorderRule("setBorderRule", math::BorderRule(int(rule)));
}

DeformationGrid::BorderRule DeformationGrid::getBorderRule() const
{
    return BorderRule(int(getControlGrid().borderRule()));
}

bool DeformationGrid::setDomain(const osg::BoundingBoxd& domain)
{
    return editDomain("setDomain", domain);
}

void DeformationGrid::resetToIdentity()
{
    editIdentity();
}

void DeformationGrid::setGrid(const math::Grid& grid)
{
    assignGrid(grid);
}

} // namespace osgTrilinear
