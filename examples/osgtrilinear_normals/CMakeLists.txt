# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_normals osgtrilinear_normals.cpp NormalsScene.h)
target_link_libraries(osgtrilinear_normals PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
