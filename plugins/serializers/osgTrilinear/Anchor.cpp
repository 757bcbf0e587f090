/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Anchor: the triangle's three host vertex indices and the barycentric coordinates of the
// position and of the tangent point.

#include <osgTrilinear/Anchor>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

namespace
{

using osgTrilinear::Anchor;
namespace ser = osgTrilinear::serializers;

bool checkVertices(const Anchor&)
{
    return true;
}

bool readVertices(osgDB::InputStream& is, Anchor& a)
{
    if (ser::failedBefore(is))
        return false;
    unsigned int v0 = 0, v1 = 0, v2 = 0;
    is >> v0 >> v1 >> v2;
    if (ser::failedBefore(is))
        return false;
    a.setVertices(v0, v1, v2);
    return true;
}

bool writeVertices(osgDB::OutputStream& os, const Anchor& a)
{
    os << a.getVertex(0) << a.getVertex(1) << a.getVertex(2) << std::endl;
    return true;
}

// Barycentric coordinates must be finite and not sum to zero (what the setters accept).
bool readBarycentric(osgDB::InputStream& is, const char* where, osg::Vec3d& b)
{
    if (ser::failedBefore(is) || !ser::readFinite(is, where, b))
        return false;
    if (!(std::fabs(b.x() + b.y() + b.z()) > 1e-12))
        return ser::fail(is, where, "barycentric coordinates sum to zero");
    return true;
}

bool checkPosition(const Anchor&)
{
    return true;
}

bool readPosition(osgDB::InputStream& is, Anchor& a)
{
    osg::Vec3d b;
    if (!readBarycentric(is, "Anchor::Position", b))
        return false;
    a.setPosition(b);
    return true;
}

bool writePosition(osgDB::OutputStream& os, const Anchor& a)
{
    ser::writeVec3d(os, a.getPosition());
    os << std::endl;
    return true;
}

bool checkTangentPoint(const Anchor&)
{
    return true;
}

bool readTangentPoint(osgDB::InputStream& is, Anchor& a)
{
    osg::Vec3d b;
    if (!readBarycentric(is, "Anchor::TangentPoint", b))
        return false;
    a.setTangentPoint(b);
    return true;
}

bool writeTangentPoint(osgDB::OutputStream& os, const Anchor& a)
{
    ser::writeVec3d(os, a.getTangentPoint());
    os << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_Anchor, new osgTrilinear::Anchor,
                               osgTrilinear::Anchor, "osg::Object osgTrilinear::Anchor")
{
    // Version 0 of the osgTrilinear domain.
    ADD_USER_SERIALIZER(Vertices);
    ADD_USER_SERIALIZER(Position);
    ADD_USER_SERIALIZER(TangentPoint);
}
