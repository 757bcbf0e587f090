# SPDX-License-Identifier: MIT
# Attachments (osgTrilinear::UpdateAttachment, and the Attachment node that holds one): anchors
# on deforming hosts (osgAnimation's rigs and morphs included) drive DeformationGrids. A library
# of its own: it needs osgAnimation.
set(OSGTRILINEAR_ATTACHMENT_HEADERS
    include/osgTrilinear/attachment/Export
    include/osgTrilinear/attachment/Anchor
    include/osgTrilinear/attachment/AttachmentHost
    include/osgTrilinear/attachment/UpdateAttachment
    include/osgTrilinear/attachment/Attachment
    include/osgTrilinear/attachment/AnchorPlacement
)
set(OSGTRILINEAR_ATTACHMENT_SOURCES
    src/Anchor.cpp
    src/AttachmentHost.cpp
    src/UpdateAttachment.cpp
    src/Attachment.cpp
    src/AnchorPlacement.cpp
)
osgtrilinear_part_library(osgTrilinearAttachment NAME Attachment
    DEFINE OSGTRILINEAR_ATTACHMENT_LIBRARY
    SOURCES ${OSGTRILINEAR_ATTACHMENT_SOURCES} ${OSGTRILINEAR_ATTACHMENT_HEADERS})
target_link_libraries(osgTrilinearAttachment PUBLIC osgTrilinear
    "$<BUILD_INTERFACE:${OSGANIMATION_LIBRARIES}>")
