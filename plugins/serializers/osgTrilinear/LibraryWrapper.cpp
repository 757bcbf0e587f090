// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The wrappers of osgdb_serializers_osgtrilinear, for static linking
// (USE_SERIALIZER_WRAPPER_LIBRARY(osgtrilinear)).

#include <osgDB/Registry>

USE_SERIALIZER_WRAPPER(osgTrilinear_DeformationNode)
USE_SERIALIZER_WRAPPER(osgTrilinear_DeformationNodeSettings)
USE_SERIALIZER_WRAPPER(osgTrilinear_TrilinearTransform)
USE_SERIALIZER_WRAPPER(osgTrilinear_DeformationGrid)
USE_SERIALIZER_WRAPPER(osgTrilinear_Anchor)
USE_SERIALIZER_WRAPPER(osgTrilinear_Attachment)
USE_SERIALIZER_WRAPPER(osgTrilinear_UpdateAttachment)
USE_SERIALIZER_WRAPPER(osgTrilinear_LateHostCheck)
USE_SERIALIZER_WRAPPER(osgTrilinear_UpdateLattice)
USE_SERIALIZER_WRAPPER(osgTrilinear_PlayingAnimationManager)

extern "C" void wrapper_serializer_library_osgtrilinear(void) {}
