# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_attach osgtrilinear_attach.cpp FigureScene.h)
target_link_libraries(osgtrilinear_attach PRIVATE osgTrilinear::Attachment osgTrilinear::Headless)
