// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The serializers' name reader (readBoundedString, plugins/serializers/osgTrilinear/) under a text
// iterator of a class it does not know by name, as another OpenSceneGraph version's ASCII
// iterator could be: it reads the name from the iterator's istream, bounded, and never hands it
// to the iterator's own wrapped-string reader (osgDB's ASCII one loops for ever at a file end
// inside the quotes). BadFileRead.FailsWithAMessage/pose_name_unterminated_osgt reads the same
// truncation through osgDB's real ASCII iterator.

#include "PluginTestUtil.h"
#include "SerializerUtil.h"

#include <osgDB/InputStream>
#include <osgDB/StreamOperator>

namespace
{

namespace ser = osgTrilinear::serializers;

// A text iterator over an istream, of a class unknown to the reader. Every read of its own is
// counted and fails: the name reader must read the istream only.
class UnknownTextIterator : public osgDB::InputIterator
{
public:
    explicit UnknownTextIterator(std::istream* in) { _in = in; }

    int ownReads = 0;

    bool isBinary() const override { return false; }
    void readBool(bool&) override { own(); }
    void readChar(char&) override { own(); }
    void readSChar(signed char&) override { own(); }
    void readUChar(unsigned char&) override { own(); }
    void readShort(short&) override { own(); }
    void readUShort(unsigned short&) override { own(); }
    void readInt(int&) override { own(); }
    void readUInt(unsigned int&) override { own(); }
    void readLong(long&) override { own(); }
    void readULong(unsigned long&) override { own(); }
    void readFloat(float&) override { own(); }
    void readDouble(double&) override { own(); }
    void readString(std::string&) override { own(); }
    void readStream(std::istream& (*)(std::istream&)) override { own(); }
    void readBase(std::ios_base& (*)(std::ios_base&)) override { own(); }
    void readGLenum(osgDB::ObjectGLenum&) override { own(); }
    void readProperty(osgDB::ObjectProperty&) override { own(); }
    void readMark(osgDB::ObjectMark&) override { own(); }
    void readCharArray(char*, unsigned int) override { own(); }
    void readWrappedString(std::string&) override { own(); }

private:
    void own()
    {
        ++ownReads;
        throwException("the iterator's own reader was called");
    }
};

struct NameRead
{
    bool ok = false;
    std::string name;
    std::string error; // the stream's exception, if any
    int ownReads = 0;
    std::string rest; // what the istream holds after the name
};

NameRead readName(const std::string& text, unsigned int maxLength, bool withStream = true)
{
    std::istringstream in(text);
    osg::ref_ptr<UnknownTextIterator> iterator =
        new UnknownTextIterator(withStream ? &in : nullptr);
    osgDB::InputStream is(nullptr);
    is.setInputIterator(iterator.get());
    iterator->setInputStream(&is);
    NameRead r;
    plugintest::NotifyCapture notes;
    r.ok = ser::readBoundedString(is, "Test", r.name, maxLength);
    if (is.getException())
        r.error = is.getException()->getError();
    r.ownReads = iterator->ownReads;
    std::getline(in, r.rest, '\0');
    return r;
}

} // namespace

TEST(NameReaderUnknownIterator, ReadsAQuotedNameFromTheStream)
{
    const NameRead r = readName("  \"be\\\"nd x\" 3 {", 64);
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.name, "be\"nd x");
    EXPECT_EQ(r.rest, " 3 {");
    EXPECT_EQ(r.ownReads, 0);
}

TEST(NameReaderUnknownIterator, ReadsAnUnquotedWord)
{
    const NameRead r = readName("\n bend 3", 64);
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.name, "bend");
    EXPECT_EQ(r.rest, "3");
    EXPECT_EQ(r.ownReads, 0);
}

// The file ends inside the quotes: osgDB's ASCII reader would append its last character for ever.
TEST(NameReaderUnknownIterator, FailsAtAFileEndInsideTheQuotes)
{
    const NameRead r = readName("  \"ben", 64);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error, "osgTrilinear::Test: the file ends inside a name");
    EXPECT_EQ(r.ownReads, 0);
}

TEST(NameReaderUnknownIterator, FailsPastTheLengthBound)
{
    const NameRead r = readName("\"abcdefgh\"", 4);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error, "osgTrilinear::Test: a name of more than 4 bytes");
    EXPECT_EQ(r.ownReads, 0);
}

TEST(NameReaderUnknownIterator, FailsWithoutAStream)
{
    const NameRead r = readName("\"bend\"", 64, false);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error, "osgTrilinear::Test: no text stream to read a name from");
    EXPECT_EQ(r.ownReads, 0);
}
