/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The common base of the deformation nodes: the evaluation mode and the normal method. Not
// instantiable from a file (no prototype); TrilinearTransform and DeformationGrid list it as an
// associate.
//
// Both live in the one property EvaluationMode, so that the version-0 binary layout holds (osgDB
// writes a custom domain's version only when asked to, and a new binary property would shift
// every later one): binary, one integer, mode | (normal method << 8) (version-0 files hold the
// mode alone, normal method 0 = INHERIT_NORMAL_METHOD); ASCII/XML, one word: the mode's name,
// followed by ':' and the normal method's name when that is not INHERIT_NORMAL_METHOD
// (e.g. "PRECISE:TANGENT_SPACE").
//
// Version 1 of the osgTrilinear domain adds the composition settings as two properties of their
// own, the last of a node (below): in binary files only when the file names version 1 in its header
// (a version-0 binary file keeps its layout and reads the defaults), in text files by name (a
// file without them reads the defaults). osgDB writes a custom domain's version only when the
// CustomDomains option asks for it; the nodekit's write callback asks for it in binary writes
// (src/nodes/SaveCheck.cpp).

#include <osgTrilinear/DeformationNode>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

namespace
{

using osgTrilinear::DeformationNode;
namespace ser = osgTrilinear::serializers;

bool checkEvaluationMode(const DeformationNode& node)
{
    return node.getEvaluationMode() != DeformationNode::PRECISE ||
           node.getNormalMethod() != DeformationNode::INHERIT_NORMAL_METHOD;
}

const char* const NormalMethodNames[4] = {"INHERIT_NORMAL_METHOD", "DIRECT", "TANGENT_SPACE",
                                          "NO_NORMAL_DEFORMATION"};

// ASCII/XML: the mode's name (an integer is accepted too); binary: the integer.
bool readEvaluationMode(osgDB::InputStream& is, DeformationNode& node)
{
    if (ser::failedBefore(is))
        return false;
    int value = -1;
    int normal = DeformationNode::INHERIT_NORMAL_METHOD;
    if (is.isBinary())
    {
        is >> value;
        normal = (value >> 8) & 0xff;
        value = value < 0 ? value : (value & ~0xff00);
    }
    else
    {
        std::string word;
        is >> word;
        const std::size_t colon = word.find(':');
        const std::string name = word.substr(0, colon);
        if (name == "PRECISE")
            value = DeformationNode::PRECISE;
        else if (name == "HARDWARE")
            value = DeformationNode::HARDWARE;
        else if (name == "0" || name == "1")
            value = name[0] - '0';
        else if (!ser::failedBefore(is))
            return ser::fail(is, "DeformationNode::EvaluationMode",
                             "unknown mode '" + name + "' (expected PRECISE or HARDWARE)");
        if (colon != std::string::npos)
        {
            const std::string method = word.substr(colon + 1);
            normal = -1;
            for (int m = 0; m < 4; ++m)
                if (method == NormalMethodNames[m])
                    normal = m;
            if (normal < 0)
                return ser::fail(is, "DeformationNode::EvaluationMode",
                                 "unknown normal method '" + method +
                                     "' (expected DIRECT, TANGENT_SPACE or NO_NORMAL_DEFORMATION)");
        }
    }
    if (ser::failedBefore(is))
        return false;
    if (value != DeformationNode::PRECISE && value != DeformationNode::HARDWARE)
        return ser::fail(is, "DeformationNode::EvaluationMode",
                         "unknown mode " + std::to_string(value) + " (expected 0 or 1)");
    if (normal < DeformationNode::INHERIT_NORMAL_METHOD ||
        normal > DeformationNode::NO_NORMAL_DEFORMATION)
        return ser::fail(is, "DeformationNode::EvaluationMode",
                         "unknown normal method " + std::to_string(normal) + " (expected 0 to 3)");
    node.setEvaluationMode(DeformationNode::EvaluationMode(value));
    node.setNormalMethod(DeformationNode::NormalMethod(normal));
    return true;
}

bool writeEvaluationMode(osgDB::OutputStream& os, const DeformationNode& node)
{
    const int normal = int(node.getNormalMethod());
    if (os.isBinary())
        os << (int(node.getEvaluationMode()) | (normal << 8));
    else
    {
        std::string word =
            node.getEvaluationMode() == DeformationNode::HARDWARE ? "HARDWARE" : "PRECISE";
        if (normal != DeformationNode::INHERIT_NORMAL_METHOD)
            word += std::string(":") + NormalMethodNames[normal];
        os << word;
    }
    os << std::endl;
    return true;
}

// The composition settings, refused where the setters refuse them (which would only warn and
// keep the default): here a bad value fails the read.
bool checkCompositionTolerance(const DeformationNode& node)
{
    return node.getCompositionTolerance() != DeformationNode::DefaultCompositionTolerance;
}

bool readCompositionTolerance(osgDB::InputStream& is, DeformationNode& node)
{
    const char* where = "DeformationNode::CompositionTolerance";
    double tolerance = 0.0;
    if (ser::failedBefore(is) || !ser::readDouble(is, where, tolerance))
        return false;
    if (!(tolerance > 0.0 && tolerance < 1.0)) // NaN too
        return ser::fail(is, where, ser::formatDouble(tolerance) + " is not in (0, 1)");
    node.setCompositionTolerance(tolerance);
    return true;
}

bool writeCompositionTolerance(osgDB::OutputStream& os, const DeformationNode& node)
{
    ser::writeDouble(os, node.getCompositionTolerance());
    os << std::endl;
    return true;
}

bool checkMaxCompositionResolution(const DeformationNode& node)
{
    return node.getMaxCompositionResolution() != DeformationNode::DefaultMaxCompositionResolution;
}

bool readMaxCompositionResolution(osgDB::InputStream& is, DeformationNode& node)
{
    const char* where = "DeformationNode::MaxCompositionResolution";
    unsigned int cells = 0;
    if (!ser::readUnsigned(is, where, "a cell count", cells))
        return false;
    const unsigned int cap = osgTrilinear::math::Grid::MaxResolutionPerAxis;
    if (cells < 1 || cells > cap)
        return ser::fail(is, where,
                         std::to_string(cells) + " cells per axis is not in 1.." +
                             std::to_string(cap));
    node.setMaxCompositionResolution(int(cells));
    return true;
}

bool writeMaxCompositionResolution(osgDB::OutputStream& os, const DeformationNode& node)
{
    os << static_cast<unsigned int>(node.getMaxCompositionResolution()) << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_DeformationNode, nullptr,
                               osgTrilinear::DeformationNode,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode")
{
    // Version 0 of the osgTrilinear domain (see the top of this file and plugins/README.md).
    ADD_USER_SERIALIZER(EvaluationMode);
}

// The composition settings: a wrapper of their own, for DeformationNode, that TrilinearTransform,
// DeformationGrid and Attachment list last among their associates, so that these properties
// come after every other one of a node. A build from before version 1 has then read all it
// knows: its text reader stops at the first property it does not know (with them after
// EvaluationMode it read the grid's points as the defaults), its binary reader seeks past the
// rest of the object.
REGISTER_CUSTOM_OBJECT_WRAPPER2(osgTrilinear, osgTrilinear_DeformationNodeSettings, nullptr,
                                osgTrilinear::DeformationNode,
                                "osgTrilinear::DeformationNodeSettings",
                                "osgTrilinear::DeformationNodeSettings")
{
    // Version 1: in binary files that name it, in every text file (see AddedUserSerializer).
    wrapper->addSerializer(new ser::AddedUserSerializer<MyClass>(
                               "CompositionTolerance", &checkCompositionTolerance,
                               &readCompositionTolerance, &writeCompositionTolerance, 1),
                           osgDB::BaseSerializer::RW_USER);
    wrapper->addSerializer(new ser::AddedUserSerializer<MyClass>(
                               "MaxCompositionResolution", &checkMaxCompositionResolution,
                               &readMaxCompositionResolution, &writeMaxCompositionResolution, 1),
                           osgDB::BaseSerializer::RW_USER);
}
