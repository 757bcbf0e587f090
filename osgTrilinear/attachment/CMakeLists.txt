# Attachments (osgTrilinear::Attachment): anchors on deforming hosts (osgAnimation's rigs and
# morphs included) drive DeformationGrids. A library of its own: it needs osgAnimation.
set(OSGTRILINEAR_ATTACHMENT_HEADERS
    include/osgTrilinear/AttachmentExport
    include/osgTrilinear/Anchor
    include/osgTrilinear/AttachmentHost
    include/osgTrilinear/Attachment
    include/osgTrilinear/AnchorPlacement
)
set(OSGTRILINEAR_ATTACHMENT_SOURCES
    src/Anchor.cpp
    src/AttachmentHost.cpp
    src/Attachment.cpp
    src/AnchorPlacement.cpp
)

add_library(osgTrilinearAttachment SHARED ${OSGTRILINEAR_ATTACHMENT_SOURCES}
    ${OSGTRILINEAR_ATTACHMENT_HEADERS})
add_library(osgTrilinear::Attachment ALIAS osgTrilinearAttachment)
set_target_properties(osgTrilinearAttachment PROPERTIES EXPORT_NAME Attachment)
target_compile_definitions(osgTrilinearAttachment PRIVATE OSGTRILINEAR_ATTACHMENT_LIBRARY)
osgtrilinear_part_library(osgTrilinearAttachment)
target_link_libraries(osgTrilinearAttachment PUBLIC osgTrilinear)
