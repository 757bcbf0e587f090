# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(osgTrilinear VERSION 0.1.0 LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OSGTRILINEAR_BUILD_TESTS "Build the tests" ON)
option(OSGTRILINEAR_BUILD_EXAMPLES "Build the examples" ON)
option(OSGTRILINEAR_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ON)
option(OSGTRILINEAR_BUILD_PLUGINS "Build the osgDB plugins" ON)

include(GNUInstallDirs)

# Everything a build makes lands in lib/ and bin/, so that OSG_LIBRARY_PATH=<build>/lib
# finds the plugins in <build>/lib/osgPlugins-<version>/.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osg osgDB osgUtil osgViewer osgGA osgAnimation)
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)

set(OSGTRILINEAR_OSG_PLUGIN_DIR "osgPlugins-${OPENSCENEGRAPH_VERSION}")
# Read by plugins/ (the install rule) and by the nodekit, which finds its plugins from it.
set(OSGTRILINEAR_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/${OSGTRILINEAR_OSG_PLUGIN_DIR}"
    CACHE STRING "Where cmake --install puts the osgDB plugins (relative to the prefix)")

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options(-Wall -Wextra)
endif()

add_subdirectory(osgTrilinear)

if(OSGTRILINEAR_BUILD_PLUGINS)
    add_subdirectory(plugins)
endif()

if(OSGTRILINEAR_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
option(OSGTRILINEAR_BUILD_APPS "Build the applications (osgtrilinear_edit)" ON)
if(OSGTRILINEAR_BUILD_APPS)
    add_subdirectory(apps)
endif()

if(OSGTRILINEAR_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()

if(OSGTRILINEAR_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
    add_subdirectory(benchmarks)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/osgTrilinearConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/osgTrilinearConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/osgTrilinear)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/osgTrilinearConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/osgTrilinearConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/osgTrilinearConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/osgTrilinear)
install(EXPORT osgTrilinearTargets NAMESPACE osgTrilinear::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/osgTrilinear)

include(cmake/Packaging.cmake)
