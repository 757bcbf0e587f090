# SPDX-License-Identifier: MIT
# A tiny outside project: what a user of the installed nodekit writes.
cmake_minimum_required(VERSION 3.25)
project(osgTrilinearInstallCheck LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(osgTrilinear REQUIRED)
find_package(osgTrilinear REQUIRED) # a second find must be harmless

add_executable(osgtrilinear_install_check main.cpp)
target_link_libraries(osgtrilinear_install_check PRIVATE osgTrilinear::osgTrilinear)
# The package's version file must agree with the library it installed.
target_compile_definitions(osgtrilinear_install_check PRIVATE
    EXPECTED_VERSION="${osgTrilinear_VERSION}")

# The math core alone, with nothing of OpenSceneGraph.
add_executable(osgtrilinear_install_math math_only.cpp)
target_link_libraries(osgtrilinear_install_math PRIVATE osgTrilinear::math)

# The headless renderer, for users' own programs.
add_executable(osgtrilinear_install_headless headless.cpp)
target_link_libraries(osgtrilinear_install_headless PRIVATE osgTrilinear::Headless
    osgTrilinear::osgTrilinear)

# The lattice and attachment libraries through their own targets.
add_executable(osgtrilinear_install_parts parts.cpp)
target_link_libraries(osgtrilinear_install_parts PRIVATE osgTrilinear::Lattice
    osgTrilinear::Attachment)

# Each target brings the OpenSceneGraph libraries its library uses, not every one found: the
# nodes osg, osgUtil and osgDB (and OpenThreads), never osgViewer, osgGA or osgAnimation.
get_target_property(core_links osgTrilinear::osgTrilinear INTERFACE_LINK_LIBRARIES)
foreach(lib osgViewer osgGA osgAnimation)
    if(core_links MATCHES "lib${lib}[.]")
        message(FATAL_ERROR "osgTrilinear::osgTrilinear links ${lib}: ${core_links}")
    endif()
endforeach()
get_target_property(attachment_links osgTrilinear::Attachment INTERFACE_LINK_LIBRARIES)
if(NOT attachment_links MATCHES "libosgAnimation[.]")
    message(FATAL_ERROR "osgTrilinear::Attachment does not bring osgAnimation: ${attachment_links}")
endif()
