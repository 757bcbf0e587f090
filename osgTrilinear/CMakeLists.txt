# SPDX-License-Identifier: MIT
# What every library of the nodekit shares: its version, hidden symbols but the exported ones,
# an install rpath that finds the other libraries of the nodekit beside it, and C++17 for its
# users too (the public headers use std::optional and the like).
function(osgtrilinear_library_properties target)
    target_compile_features(${target} PUBLIC cxx_std_17)
    set_target_properties(${target} PROPERTIES
        VERSION ${PROJECT_VERSION}
        SOVERSION ${PROJECT_VERSION_MAJOR}
        CXX_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON
        INSTALL_RPATH "$ORIGIN")
endfunction()

# The library of a part (the folder of the calling CMakeLists):
#   osgtrilinear_part_library(<target> NAME <name> DEFINE <macro> SOURCES <files>...)
# makes the shared library <target> of <files>, its alias osgTrilinear::<name> (the name it is
# exported under), built with <macro> defined (its export header's switch to export), with its
# public include/ folder for the build and the install, and installs it and its headers.
function(osgtrilinear_part_library target)
    cmake_parse_arguments(PARSE_ARGV 1 part "" "NAME;DEFINE" "SOURCES")
    add_library(${target} SHARED ${part_SOURCES})
    add_library(osgTrilinear::${part_NAME} ALIAS ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${part_NAME})
    target_compile_definitions(${target} PRIVATE ${part_DEFINE})
    osgtrilinear_library_properties(${target})
    target_include_directories(${target} PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(TARGETS ${target} EXPORT osgTrilinearTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/osgTrilinear
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# The parts, each a library with its own include/ and src/ (docs/ARCHITECTURE.md): the math
# core first, the nodes (this folder), then what builds on them.
add_subdirectory(math)

# The nodes: the deformation nodes, their cull step, the program and fixed-function state they
# draw with, and the CPU paths (picking, bake). Depends on the math core and OpenSceneGraph.
set(OSGTRILINEAR_HEADERS
    include/osgTrilinear/Export
    include/osgTrilinear/Version
    include/osgTrilinear/Convert
    include/osgTrilinear/DeformationNode
    include/osgTrilinear/TrilinearTransform
    include/osgTrilinear/DeformationGrid
    include/osgTrilinear/Shaders
    include/osgTrilinear/Statistics
    include/osgTrilinear/Bake
    include/osgTrilinear/Capabilities
    include/osgTrilinear/Intersection
)
set(OSGTRILINEAR_SOURCES
    src/Version.cpp
    src/Registry.cpp
    # nodes/: the node classes and their edit protocol; saving them (the serializer plugin
    # found beside the library, no write that drops them).
    src/nodes/DeformationNode.cpp
    src/nodes/TrilinearTransform.cpp
    src/nodes/DeformationGrid.cpp
    src/nodes/DeformedBounds.cpp
    src/nodes/PluginFolder.cpp
    src/nodes/SaveCheck.cpp
    # cull/: the cull step of non-linear deformations, one responsibility per file.
    src/cull/NonLinearImplementation.cpp
    src/cull/PathCache.cpp
    src/cull/DeformationPath.cpp
    src/cull/InnerStage.cpp
    src/cull/GridTexture.cpp
    src/cull/PathStateSets.cpp
    src/cull/DeformedCulling.cpp
    src/cull/Counters.cpp
    src/cull/FoldCheck.cpp
    src/cull/DeformedSpace.cpp
    src/cull/DeformedPlacement.cpp
    src/cull/DeformedDepth.cpp
    src/cull/PositionalState.cpp
    # state/: the programs and the fixed-function state the deformed content draws with.
    src/state/Shaders.cpp
    src/state/FixedFunctionState.cpp
    src/state/ReachingState.cpp
    src/state/ProgramAdapter.cpp
    src/state/ProgramBinding.cpp
    src/state/ProgramVariant.cpp
    src/state/ShaderRewrite.cpp
    # cpu/: the CPU paths (picking, bake, the fallback of contexts without the GPU path).
    src/cpu/Bake.cpp
    src/cpu/Capabilities.cpp
    src/cpu/Intersection.cpp
    src/cpu/SubgraphSignature.cpp
    src/cpu/CpuDeformation.cpp
)
# The GLSL files of shaders/ are compiled into the library (see state/Shaders.cpp for the override).
set(OSGTRILINEAR_SHADER_FILES
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_cell.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_precise.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_inner.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_hardware.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_deform.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_lighting.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_texture.glsl
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_default.vert
    ${PROJECT_SOURCE_DIR}/shaders/osgTrilinear_adapter.glsl
)
set(OSGTRILINEAR_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedShaders.cpp)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake)
osgtrilinear_embed_shaders(${OSGTRILINEAR_EMBEDDED_SHADERS} HEADER state/EmbeddedShaders.h
    NAMESPACE osgTrilinear::embedded FILES ${OSGTRILINEAR_SHADER_FILES})

osgtrilinear_part_library(osgTrilinear NAME osgTrilinear DEFINE OSGTRILINEAR_LIBRARY
    SOURCES ${OSGTRILINEAR_SOURCES} ${OSGTRILINEAR_EMBEDDED_SHADERS} ${OSGTRILINEAR_HEADERS})
target_include_directories(osgTrilinear PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(osgTrilinear PRIVATE OSGTRILINEAR_VERSION_STRING="${PROJECT_VERSION}")
# Where the installed plugins lie, relative to the installed library (src/nodes/PluginFolder.cpp).
cmake_path(ABSOLUTE_PATH OSGTRILINEAR_PLUGIN_INSTALL_DIR BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}"
    OUTPUT_VARIABLE plugin_install_dir)
file(RELATIVE_PATH plugin_dir_from_libdir "${CMAKE_INSTALL_FULL_LIBDIR}" "${plugin_install_dir}")
target_compile_definitions(osgTrilinear PRIVATE
    OSGTRILINEAR_PLUGIN_DIR_FROM_LIBDIR="${plugin_dir_from_libdir}")
target_link_libraries(osgTrilinear PRIVATE ${CMAKE_DL_LIBS})
# OpenSceneGraph has no imported targets: the installed package finds it again on the user's
# machine (cmake/osgTrilinearConfig.cmake.in) instead of exporting this machine's paths.
target_include_directories(osgTrilinear SYSTEM PUBLIC
    "$<BUILD_INTERFACE:${OPENSCENEGRAPH_INCLUDE_DIRS}>")
# The core uses osg, osgUtil and osgDB only; the parts link what else they use.
target_link_libraries(osgTrilinear PUBLIC osgTrilinearMath glm::glm
    "$<BUILD_INTERFACE:${OSG_LIBRARIES};${OSGUTIL_LIBRARIES};${OSGDB_LIBRARIES};${OPENTHREADS_LIBRARIES}>")
# (--no-undefined: a call into another OSG library, osgViewer say, fails to link.)
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    target_link_options(osgTrilinear PRIVATE "LINKER:--no-undefined")
endif()


add_subdirectory(lattice)
add_subdirectory(attachment)
add_subdirectory(headless)
