# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_helix osgtrilinear_helix.cpp HelixScene.h)
target_link_libraries(osgtrilinear_helix PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
