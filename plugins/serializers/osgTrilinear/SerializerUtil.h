// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Shared reading and writing helpers of the osgTrilinear serializers (internal).
//
// Every reader here validates before it allocates or changes the node, and fails the whole read
// on bad data: it warns through osg::notify and raises the stream's exception, so that the
// osgDB reader returns an error instead of a half-read scene. A property that follows a failed
// one is not read at all (the first message is the one reported).
#pragma once

#include <osgTrilinear/math/Types>

#include <osg/BoundingBox>
#include <osg/Notify>
#include <osg/Vec3d>
#include <osg/Version>
#include <osgDB/InputStream>
#include <osgDB/OutputStream>
#include <osgDB/Serializer>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <locale>
#include <sstream>
#include <string>
#include <typeinfo>

namespace osgTrilinear
{
namespace serializers
{

/** The version domain of the osgTrilinear wrappers (REGISTER_CUSTOM_OBJECT_WRAPPER). Files that
 *  carry no "#CustomDomain osgTrilinear N" header are version 0: the properties every wrapper
 *  registers but the AddedUserSerializer ones of a later version. Version 1 adds the
 *  composition settings of DeformationNode (OSGTRILINEAR_SERIALIZER_VERSION). */
constexpr const char* Domain = "osgTrilinear";

/** Warns and fails the read: returns false for the serializer to return. */
inline bool fail(osgDB::InputStream& is, const std::string& where, const std::string& message)
{
    const std::string text = "osgTrilinear::" + where + ": " + message;
    OSG_WARN << text << std::endl;
    is.throwException(text);
    return false;
}

/** True when an earlier read (ours or osgDB's) already failed: read nothing more. */
inline bool failedBefore(const osgDB::InputStream& is)
{
    return is.getException() != nullptr;
}

/** A bracketed list being read. osgDB's binary reader keeps a stack of the open blocks and their
 *  sizes, and when an object is done it seeks to the end of the innermost one: a list left open
 *  by a failed read would end the enclosing object at the list's end, and osgDB would read its
 *  next object (a sibling's class name, whose size it trusts: gigabytes) from inside the list.
 *  The destructor closes a list that close() did not (binary; text keeps no sizes). */
class BracketedList
{
public:
    explicit BracketedList(osgDB::InputStream& is) : _is(is) { _is >> _is.BEGIN_BRACKET; }
    ~BracketedList()
    {
        if (_open && _is.isBinary())
            _is >> _is.END_BRACKET;
    }
    BracketedList(const BracketedList&) = delete;
    BracketedList& operator=(const BracketedList&) = delete;

