/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The common base of the deformation nodes: the evaluation mode. Not instantiable from a file
// (no prototype); TrilinearTransform and DeformationGrid list it as an associate.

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
    return node.getEvaluationMode() != DeformationNode::PRECISE;
}

// ASCII/XML: the mode's name (an integer is accepted too); binary: the integer.
bool readEvaluationMode(osgDB::InputStream& is, DeformationNode& node)
{
    if (ser::failedBefore(is))
        return false;
    int value = -1;
    if (is.isBinary())
    {
        is >> value;
    }
    else
    {
        std::string name;
        is >> name;
        if (name == "PRECISE")
            value = DeformationNode::PRECISE;
        else if (name == "HARDWARE")
            value = DeformationNode::HARDWARE;
        else if (name == "0" || name == "1")
            value = name[0] - '0';
        else if (!ser::failedBefore(is))
            return ser::fail(is, "DeformationNode::EvaluationMode",
                             "unknown mode '" + name + "' (expected PRECISE or HARDWARE)");
    }
    if (ser::failedBefore(is))
        return false;
    if (value != DeformationNode::PRECISE && value != DeformationNode::HARDWARE)
        return ser::fail(is, "DeformationNode::EvaluationMode",
                         "unknown mode " + std::to_string(value) + " (expected 0 or 1)");
    node.setEvaluationMode(DeformationNode::EvaluationMode(value));
    return true;
}

bool writeEvaluationMode(osgDB::OutputStream& os, const DeformationNode& node)
{
    if (os.isBinary())
        os << int(node.getEvaluationMode());
    else
        os << std::string(node.getEvaluationMode() == DeformationNode::HARDWARE ? "HARDWARE"
                                                                                : "PRECISE");
    os << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_DeformationNode, nullptr,
                               osgTrilinear::DeformationNode,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode")
{
    // Version 0 of the osgTrilinear domain. A property added later goes into its own block,
    // e.g. { UPDATE_TO_VERSION_SCOPED(1) ADD_USER_SERIALIZER(NormalMethod); }, so that files
    // of version 0 (no "#CustomDomain osgTrilinear" header) still load; see plugins/README.md.
    ADD_USER_SERIALIZER(EvaluationMode);
}
