// SPDX-License-Identifier: MIT
#include <osgTrilinear/TrilinearTransform>

#include <osgTrilinear/Convert>

#include <osg/Notify>

namespace osgTrilinear
{

using namespace convert;

namespace
{

// The grid would name a bad point by its lattice index (i, j, k); a cuboid's user thinks in
// corners 0..7.
math::Status cornerStatus(unsigned int i, const osg::Vec3d& corner)
{
    const math::Vec3 p = toMath(corner);
    if (math::isInRange(p))
        return math::Status();
    return math::Status::error(
        "corner " + std::to_string(i) +
        (math::isFinite(p) ? " is beyond +-1e30 (math::MaxCoordinate)" : " is not finite"));
}

} // namespace

TrilinearTransform::TrilinearTransform() = default;

TrilinearTransform::TrilinearTransform(const TrilinearTransform& node, const osg::CopyOp& copyop)
    : DeformationNode(node, copyop)
{
}

bool TrilinearTransform::setCorner(unsigned int i, const osg::Vec3d& corner)
{
    if (i > 7)
        return report("setCorner", math::Status::error("corner index " + std::to_string(i) +
                                                       " is outside 0..7"));
    const math::Status s = cornerStatus(i, corner);
    if (!s)
        return report("setCorner", s);
    return editPoint("setCorner", int(i & 1), int((i >> 1) & 1), int((i >> 2) & 1), corner);
}

osg::Vec3d TrilinearTransform::getCorner(unsigned int i) const
{
    osg::Vec3d corner;
    getCorner(i, corner);
    return corner;
}

bool TrilinearTransform::getCorner(unsigned int i, osg::Vec3d& corner) const
{
    if (i > 7)
    {
        OSG_WARN << "osgTrilinear::" << className() << "::getCorner: corner index " << i
                 << " is outside 0..7" << std::endl;
        return false;
    }
    corner = toOsg(getControlGrid().points()[i]);
    return true;
}

bool TrilinearTransform::setCorners(const osg::Vec3d corners[8])
{
    std::vector<math::Vec3> pts(8);
    for (unsigned int i = 0; i < 8; ++i)
    {
        const math::Status s = cornerStatus(i, corners[i]);
        if (!s)
            return report("setCorners", s);
        pts[i] = toMath(corners[i]);
    }
    return editPoints("setCorners", pts);
}

void TrilinearTransform::getCorners(osg::Vec3d corners[8]) const
{
    for (int i = 0; i < 8; ++i)
        corners[i] = toOsg(getControlGrid().points()[i]);
}

bool TrilinearTransform::setDomain(const osg::BoundingBoxd& domain)
{
    return editDomain("setDomain", domain);
}

void TrilinearTransform::resetToIdentity()
{
    editIdentity();
}

} // namespace osgTrilinear
