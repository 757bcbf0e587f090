# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_cuboid osgtrilinear_cuboid.cpp CuboidScene.h)
target_link_libraries(osgtrilinear_cuboid PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
