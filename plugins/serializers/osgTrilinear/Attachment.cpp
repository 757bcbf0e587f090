/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Attachment: the host geometry (an object of the same file: osgDB writes it once and refers to
// it by its unique ID), the anchor array and the grid's thickness, offset and width. The
// DeformationGrid properties come first (its wrapper); the grid is rebuilt from the anchors at the
// first update after reading.

#include <osgTrilinear/Attachment>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

namespace
{

using osgTrilinear::Anchor;
using osgTrilinear::Attachment;
namespace ser = osgTrilinear::serializers;

bool checkHost(const Attachment& node)
{
    return node.getHost() != nullptr;
}

bool readHost(osgDB::InputStream& is, Attachment& node)
{
    if (ser::failedBefore(is))
        return false;
    osg::ref_ptr<osg::Object> object = is.readObject();
    if (ser::failedBefore(is))
        return false;
    osg::Geometry* host = dynamic_cast<osg::Geometry*>(object.get());
    if (object && !host)
        return ser::fail(is, "Attachment::Host", "the host is not an osg::Geometry");
    node.setHost(host);
    return true;
}

bool writeHost(osgDB::OutputStream& os, const Attachment& node)
{
    os.writeObject(node.getHost());
    return true;
}

bool checkAnchors(const Attachment& node)
{
    return !node.getAnchors().empty();
}

// Columns and rows first, bounded by the grid's caps, then that many Anchor objects.
bool readAnchors(osgDB::InputStream& is, Attachment& node)
{
    if (ser::failedBefore(is))
        return false;
    const char* where = "Attachment::Anchors";
    unsigned int columns = 0, rows = 0;
    is >> columns >> rows;
    if (ser::failedBefore(is))
        return false;
    const unsigned int cap = osgTrilinear::math::Grid::MaxResolutionPerAxis;
    if (columns == 0 || rows == 0 || columns > cap + 1 || rows > cap + 1)
        return ser::fail(is, where,
                         std::to_string(columns) + " x " + std::to_string(rows) +
                             " anchors: each side must be in [1, " + std::to_string(cap + 1) + "]");
    is >> is.BEGIN_BRACKET;
    std::vector<osg::ref_ptr<Anchor>> anchors;
    for (unsigned int n = 0; n < columns * rows; ++n)
    {
        osg::ref_ptr<Anchor> a = is.readObjectOfType<Anchor>();
        if (ser::failedBefore(is))
            return false;
        if (!a)
            return ser::fail(is, where, "anchor " + std::to_string(n) + " is missing");
        anchors.push_back(a);
    }
    is >> is.END_BRACKET;
    if (ser::failedBefore(is))
        return false;
    node.setAnchors(columns, rows, anchors);
    return true;
}

bool writeAnchors(osgDB::OutputStream& os, const Attachment& node)
{
    os << node.getNumColumns() << node.getNumRows();
    os << os.BEGIN_BRACKET << std::endl;
    for (const osg::ref_ptr<Anchor>& a : node.getAnchors())
        os.writeObject(a.get());
    os << os.END_BRACKET << std::endl;
    return true;
}

bool readFiniteDouble(osgDB::InputStream& is, const char* where, double& d)
{
    if (ser::failedBefore(is) || !ser::readDouble(is, where, d))
        return false;
    if (!std::isfinite(d))
        return ser::fail(is, where, "a value is not finite");
    if (std::abs(d) > osgTrilinear::math::MaxCoordinate)
        return ser::fail(is, where, "a value is beyond +-1e30 (math::MaxCoordinate)");
    return true;
}

bool checkThickness(const Attachment& node)
{
    return node.getThickness() != 1.0;
}

bool readThickness(osgDB::InputStream& is, Attachment& node)
{
    double d = 0.0;
    if (!readFiniteDouble(is, "Attachment::Thickness", d))
        return false;
    if (d == 0.0)
        return ser::fail(is, "Attachment::Thickness", "zero thickness");
    node.setThickness(d);
    return true;
}

bool writeThickness(osgDB::OutputStream& os, const Attachment& node)
{
    ser::writeDouble(os, node.getThickness());
    os << std::endl;
    return true;
}

bool checkOffset(const Attachment& node)
{
    return node.getOffset() != 0.0;
}

bool readOffset(osgDB::InputStream& is, Attachment& node)
{
    double d = 0.0;
    if (!readFiniteDouble(is, "Attachment::Offset", d))
        return false;
    node.setOffset(d);
    return true;
}

bool writeOffset(osgDB::OutputStream& os, const Attachment& node)
{
    ser::writeDouble(os, node.getOffset());
    os << std::endl;
    return true;
}

bool checkWidth(const Attachment& node)
{
    return node.getWidth() != 1.0;
}

bool readWidth(osgDB::InputStream& is, Attachment& node)
{
    double d = 0.0;
    if (!readFiniteDouble(is, "Attachment::Width", d))
        return false;
    if (!(d > 0.0))
        return ser::fail(is, "Attachment::Width", "the width must be positive");
    node.setWidth(d);
    return true;
}

bool writeWidth(osgDB::OutputStream& os, const Attachment& node)
{
    ser::writeDouble(os, node.getWidth());
    os << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_Attachment, new osgTrilinear::Attachment,
                               osgTrilinear::Attachment,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode osgTrilinear::DeformationGrid "
                               "osgTrilinear::Attachment")
{
    // Version 0 of the osgTrilinear domain.
    ADD_USER_SERIALIZER(Host);
    ADD_USER_SERIALIZER(Anchors);
    ADD_USER_SERIALIZER(Thickness);
    ADD_USER_SERIALIZER(Offset);
    ADD_USER_SERIALIZER(Width);
    ADD_BOOL_SERIALIZER(FollowHostTransforms, true);
}
