# SPDX-License-Identifier: MIT
# pkg-config files (one per library, as the CMake targets) and the Debian package.
#
# The .pc files find their prefix from their own folder (${pcfiledir}), so that a relocated
# install (cmake --install --prefix) works as the CMake package does.
file(RELATIVE_PATH OSGTRILINEAR_PC_PREFIX_FROM_PCDIR
    "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" OSGTRILINEAR_PC_PREFIX_FROM_PCDIR "${OSGTRILINEAR_PC_PREFIX_FROM_PCDIR}")
foreach(pc osgTrilinear osgTrilinearLattice osgTrilinearAttachment osgTrilinearHeadless)
    configure_file(${CMAKE_CURRENT_LIST_DIR}/pkgconfig/${pc}.pc.in
        ${CMAKE_BINARY_DIR}/pkgconfig/${pc}.pc @ONLY)
    install(FILES ${CMAKE_BINARY_DIR}/pkgconfig/${pc}.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

# `cpack -G DEB` in a build folder configured with -DCMAKE_INSTALL_PREFIX=/usr (scripts/deb.sh
# does both) makes a .deb whose plugins land in OpenSceneGraph's own plugin folder
# (/usr/lib/<multiarch>/osgPlugins-<version> on Debian), where osgviewer and osgconv look with
# no OSG_LIBRARY_PATH. Elsewhere the package still builds, and says at configure time that its
# plugins would need OSG_LIBRARY_PATH.
get_filename_component(_osgtrilinear_osg_libdir "${OSG_LIBRARY}" DIRECTORY)
set(OSGTRILINEAR_OSG_SYSTEM_PLUGIN_DIR "${_osgtrilinear_osg_libdir}/${OSGTRILINEAR_OSG_PLUGIN_DIR}")
if(IS_ABSOLUTE "${OSGTRILINEAR_PLUGIN_INSTALL_DIR}")
    set(_osgtrilinear_plugin_dir "${OSGTRILINEAR_PLUGIN_INSTALL_DIR}")
else()
    set(_osgtrilinear_plugin_dir "${CMAKE_INSTALL_PREFIX}/${OSGTRILINEAR_PLUGIN_INSTALL_DIR}")
endif()
if(NOT _osgtrilinear_plugin_dir STREQUAL OSGTRILINEAR_OSG_SYSTEM_PLUGIN_DIR)
    message(STATUS "osgTrilinear: the plugins install into ${_osgtrilinear_plugin_dir}, not "
        "OpenSceneGraph's ${OSGTRILINEAR_OSG_SYSTEM_PLUGIN_DIR}: OSG's tools find them with "
        "OSG_LIBRARY_PATH=${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME osgtrilinear)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "osgTrilinear")
set(CPACK_PACKAGE_CONTACT "osgTrilinear maintainers <osgtrilinear@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Trilinear deformations for OpenSceneGraph: nodekit, osgDB plugins, tools")
set(CPACK_PACKAGING_INSTALL_PREFIX "${CMAKE_INSTALL_PREFIX}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION libs)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON) # the libraries' own Depends, from dpkg-shlibdeps
# The headless renderer opens libOSMesa at run time (dlopen): shlibdeps cannot see it.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openscenegraph, libopenscenegraph-dev, libglm-dev")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
include(CPack)
