// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The anchor array of an attachment's driver (UpdateAttachment, and the Attachment node that
// holds one). Written inline, as plain numbers: a marker (binary: the unsigned int InlineAnchors;
// text: the word INLINE), columns and rows, then per anchor its three vertex indices and the
// weights of its position and of its tangent point (text: in braces). Files written before hold
// nested osgTrilinear::Anchor objects instead: columns and rows, then that many objects in braces,
// read by osgDB's readObject (whose class names, block sizes and osg::Object fields are
// OpenSceneGraph's to check). An older reader fails on an inline array (binary: its column count
// is past the cap; text: INLINE is no count).

#include "AnchorValues.h"
#include "SerializerUtil.h"

#include <osgTrilinear/math/Grid>

namespace osgTrilinear
{
namespace serializers
{

namespace
{

const unsigned int InlineAnchors = 0xffffffffu;
const char* const InlineWord = "INLINE";

bool checkAnchorCounts(osgDB::InputStream& is, const std::string& where, unsigned int columns,
                       unsigned int rows)
{
    const unsigned int cap = math::Grid::MaxResolutionPerAxis;
    if (columns == 0 || rows == 0 || columns > cap + 1 || rows > cap + 1)
        return fail(is, where,
                    std::to_string(columns) + " x " + std::to_string(rows) +
                        " anchors: each side must be in [1, " + std::to_string(cap + 1) + "]");
    return true;
}

// The marker, or the column count of the nested form (inline false).
bool readAnchorsHead(osgDB::InputStream& is, const std::string& where, bool& inlined,
                     unsigned int& columns)
{
    if (is.isBinary())
    {
        unsigned int word = 0;
        is >> word;
        inlined = word == InlineAnchors;
        columns = word;
        return !failedBefore(is);
    }
    std::string word;
    is >> word;
    if (failedBefore(is))
        return false;
    inlined = word == InlineWord;
    if (inlined)
        return true;
    if (!parseUnsigned(word, columns))
        return fail(is, where, "'" + word.substr(0, 40) + "' is neither INLINE nor a column count");
    return true;
}

bool readInlineAnchors(osgDB::InputStream& is, const std::string& where, unsigned int count,
                       std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    if (!is.isBinary())
        is >> is.BEGIN_BRACKET;
    // One anchor at a time: a count the file does not hold fails at its end, before the
    // allocation grows past what was read.
    for (unsigned int n = 0; n < count; ++n)
    {
        osg::ref_ptr<Anchor> a = new Anchor;
        if (!readAnchorValues(is, where + ": anchor " + std::to_string(n), *a))
            return false;
        anchors.push_back(a);
    }
    if (!is.isBinary())
        is >> is.END_BRACKET;
    return !failedBefore(is);
}

bool readNestedAnchors(osgDB::InputStream& is, const std::string& where, unsigned int count,
                       std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    BracketedList list(is);
    for (unsigned int n = 0; n < count; ++n)
    {
        osg::ref_ptr<Anchor> a = is.readObjectOfType<Anchor>();
        if (failedBefore(is))
            return false;
        if (!a)
            return fail(is, where, "anchor " + std::to_string(n) + " is missing");
        anchors.push_back(a);
    }
    return list.close();
}

} // namespace

bool readAnchorArray(osgDB::InputStream& is, const std::string& where, unsigned int& columns,
                     unsigned int& rows, std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    if (failedBefore(is))
        return false;
    bool inlined = false;
    if (!readAnchorsHead(is, where, inlined, columns))
        return false;
    if ((inlined && !readUnsigned(is, where, "a column count", columns)) ||
        !readUnsigned(is, where, "a row count", rows) ||
        !checkAnchorCounts(is, where, columns, rows))
        return false;
    return inlined ? readInlineAnchors(is, where, columns * rows, anchors)
                   : readNestedAnchors(is, where, columns * rows, anchors);
}

void writeAnchorArray(osgDB::OutputStream& os, unsigned int columns, unsigned int rows,
                      const std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    if (os.isBinary())
        os << InlineAnchors;
    else
        os << std::string(InlineWord);
    os << columns << rows;
    if (!os.isBinary())
        os << os.BEGIN_BRACKET;
    os << std::endl;
    for (const osg::ref_ptr<Anchor>& a : anchors)
        writeAnchorValues(os, *a);
    if (!os.isBinary())
        os << os.END_BRACKET << std::endl;
}

bool readFiniteDouble(osgDB::InputStream& is, const std::string& where, double& d)
{
    if (failedBefore(is) || !readDouble(is, where, d))
        return false;
    if (!std::isfinite(d))
        return fail(is, where, "a value is not finite");
    if (std::abs(d) > math::MaxCoordinate)
        return fail(is, where, "a value is beyond +-1e30 (math::MaxCoordinate)");
    return true;
}

} // namespace serializers
} // namespace osgTrilinear
