# SPDX-License-Identifier: MIT
# The headless renderer (OSMesa or EGL) of the tests, examples and benchmarks, installed for
# users' own programs (osgTrilinear::Headless): a library of its own, so that the nodekit never
# links a GL backend.
#
# OSG binds GL entry points in the global symbol scope (direct calls and dlsym(RTLD_DEFAULT)),
# where the first library loaded wins, and OSMesa and GLVND (libOpenGL/libGL, for EGL) both
# define every GL name. osgTrilinearGL defines them too, as jumps through slots that the chosen
# backend fills (src/GLDispatch.cpp), and every executable that links the headless
# library gets it as its FIRST needed library, ahead of the objects and of everything else on its
# link line. libOSMesa is opened at run time, only when the OSMesa backend is chosen.
include(${PROJECT_SOURCE_DIR}/cmake/GLDispatch.cmake)
osgtrilinear_generate_gl_dispatch("${OSMESA_LINK_LIBRARIES}" "${CMAKE_CURRENT_BINARY_DIR}/gl"
    gl_entry_sources)
if(gl_entry_sources)
    set(gl_trampolines 1)
else()
    set(gl_trampolines 0)
endif()
add_library(osgTrilinearGL SHARED src/GLDispatch.cpp src/GLDispatch.h
    ${gl_entry_sources})
target_compile_definitions(osgTrilinearGL PRIVATE OSGTRILINEAR_GL_LIBRARY
    OSGTRILINEAR_GL_TRAMPOLINES=${gl_trampolines})
osgtrilinear_library_properties(osgTrilinearGL)
set_target_properties(osgTrilinearGL PROPERTIES EXPORT_NAME GL)
target_link_libraries(osgTrilinearGL PRIVATE ${CMAKE_DL_LIBS})

# The soname dlopen() asks for (libOSMesa.so.8 for libOSMesa.so -> libOSMesa.so.8.0.0).
get_filename_component(osmesa_real "${OSMESA_LINK_LIBRARIES}" REALPATH)
get_filename_component(osmesa_name "${osmesa_real}" NAME)
string(REGEX MATCH "^lib[A-Za-z0-9_]+\\.so\\.[0-9]+" osmesa_soname "${osmesa_name}")
if(NOT osmesa_soname)
    set(osmesa_soname "libOSMesa.so.8")
endif()

add_library(osgTrilinearHeadless SHARED
    src/HeadlessContext.cpp
    src/HeadlessEGL.cpp
    src/HeadlessOSMesa.cpp
    src/HeadlessSurface.h
    src/HeadlessViewer.cpp
    include/osgTrilinear/headless/Export
    include/osgTrilinear/headless/HeadlessContext
    include/osgTrilinear/headless/Headless
)
add_library(osgTrilinear::Headless ALIAS osgTrilinearHeadless)
target_compile_definitions(osgTrilinearHeadless PRIVATE OSGTRILINEAR_HEADLESS_LIBRARY
    OSGTRILINEAR_OSMESA_SONAME="${osmesa_soname}")
osgtrilinear_library_properties(osgTrilinearHeadless)
set_target_properties(osgTrilinearHeadless PROPERTIES EXPORT_NAME Headless)
target_include_directories(osgTrilinearHeadless PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(osgTrilinearHeadless SYSTEM PUBLIC
    "$<BUILD_INTERFACE:${OPENSCENEGRAPH_INCLUDE_DIRS}>")
target_include_directories(osgTrilinearHeadless SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(osgTrilinearHeadless PUBLIC osgTrilinearGL
    "$<BUILD_INTERFACE:${OSGVIEWER_LIBRARIES};${OSGGA_LIBRARIES};${OSG_LIBRARIES};${OSGUTIL_LIBRARIES};${OSGDB_LIBRARIES};${OPENTHREADS_LIBRARIES}>"
    PRIVATE PkgConfig::EGL ${CMAKE_DL_LIBS})
if(gl_trampolines)
    # (in the installed package, the imported osgTrilinear::GL stands for the build's target)
    target_link_options(osgTrilinearHeadless INTERFACE
        "$<BUILD_INTERFACE:$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:SHELL:-Wl,--push-state,--no-as-needed $<TARGET_FILE:osgTrilinearGL> -Wl,--pop-state>>"
        "$<INSTALL_INTERFACE:$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:SHELL:-Wl,--push-state,--no-as-needed $<TARGET_FILE:osgTrilinear::GL> -Wl,--pop-state>>")
else()
    # No trampolines for this processor: libOSMesa first, and EGL renders only through Mesa.
    target_link_libraries(osgTrilinearHeadless PUBLIC "$<BUILD_INTERFACE:PkgConfig::OSMESA>")
    target_link_options(osgTrilinearHeadless INTERFACE
        "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:SHELL:-Wl,--push-state,--no-as-needed ${OSMESA_LINK_LIBRARIES} -Wl,--pop-state>")
endif()
install(TARGETS osgTrilinearGL osgTrilinearHeadless EXPORT osgTrilinearTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/osgTrilinear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
