// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// LateHostCheck: the cull callback an UpdateAttachment adds to its grid. No properties: after
// reading, the grid's driver takes the check over at its first update instead of adding another.

#undef OBJECT_CAST
#define OBJECT_CAST dynamic_cast

#include <osgTrilinear/attachment/UpdateAttachment>

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_LateHostCheck,
                               new osgTrilinear::LateHostCheck, osgTrilinear::LateHostCheck,
                               "osg::Object osg::Callback osg::NodeCallback "
                               "osgTrilinear::LateHostCheck")
{
}
