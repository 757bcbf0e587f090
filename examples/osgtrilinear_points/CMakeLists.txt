# SPDX-License-Identifier: MIT
add_executable(osgtrilinear_points osgtrilinear_points.cpp)
target_link_libraries(osgtrilinear_points PRIVATE osgTrilinear::osgTrilinear)
