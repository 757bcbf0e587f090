// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// PlayingAnimationManager: a BasicAnimationManager that plays its animations by itself.

// osg::Object is a virtual base: the wrappers must cast dynamically.
#undef OBJECT_CAST
#define OBJECT_CAST dynamic_cast

#include <osgTrilinear/lattice/UpdateLattice>

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

// No properties of its own: the animations are BasicAnimationManager's.
REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_PlayingAnimationManager,
                               new osgTrilinear::PlayingAnimationManager,
                               osgTrilinear::PlayingAnimationManager,
                               "osg::Object osg::Callback osg::NodeCallback "
                               "osgAnimation::AnimationManagerBase "
                               "osgAnimation::BasicAnimationManager "
                               "osgTrilinear::PlayingAnimationManager")
{
}
