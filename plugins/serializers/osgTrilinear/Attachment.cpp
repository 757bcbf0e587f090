// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Attachment: the DeformationGrid properties first (its wrapper), then its driver's (host,
// anchors, thickness, offset, width, host-transform flag: AttachmentProperties.h), as the files
// written before the driver hold them; the grid is rebuilt from the anchors at the first update
// after reading. The node's update callback is the application's and is written by osg::Node's
// wrapper, as for any node.

#include <osgTrilinear/attachment/Attachment>

#include "AttachmentProperties.h"

#include <osgDB/ObjectWrapper>

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_Attachment, new osgTrilinear::Attachment,
                               osgTrilinear::Attachment,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode osgTrilinear::DeformationGrid "
                               "osgTrilinear::Attachment osgTrilinear::DeformationNodeSettings")
{
    // Version 0 of the osgTrilinear domain.
    osgTrilinear::serializers::attachment::addProperties<MyClass>(wrapper);
}
