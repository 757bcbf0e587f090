# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_figure1 osgtrilinear_figure1.cpp Figure1Scene.h)
target_link_libraries(osgtrilinear_figure1 PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
