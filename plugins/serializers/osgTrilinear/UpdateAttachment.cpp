// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// UpdateAttachment: the driver of a plain DeformationGrid, written as the grid's update callback
// by osg::Node's wrapper; its properties are the Attachment's (AttachmentProperties.h). The grid
// driven is not a property: the driver takes the grid it is the update callback of at the first
// update after reading, and rebuilds it from the anchors there.

// osg::Object is a virtual base of the callbacks: the wrappers must cast dynamically (as
// OpenSceneGraph's own osgAnimation wrappers do).
#undef OBJECT_CAST
#define OBJECT_CAST dynamic_cast

#include <osgTrilinear/attachment/UpdateAttachment>

#include "AttachmentProperties.h"

#include <osgDB/ObjectWrapper>

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_UpdateAttachment,
                               new osgTrilinear::UpdateAttachment, osgTrilinear::UpdateAttachment,
                               "osg::Object osg::Callback osg::NodeCallback "
                               "osgTrilinear::UpdateAttachment")
{
    // Version 0 of the osgTrilinear domain.
    osgTrilinear::serializers::attachment::addProperties<MyClass>(wrapper);
}
