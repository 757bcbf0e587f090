# SPDX-License-Identifier: MIT
# osgtrilinear_edit: see and edit the lattices of a scene, save, bake. Its --twist and the other
# kinds are the .deform pseudo-loader's specifications (<osgTrilinear/math/DeformSpec>, in the
# math core), so they work without the plugin.
add_executable(osgtrilinear_edit
    osgtrilinear_edit.cpp
    EditScene.cpp
    EditScene.h
    EditBatch.cpp
    EditBatch.h
    EditView.cpp
    EditView.h)
# (Its plugins are found by the nodekit, beside the library: src/nodes/PluginFolder.cpp.)
target_link_libraries(osgtrilinear_edit PRIVATE osgTrilinear::Lattice osgTrilinear::Headless)
set_target_properties(osgtrilinear_edit PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The program (the headless renderer it needs for --headless is installed with the nodekit).
install(TARGETS osgtrilinear_edit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