    /** Reads the end of the list; false when this or an earlier read failed. */
    bool close()
    {
        _open = false;
        _is >> _is.END_BRACKET;
        return !failedBefore(_is);
    }

private:
    osgDB::InputStream& _is;
    bool _open = true;
};

/** A double in 17 significant digits (every value reads back bit for bit). */
inline std::string formatDouble(double d)
{
    char text[32];
    std::snprintf(text, sizeof(text), "%.17g", d);
    return text;
}

/** Writes a double. ASCII and XML get 17 significant digits (the stream's default precision
 *  of 6 would lose data); binary gets the 8 bytes. */
inline void writeDouble(osgDB::OutputStream& os, double d)
{
    if (os.isBinary())
    {
        os << d;
        return;
    }
    os << formatDouble(d);
}

inline void writeVec3d(osgDB::OutputStream& os, const osg::Vec3d& v)
{
    writeDouble(os, v.x());
    writeDouble(os, v.y());
    writeDouble(os, v.z());
}

/** Reads a double. Text is parsed here, correctly rounded and locale-independent (osgDB's own
 *  ASCII parser is off by an ulp now and then, which a round trip must not be). */
inline bool readDouble(osgDB::InputStream& is, const std::string& where, double& d)
{
    if (is.isBinary())
    {
        is >> d;
        return !failedBefore(is);
    }
    std::string token;
    is >> token;
    if (failedBefore(is))
        return false;
    std::istringstream in(token);
    in.imbue(std::locale::classic());
    in >> d;
    if (!in.fail() && in.peek() == std::char_traits<char>::eof())
        return true;
    std::string lower = token;
    for (char& c : lower)
        c = char(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
        return fail(is, where, "a value is not finite (NaN or infinity): '" + token + "'");
    return fail(is, where, "'" + token.substr(0, 40) + "' is not a number");
}

/** A word of text as an unsigned int: decimal digits only, at most 10 of them, within range
 *  (where the stream's own parsing would read a bad word as 0 or wrap a negative one). */
inline bool parseUnsigned(const std::string& word, unsigned int& value)
{
    if (word.empty() || word.size() > 10)
        return false;
    unsigned long long v = 0;
    for (char c : word)
    {
        if (c < '0' || c > '9')
            return false;
        v = v * 10 + static_cast<unsigned long long>(c - '0');
    }
    if (v > 0xffffffffull)
        return false;
    value = static_cast<unsigned int>(v);
    return true;
}

/** Reads an unsigned int: binary, the 4 bytes; text, a word that parseUnsigned() takes (else
 *  the read fails: "'word' is not <what>"). */
inline bool readUnsigned(osgDB::InputStream& is, const std::string& where, const char* what,
                         unsigned int& value)
{
    if (failedBefore(is))
        return false;
    if (is.isBinary())
    {
        is >> value;
        return !failedBefore(is);
    }
    std::string word;
    is >> word;
    if (failedBefore(is))
        return false;
    if (!parseUnsigned(word, value))
        return fail(is, where, "'" + word.substr(0, 40) + "' is not " + what);
    return true;
}

/** Reads a point; false (stream exception raised) on a read error or a non-finite value. */
inline bool readFinite(osgDB::InputStream& is, const std::string& where, osg::Vec3d& v)
{
    double x = 0.0, y = 0.0, z = 0.0;
    if (!readDouble(is, where, x) || !readDouble(is, where, y) || !readDouble(is, where, z))
        return false;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        return fail(is, where, "a value is not finite (NaN or infinity)");
    if (!math::isInRange(math::Vec3(x, y, z)))
        return fail(is, where, "a value is beyond +-1e30 (math::MaxCoordinate)");
    v.set(x, y, z);
    return true;
}

inline void writeDomain(osgDB::OutputStream& os, const osg::BoundingBoxd& b)
{
    writeVec3d(os, b._min);
    writeVec3d(os, b._max);
    os << std::endl;
}

/** Reads a domain box and checks it (finite, positive extent on every axis). */
inline bool readDomain(osgDB::InputStream& is, const std::string& where, osg::BoundingBoxd& b)
{
    osg::Vec3d lo, hi;
    if (!readFinite(is, where, lo) || !readFinite(is, where, hi))
        return false;
    const math::Status s =
        math::Box(math::Vec3(lo.x(), lo.y(), lo.z()), math::Vec3(hi.x(), hi.y(), hi.z()))
            .checkDomain();
    if (!s)
        return fail(is, where, s.message());
    b = osg::BoundingBoxd(lo, hi);
    return true;
}

// The text reading below leans on internals of osgDB's osg plugin, checked against OpenSceneGraph
// 3.6.5: the type name of its XML input iterator, which parses the whole stream when it is made
// and reads a wrapped string from that parsed text (bounded), and its ASCII iterator, which reads
// the stream itself (its wrapped-string reader loops for ever at a file end inside the quotes).
static_assert(OPENSCENEGRAPH_MAJOR_VERSION == 3 && OPENSCENEGRAPH_MINOR_VERSION == 6,
              "osgTrilinear's serializers were checked against OpenSceneGraph 3.6: re-check "
              "InputIteratorAccess and readBoundedString (plugins/serializers/osgTrilinear/"
              "SerializerUtil.h) against this version's src/osgPlugins/osg/AsciiStreamOperator.h "
              "and XmlStreamOperator.h (the iterators' class names, which of them reads the "
              "istream itself), then widen this check");

/** The iterator under a text (.osgt, .osgx) InputStream. osgDB keeps it protected and its classes
 *  in the osg plugin: a member pointer formed in a derived class reaches it without casting the
 *  stream, and the XML iterator is known by its type name. Only that one, found by name, reads a
 *  name itself; any other text iterator is read from its istream here, so that a class renamed in
 *  another OpenSceneGraph version costs a failed read (an XML iterator's istream is at its end),
 *  never a fall back to osgDB's ASCII reader and its endless loop. */
struct InputIteratorAccess : osgDB::InputStream
{
    static osgDB::InputIterator* iteratorOf(osgDB::InputStream& is)
    {
        osg::ref_ptr<osgDB::InputIterator> osgDB::InputStream::*member = &InputIteratorAccess::_in;
        return (is.*member).get();
    }

    static bool isXml(const osgDB::InputIterator& in)
    {
        return std::string(typeid(in).name()).find("XmlInputIterator") != std::string::npos;
    }
};

/** Reads a wrapped (quoted) string of at most maxLength bytes. osgDB's readWrappedString trusts
 *  what it reads: binary, it sizes the string by the size word in the file before reading it
 *  (one mutated byte: gigabytes); text, a file that ends inside the quotes loops for ever,
 *  appending the last character (its read at the end of the file is never checked). Here the
 *  binary size is bounded first, and text is read from the stream a character at a time, in
 *  osgDB's format (backslash escapes; an unquoted word ends at a space or a line end). */
inline bool readBoundedString(osgDB::InputStream& is, const std::string& where, std::string& s,
                              unsigned int maxLength)
{
    const std::string tooLong = "a name of more than " + std::to_string(maxLength) + " bytes";
    s.clear();
    if (is.isBinary())
    {
        int size = 0;
        is >> size;
        if (failedBefore(is))
            return false;
        if (size < 0 || unsigned(size) > maxLength)
            return fail(is, where,
                        "a name of " + std::to_string(size) + " bytes (at most " +
                            std::to_string(maxLength) + ")");
        // A character at a time: each read checks the stream (readCharArray does not).
        s.assign(std::size_t(size), '\0');
        for (char& c : s)
        {
            is >> c;
            if (failedBefore(is))
                return false;
        }
        return true;
    }
    osgDB::InputIterator* iterator = InputIteratorAccess::iteratorOf(is);
    if (iterator && InputIteratorAccess::isXml(*iterator))
    {
        is.readWrappedString(s); // from its parsed text, which bounds it
        if (failedBefore(is))
            return false;
        return s.size() <= maxLength || fail(is, where, tooLong);
    }
    std::istream* in = iterator ? iterator->getStream() : nullptr;
    if (!in)
        return fail(is, where, "no text stream to read a name from");
    char c = 0;
    do
        if (!in->get(c))
            return fail(is, where, "the file ends before a name");
    while (c == ' ' || c == '\n' || c == '\r' || c == '\t');
    if (c != '"')
    {
        while (c != ' ' && c != '\n' && c != '\r')
        {
            if (s.size() >= maxLength)
                return fail(is, where, tooLong);
            s += c;
            if (!in->get(c))
                return true; // the word ends the file
        }
        return true;
    }
    for (;;)
    {
        if (!in->get(c))
            return fail(is, where, "the file ends inside a name");
        if (c == '"')
            return true;
        if (c == '\\' && !in->get(c))
            return fail(is, where, "the file ends inside a name");
        if (s.size() >= maxLength)
            return fail(is, where, tooLong);
        s += c;
    }
}

/** Consumes the word `keyword` where it comes next in a text stream and says whether it did: a
 *  list item that a later version introduces by a property name (binary streams hold no such
 *  names; a text file written before reads on as it is). The .osgx reader has it from its
 *  parsed elements; the .osgt one from its istream, never more than the word itself and the
 *  space before it (a bad file's unterminated name stays for the name reader to report). */
inline bool matchTextKeyword(osgDB::InputStream& is, const std::string& keyword)
{
    if (is.isBinary() || failedBefore(is))
        return false;
    osgDB::InputIterator* iterator = InputIteratorAccess::iteratorOf(is);
    if (iterator && InputIteratorAccess::isXml(*iterator))
        return is.matchString(keyword);
    std::istream* in = iterator ? iterator->getStream() : nullptr;
    if (!in)
        return false;
    auto space = [](int c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
    while (space(in->peek()))
        in->get();
    // At the end of the file (the reader reports it) or where no position can be taken, nothing
    // is read: a seek to no position would leave the stream failed but not at its end, and
    // osgDB's skip to the end bracket after a failed read loops until the end is seen.
    if (in->peek() == std::char_traits<char>::eof())
        return false;
    const std::streampos start = in->tellg();
    if (start == std::streampos(-1))
        return false;
    for (char k : keyword)
    {
        if (in->peek() != static_cast<unsigned char>(k))
        {
            in->clear();
            in->seekg(start);
            return false;
        }
        in->get();
    }
    if (space(in->peek()))
        return true;
    in->clear();
    in->seekg(start);
    return false;
}

/**
 * A property added after version 0 to a wrapper whose existing binary layout must hold: binary
 * streams carry it (presence flag and value, as osgDB's UserSerializer) only from version `since`
 * of the osgTrilinear domain on, which the file names in its header ("#CustomDomain"); text
 * streams (.osgt, .osgx) always, by name, so that a text file without it reads the default.
 * Not UPDATE_TO_VERSION_SCOPED, which gates text by the version too: OpenSceneGraph 3.6.5
 * cannot read a custom domain back from an .osgx file (its XML reader takes the header's
 * "CustomDomain" for an object and fails the read), so a versioned property could never be
 * written there.
 */
template <typename C> class AddedUserSerializer : public osgDB::UserSerializer<C>
{
public:
    AddedUserSerializer(const char* name, typename osgDB::UserSerializer<C>::Checker check,
                        typename osgDB::UserSerializer<C>::Reader read,
                        typename osgDB::UserSerializer<C>::Writer write, int since)
        : osgDB::UserSerializer<C>(name, check, read, write), _since(since)
    {
    }

    bool read(osgDB::InputStream& is, osg::Object& object) override
    {
        if (is.isBinary() && is.getFileVersion(Domain) < _since)
            return true;
        return osgDB::UserSerializer<C>::read(is, object);
    }

    bool write(osgDB::OutputStream& os, const osg::Object& object) override
    {
        if (os.isBinary() && os.getFileVersion(Domain) < _since)
            return true;
        return osgDB::UserSerializer<C>::write(os, object);
    }

private:
    int _since;
};

inline bool isUnitCube(const osg::BoundingBoxd& b)
{
    return b._min == osg::Vec3d(0.0, 0.0, 0.0) && b._max == osg::Vec3d(1.0, 1.0, 1.0);
}

} // namespace serializers
} // namespace osgTrilinear
