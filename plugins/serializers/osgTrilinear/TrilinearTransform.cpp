// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// TrilinearTransform: the domain box and the eight corners.

#include <osgTrilinear/TrilinearTransform>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

namespace
{

using osgTrilinear::TrilinearTransform;
namespace ser = osgTrilinear::serializers;

bool checkDomain(const TrilinearTransform& node)
{
    return !ser::isUnitCube(node.getDomain());
}

bool readDomain(osgDB::InputStream& is, TrilinearTransform& node)
{
    if (ser::failedBefore(is))
        return false;
    osg::BoundingBoxd domain;
    if (!ser::readDomain(is, "TrilinearTransform::Domain", domain))
        return false;
    // (keeps the corners, which follow; the node says why it refuses)
    if (!node.setDomain(domain))
        return ser::fail(is, "TrilinearTransform::Domain", "the node refused the domain");
    return true;
}

bool writeDomain(osgDB::OutputStream& os, const TrilinearTransform& node)
{
    ser::writeDomain(os, node.getDomain());
    return true;
}

// Always written: the corners of the identity depend on the domain.
bool checkCorners(const TrilinearTransform&)
{
    return true;
}

bool readCorners(osgDB::InputStream& is, TrilinearTransform& node)
{
    if (ser::failedBefore(is))
        return false;
    const char* where = "TrilinearTransform::Corners";
    const unsigned int count = is.readSize();
    if (ser::failedBefore(is))
        return false;
    if (count != 8)
        return ser::fail(is, where, std::to_string(count) + " corners in the file, a cuboid has 8");
    ser::BracketedList list(is);
    osg::Vec3d corners[8];
    for (osg::Vec3d& c : corners)
        if (!ser::readFinite(is, where, c))
            return false;
    if (!list.close())
        return false;
    if (!node.setCorners(corners))
        return ser::fail(is, where, "the node refused the corners");
    return true;
}

bool writeCorners(osgDB::OutputStream& os, const TrilinearTransform& node)
{
    os.writeSize(8);
    os << os.BEGIN_BRACKET << std::endl;
    for (unsigned int i = 0; i < 8; ++i)
    {
        ser::writeVec3d(os, node.getCorner(i));
        os << std::endl;
    }
    os << os.END_BRACKET << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_TrilinearTransform,
                               new osgTrilinear::TrilinearTransform,
                               osgTrilinear::TrilinearTransform,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode osgTrilinear::TrilinearTransform "
                               "osgTrilinear::DeformationNodeSettings")
{
    // Version 0 of the osgTrilinear domain (see DeformationNode.cpp).
    ADD_USER_SERIALIZER(Domain);
    ADD_USER_SERIALIZER(Corners);
}
