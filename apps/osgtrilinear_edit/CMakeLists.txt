# osgtrilinear_edit: see and edit the lattices of a scene, save, bake. It uses the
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
target_link_libraries(osgtrilinear_edit PRIVATE osgTrilinear::Lattice osgTrilinear::Headless)
set_target_properties(osgtrilinear_edit PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The program (the headless renderer it needs for --headless is installed with the nodekit).
install(TARGETS osgtrilinear_edit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
