# SPDX-License-Identifier: MIT
# osgtrilinear_info: versions, the GL renderer, the evaluation paths a headless context has,
# where the plugins are found and the settings in effect.
add_executable(osgtrilinear_info osgtrilinear_info.cpp)
target_link_libraries(osgtrilinear_info PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Headless)
set_target_properties(osgtrilinear_info PROPERTIES
    INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS osgtrilinear_info RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
