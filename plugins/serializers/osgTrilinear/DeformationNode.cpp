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

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_DeformationNode, nullptr,
                               osgTrilinear::DeformationNode,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode")
{
    // Version 0 of the osgTrilinear domain (see the top of this file and plugins/README.md).
    ADD_USER_SERIALIZER(EvaluationMode);
}
