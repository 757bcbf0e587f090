#include <osgTrilinear/TrilinearTransform>

#include <osgTrilinear/Convert>

namespace osgTrilinear
{

using namespace convert;

TrilinearTransform::TrilinearTransform() = default;

TrilinearTransform::TrilinearTransform(const TrilinearTransform& node, const osg::CopyOp& copyop)
    : DeformationNode(node, copyop)
{
}

void TrilinearTransform::setCorner(unsigned int i, const osg::Vec3d& corner)
{
    if (i > 7)
    {
        report("setCorner",
               math::Status::error("corner index " + std::to_string(i) + " is outside 0..7"));
        return;
    }
    editPoint("setCorner", int(i & 1), int((i >> 1) & 1), int((i >> 2) & 1), corner);
}

osg::Vec3d TrilinearTransform::getCorner(unsigned int i) const
{
    if (i > 7)
        return osg::Vec3d();
    return toOsg(_grid.points()[i]);
}

void TrilinearTransform::setCorners(const osg::Vec3d corners[8])
{
    std::vector<math::Vec3> pts(8);
    for (int i = 0; i < 8; ++i)
        pts[i] = toMath(corners[i]);
    editPoints("setCorners", pts);
}

void TrilinearTransform::getCorners(osg::Vec3d corners[8]) const
{
    for (int i = 0; i < 8; ++i)
        corners[i] = toOsg(_grid.points()[i]);
}

void TrilinearTransform::setDomain(const osg::BoundingBoxd& domain)
{
    editDomain("setDomain", domain);
}

void TrilinearTransform::resetToIdentity()
{
    editIdentity();
}

} // namespace osgTrilinear
