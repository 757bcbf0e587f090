/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// DeformationGrid: the domain box, the resolution and the control points (x fastest).

#include <osgTrilinear/DeformationGrid>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

#include <vector>

namespace
{

using osgTrilinear::DeformationGrid;
namespace math = osgTrilinear::math;
namespace ser = osgTrilinear::serializers;

std::size_t pointCount(const osg::Vec3i& r)
{
    return std::size_t(r.x() + 1) * std::size_t(r.y() + 1) * std::size_t(r.z() + 1);
}

std::string resolutionText(const osg::Vec3i& r)
{
    return std::to_string(r.x()) + "x" + std::to_string(r.y()) + "x" + std::to_string(r.z());
}

// Read before Resolution: setResolution() resets the points to the identity of the domain.
bool checkDomain(const DeformationGrid& node)
{
    return !ser::isUnitCube(node.getDomain());
}

bool readDomain(osgDB::InputStream& is, DeformationGrid& node)
{
    if (ser::failedBefore(is))
        return false;
    osg::BoundingBoxd domain;
    if (!ser::readDomain(is, "DeformationGrid::Domain", domain))
        return false;
    node.setDomain(domain);
    return true;
}

bool writeDomain(osgDB::OutputStream& os, const DeformationGrid& node)
{
    ser::writeDomain(os, node.getDomain());
    return true;
}

bool checkResolution(const DeformationGrid& node)
{
    return node.getResolution() != osg::Vec3i(1, 1, 1);
}

// The resolution is checked against math::Grid's caps before anything is allocated.
bool readResolution(osgDB::InputStream& is, DeformationGrid& node)
{
    if (ser::failedBefore(is))
        return false;
    int nx = 0, ny = 0, nz = 0;
    is >> nx >> ny >> nz;
    if (ser::failedBefore(is))
        return false;
    const math::Status s = math::Grid::checkResolution(math::IVec3(nx, ny, nz));
    if (!s)
        return ser::fail(is, "DeformationGrid::Resolution", s.message());
    node.setResolution(nx, ny, nz);
    return true;
}

bool writeResolution(osgDB::OutputStream& os, const DeformationGrid& node)
{
    const osg::Vec3i r = node.getResolution();
    os << r.x() << r.y() << r.z() << std::endl;
    return true;
}

// Always written: the identity depends on the domain and the resolution.
bool checkControlPoints(const DeformationGrid&)
{
    return true;
}

// The count must be the resolution's (already read), so it is bounded by
// math::Grid::MaxControlPoints before the vector is sized.
bool readControlPoints(osgDB::InputStream& is, DeformationGrid& node)
{
    if (ser::failedBefore(is))
        return false;
    const char* where = "DeformationGrid::ControlPoints";
    const unsigned int count = is.readSize();
    if (ser::failedBefore(is))
        return false;
    const osg::Vec3i res = node.getResolution();
    const std::size_t expected = pointCount(res);
    if (count != expected)
        return ser::fail(is, where,
                         std::to_string(count) + " points in the file, resolution " +
                             resolutionText(res) + " needs " + std::to_string(expected));
    is >> is.BEGIN_BRACKET;
    std::vector<osg::Vec3d> points(expected);
    for (osg::Vec3d& p : points)
        if (!ser::readFinite(is, where, p))
            return false;
    is >> is.END_BRACKET;
    if (ser::failedBefore(is))
        return false;
    node.setControlPoints(points);
    return true;
}

bool writeControlPoints(osgDB::OutputStream& os, const DeformationGrid& node)
{
    const std::vector<osg::Vec3d> points = node.getControlPoints();
    os.writeSize(static_cast<unsigned int>(points.size()));
    os << os.BEGIN_BRACKET << std::endl;
    for (const osg::Vec3d& p : points)
    {
        ser::writeVec3d(os, p);
        os << std::endl;
    }
    os << os.END_BRACKET << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_DeformationGrid,
                               new osgTrilinear::DeformationGrid, osgTrilinear::DeformationGrid,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode osgTrilinear::DeformationGrid")
{
    // Version 0 of the osgTrilinear domain (see DeformationNode.cpp).
    ADD_USER_SERIALIZER(Domain);
    ADD_USER_SERIALIZER(Resolution);
    ADD_USER_SERIALIZER(ControlPoints);
}
