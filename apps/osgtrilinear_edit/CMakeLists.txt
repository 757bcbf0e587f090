# osgtrilinear_edit: see and edit the lattices of a scene, save, bake (issue 13). It uses the
# .deform pseudo-loader's specification code directly (plugins/deform/DeformSpec.cpp), so that
# --twist and the other kinds work without the plugin.
add_executable(osgtrilinear_edit
    osgtrilinear_edit.cpp
    EditScene.cpp
    EditScene.h
    ${PROJECT_SOURCE_DIR}/plugins/deform/DeformSpec.cpp
    ${PROJECT_SOURCE_DIR}/plugins/deform/DeformSpec.h)
target_include_directories(osgtrilinear_edit PRIVATE ${PROJECT_SOURCE_DIR}/plugins/deform)
target_compile_definitions(osgtrilinear_edit PRIVATE
    OSGTRILINEAR_EDIT_LIBDIRS="../lib:../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(osgtrilinear_edit PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
set_target_properties(osgtrilinear_edit PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The program and the headless renderer it needs for --headless (its headers stay uninstalled).
install(TARGETS osgtrilinear_edit osgTrilinearHeadless osgTrilinearGL
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
