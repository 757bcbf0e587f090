#include <osgTrilinear/DeformationGrid>

#include <osgTrilinear/Convert>

namespace osgTrilinear
{

using namespace convert;

DeformationGrid::DeformationGrid() = default;

DeformationGrid::DeformationGrid(const DeformationGrid& node, const osg::CopyOp& copyop)
    : DeformationNode(node, copyop)
{
}

void DeformationGrid::setResolution(int nx, int ny, int nz)
{
    editResolution("setResolution", math::IVec3(nx, ny, nz));
}

osg::Vec3i DeformationGrid::getResolution() const
{
    const math::IVec3 r = _grid.resolution();
    return osg::Vec3i(r.x, r.y, r.z);
}

void DeformationGrid::setControlPoint(int i, int j, int k, const osg::Vec3d& point)
{
    // O(1): the linearity is derived again only when asked for.
    editPoint("setControlPoint", i, j, k, point);
}

osg::Vec3d DeformationGrid::getControlPoint(int i, int j, int k) const
{
    if (!_grid.isValidIndex(i, j, k))
        return osg::Vec3d();
    return toOsg(_grid.point(i, j, k));
}

void DeformationGrid::setControlPoints(const std::vector<osg::Vec3d>& points)
{
    std::vector<math::Vec3> pts(points.size());
    for (std::size_t n = 0; n < points.size(); ++n)
        pts[n] = toMath(points[n]);
    editPoints("setControlPoints", pts);
}

std::vector<osg::Vec3d> DeformationGrid::getControlPoints() const
{
    std::vector<osg::Vec3d> pts(_grid.pointCount());
    for (std::size_t n = 0; n < pts.size(); ++n)
        pts[n] = toOsg(_grid.points()[n]);
    return pts;
}

void DeformationGrid::setInterpolation(Interpolation kind)
{
    editInterpolation("setInterpolation", math::Interpolation(int(kind)));
}

DeformationGrid::Interpolation DeformationGrid::getInterpolation() const
{
    return Interpolation(int(_grid.interpolation()));
}

void DeformationGrid::setDomain(const osg::BoundingBoxd& domain)
{
    editDomain("setDomain", domain);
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
