// SPDX-License-Identifier: MIT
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

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/DeformationNode>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

namespace
{

using osgTrilinear::DeformationGrid;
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

// Version 2: the strength of every deformation node (default 1) and the border rule of a
// DeformationGrid's cubic ghost points (default LINEAR), each written only where not the default
// (a file from before reads the defaults, today's behaviour).
bool checkStrength(const DeformationNode& node)
{
    return node.getStrength() != 1.0;
}

bool readStrength(osgDB::InputStream& is, DeformationNode& node)
{
    const char* where = "DeformationNode::Strength";
    double strength = 0.0;
    if (ser::failedBefore(is) || !ser::readDouble(is, where, strength))
        return false;
    if (!(strength >= 0.0 && strength <= 1.0)) // NaN too
        return ser::fail(is, where, ser::formatDouble(strength) + " is not in [0, 1]");
    node.setStrength(strength);
    return true;
}

bool writeStrength(osgDB::OutputStream& os, const DeformationNode& node)
{
    ser::writeDouble(os, node.getStrength());
    os << std::endl;
    return true;
}

const char* const BorderRuleNames[3] = {"LINEAR", "CLAMPED", "ZERO"};

bool checkBorderRule(const DeformationNode& node)
{
    const auto* grid = dynamic_cast<const DeformationGrid*>(&node);
    return grid && grid->getBorderRule() != DeformationGrid::LINEAR;
}

// ASCII/XML: the rule's name; binary: its integer. Only a DeformationGrid has one.
bool readBorderRule(osgDB::InputStream& is, DeformationNode& node)
{
    const char* where = "DeformationGrid::BorderRule";
    if (ser::failedBefore(is))
        return false;
    int rule = -1;
    if (is.isBinary())
        is >> rule;
    else
    {
        std::string word;
        is >> word;
        for (int r = 0; r < 3; ++r)
            if (word == BorderRuleNames[r])
                rule = r;
        if (rule < 0 && !ser::failedBefore(is))
            return ser::fail(
                is, where, "unknown border rule '" + word + "' (expected LINEAR, CLAMPED or ZERO)");
    }
    if (ser::failedBefore(is))
        return false;
    if (rule < DeformationGrid::LINEAR || rule > DeformationGrid::ZERO)
        return ser::fail(is, where,
                         "unknown border rule " + std::to_string(rule) + " (expected 0 to 2)");
    auto* grid = dynamic_cast<DeformationGrid*>(&node);
    if (!grid)
        return ser::fail(is, where, std::string("a ") + node.className() + " has no border rule");
    grid->setBorderRule(DeformationGrid::BorderRule(rule));
    return true;
}

bool writeBorderRule(osgDB::OutputStream& os, const DeformationNode& node)
{
    const int rule = int(dynamic_cast<const DeformationGrid&>(node).getBorderRule());
    if (os.isBinary())
        os << rule;
    else
        os << BorderRuleNames[rule];
    os << std::endl;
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
    // Version 2 (issue 32), after the version-1 settings for the same reason.
    wrapper->addSerializer(new ser::AddedUserSerializer<MyClass>("Strength", &checkStrength,
                                                                 &readStrength, &writeStrength, 2),
                           osgDB::BaseSerializer::RW_USER);
    wrapper->addSerializer(new ser::AddedUserSerializer<MyClass>("BorderRule", &checkBorderRule,
                                                                 &readBorderRule, &writeBorderRule,
                                                                 2),
                           osgDB::BaseSerializer::RW_USER);
}
