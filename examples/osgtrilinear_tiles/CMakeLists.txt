# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_tiles osgtrilinear_tiles.cpp TilesScene.h)
target_link_libraries(osgtrilinear_tiles PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
