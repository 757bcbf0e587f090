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
osgtrilinear_library_properties(osgTrilinearAttachment)
target_include_directories(osgTrilinearAttachment PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(osgTrilinearAttachment PUBLIC osgTrilinear)
install(TARGETS osgTrilinearAttachment EXPORT osgTrilinearTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/osgTrilinear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
