/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Attachment: the host geometry (an object of the same file: osgDB writes it once and refers to
// it by its unique ID), the anchor array and the grid's thickness, offset and width. The
// DeformationGrid properties come first (its wrapper); the grid is rebuilt from the anchors at the
// first update after reading.

#include <osgTrilinear/Attachment>

#include "AnchorValues.h"
#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

#include <string>
#include <vector>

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

// The anchor array. Written inline, as plain numbers: a marker (binary: the unsigned int
// InlineAnchors; text: the word INLINE), columns and rows, then per anchor its three vertex
// indices and the weights of its position and of its tangent point (text: in braces). Files
// written before hold nested osgTrilinear::Anchor objects instead: columns and rows, then that
// many objects in braces, read by osgDB's readObject (whose class names, block sizes and
// osg::Object fields are OpenSceneGraph's to check). An older reader fails on an inline array
// (binary: its column count is past the cap; text: INLINE is no count).
const unsigned int InlineAnchors = 0xffffffffu;
const char* const InlineWord = "INLINE";

bool checkAnchorCounts(osgDB::InputStream& is, unsigned int columns, unsigned int rows)
{
    const unsigned int cap = osgTrilinear::math::Grid::MaxResolutionPerAxis;
    if (columns == 0 || rows == 0 || columns > cap + 1 || rows > cap + 1)
        return ser::fail(is, "Attachment::Anchors",
                         std::to_string(columns) + " x " + std::to_string(rows) +
                             " anchors: each side must be in [1, " + std::to_string(cap + 1) + "]");
    return true;
}

// The marker, or the column count of the nested form (inline false).
bool readAnchorsHead(osgDB::InputStream& is, bool& inlined, unsigned int& columns)
{
    if (is.isBinary())
    {
        unsigned int word = 0;
        is >> word;
        inlined = word == InlineAnchors;
        columns = word;
        return !ser::failedBefore(is);
    }
    std::string word;
    is >> word;
    if (ser::failedBefore(is))
        return false;
    inlined = word == InlineWord;
    if (inlined)
        return true;
    if (!ser::parseUnsigned(word, columns))
        return ser::fail(is, "Attachment::Anchors",
                         "'" + word.substr(0, 40) + "' is neither INLINE nor a column count");
    return true;
}

bool readInlineAnchors(osgDB::InputStream& is, unsigned int count,
                       std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    if (!is.isBinary())
        is >> is.BEGIN_BRACKET;
    // One anchor at a time: a count the file does not hold fails at its end, before the
    // allocation grows past what was read.
    for (unsigned int n = 0; n < count; ++n)
    {
        osg::ref_ptr<Anchor> a = new Anchor;
        if (!ser::readAnchorValues(is, "Attachment::Anchors: anchor " + std::to_string(n), *a))
            return false;
        anchors.push_back(a);
    }
    if (!is.isBinary())
        is >> is.END_BRACKET;
    return !ser::failedBefore(is);
}

bool readNestedAnchors(osgDB::InputStream& is, unsigned int count,
                       std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    ser::BracketedList list(is);
    for (unsigned int n = 0; n < count; ++n)
    {
        osg::ref_ptr<Anchor> a = is.readObjectOfType<Anchor>();
        if (ser::failedBefore(is))
            return false;
        if (!a)
            return ser::fail(is, "Attachment::Anchors",
                             "anchor " + std::to_string(n) + " is missing");
        anchors.push_back(a);
    }
    return list.close();
}

bool readAnchors(osgDB::InputStream& is, Attachment& node)
{
    if (ser::failedBefore(is))
        return false;
    bool inlined = false;
    unsigned int columns = 0, rows = 0;
    if (!readAnchorsHead(is, inlined, columns))
        return false;
    const char* where = "Attachment::Anchors";
    if ((inlined && !ser::readUnsigned(is, where, "a column count", columns)) ||
        !ser::readUnsigned(is, where, "a row count", rows) || !checkAnchorCounts(is, columns, rows))
        return false;
    std::vector<osg::ref_ptr<Anchor>> anchors;
    const bool read = inlined ? readInlineAnchors(is, columns * rows, anchors)
                              : readNestedAnchors(is, columns * rows, anchors);
    if (!read)
        return false;
    node.setAnchors(columns, rows, anchors);
    return true;
}

bool writeAnchors(osgDB::OutputStream& os, const Attachment& node)
{
    if (os.isBinary())
        os << InlineAnchors;
    else
        os << std::string(InlineWord);
    os << node.getNumColumns() << node.getNumRows();
    if (!os.isBinary())
        os << os.BEGIN_BRACKET;
    os << std::endl;
    for (const osg::ref_ptr<Anchor>& a : node.getAnchors())
        ser::writeAnchorValues(os, *a);
    if (!os.isBinary())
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
                               "osgTrilinear::Attachment osgTrilinear::DeformationNodeSettings")
{
    // Version 0 of the osgTrilinear domain.
    ADD_USER_SERIALIZER(Host);
    ADD_USER_SERIALIZER(Anchors);
    ADD_USER_SERIALIZER(Thickness);
    ADD_USER_SERIALIZER(Offset);
    ADD_USER_SERIALIZER(Width);
    ADD_BOOL_SERIALIZER(FollowHostTransforms, true);
}
