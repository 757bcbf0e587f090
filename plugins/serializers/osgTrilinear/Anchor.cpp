// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Anchor: the triangle's three host vertex indices and the barycentric coordinates of the
// position and of the tangent point. (An Attachment writes its anchors as plain numbers, with
// the same readers; this wrapper reads the nested Anchor objects of older attachment files and
// anchors written on their own.)

#include <osgTrilinear/attachment/Anchor>

#include "AnchorValues.h"
#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

namespace osgTrilinear
{
namespace serializers
{

bool readIndex(osgDB::InputStream& is, const std::string& where, unsigned int& index)
{
    return readUnsigned(is, where, "a vertex index", index);
}

bool readBarycentric(osgDB::InputStream& is, const std::string& where, osg::Vec3d& b)
{
    if (failedBefore(is) || !readFinite(is, where, b))
        return false;
    if (!Anchor::isValidBarycentric(b))
        return fail(is, where,
                    "barycentric coordinates sum to zero (relative to the largest weight)");
    return true;
}

bool readAnchorValues(osgDB::InputStream& is, const std::string& where, Anchor& anchor)
{
    unsigned int v[3] = {0, 0, 0};
    osg::Vec3d position, tangentPoint;
    if (!readIndex(is, where, v[0]) || !readIndex(is, where, v[1]) || !readIndex(is, where, v[2]) ||
        !readBarycentric(is, where + " (position)", position) ||
        !readBarycentric(is, where + " (tangent point)", tangentPoint))
        return false;
    anchor.setVertices(v[0], v[1], v[2]);
    anchor.setPosition(position);
    anchor.setTangentPoint(tangentPoint);
    return true;
}

void writeAnchorValues(osgDB::OutputStream& os, const Anchor& anchor)
{
    os << anchor.getVertex(0) << anchor.getVertex(1) << anchor.getVertex(2);
    writeVec3d(os, anchor.getPosition());
    writeVec3d(os, anchor.getTangentPoint());
    os << std::endl;
}

} // namespace serializers
} // namespace osgTrilinear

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
    unsigned int v[3] = {0, 0, 0};
    for (unsigned int& i : v)
        if (!ser::readIndex(is, "Anchor::Vertices", i))
            return false;
    a.setVertices(v[0], v[1], v[2]);
    return true;
}

bool writeVertices(osgDB::OutputStream& os, const Anchor& a)
{
    os << a.getVertex(0) << a.getVertex(1) << a.getVertex(2) << std::endl;
    return true;
}

bool checkPosition(const Anchor&)
{
    return true;
}

bool readPosition(osgDB::InputStream& is, Anchor& a)
{
    osg::Vec3d b;
    if (!ser::readBarycentric(is, "Anchor::Position", b))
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
    if (!ser::readBarycentric(is, "Anchor::TangentPoint", b))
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
