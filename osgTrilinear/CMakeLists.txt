# What every library of the nodekit shares: its version, hidden symbols but the exported ones,
# and an install rpath that finds the other libraries of the nodekit beside it.
function(osgtrilinear_library_properties target)
    set_target_properties(${target} PROPERTIES
        VERSION ${PROJECT_VERSION}
        SOVERSION ${PROJECT_VERSION_MAJOR}
        CXX_VISIBILITY_PRESET hidden
        VISIBILITY_INLINES_HIDDEN ON
        INSTALL_RPATH "$ORIGIN")
endfunction()

set(OSGTRILINEAR_MATH_HEADERS
    include/osgTrilinear/math/Export
    include/osgTrilinear/math/Types
    include/osgTrilinear/math/Cuboid
    include/osgTrilinear/math/Grid
    include/osgTrilinear/math/Cubic
    include/osgTrilinear/math/Compose
    include/osgTrilinear/math/Inverse
    include/osgTrilinear/math/Deformations
    include/osgTrilinear/math/Bounds
)
set(OSGTRILINEAR_HEADERS
    include/osgTrilinear/Export
    include/osgTrilinear/Version
    include/osgTrilinear/DeformationNode
    include/osgTrilinear/TrilinearTransform
    include/osgTrilinear/DeformationGrid
    include/osgTrilinear/Shaders
    include/osgTrilinear/Statistics
    include/osgTrilinear/Bake
    include/osgTrilinear/Capabilities
    include/osgTrilinear/Intersection
    include/osgTrilinear/LatticeCage
    include/osgTrilinear/LatticeEditor
    include/osgTrilinear/UpdateLattice
    include/osgTrilinear/Units
)
set(OSGTRILINEAR_ATTACHMENT_HEADERS
    include/osgTrilinear/AttachmentExport
    include/osgTrilinear/Anchor
    include/osgTrilinear/AttachmentHost
    include/osgTrilinear/Attachment
    include/osgTrilinear/AnchorPlacement
)
set(OSGTRILINEAR_SOURCES
    src/Version.cpp
    src/DeformationNode.cpp
    src/TrilinearTransform.cpp
    src/DeformationGrid.cpp
    # The cull step of non-linear deformations, one responsibility per file.
    src/cull/DeformationCache.cpp
    src/cull/PathCache.cpp
    src/cull/InnerStage.cpp
    src/cull/GridTexture.cpp
    src/cull/PathStateSets.cpp
    src/cull/DeformedCulling.cpp
    src/cull/CpuDeformation.cpp
    src/cull/Counters.cpp
    src/cull/DeformedSpace.cpp
    src/cull/DeformedPlacement.cpp
    src/cull/DeformedDepth.cpp
    src/Shaders.cpp
    src/Bake.cpp
    src/Capabilities.cpp
    src/Intersection.cpp
    src/FixedFunctionState.cpp
    src/PositionalState.cpp
    src/LightingState.cpp
    src/SubgraphSignature.cpp
    src/ProgramAdapter.cpp
    src/ProgramBinding.cpp
    # The lattice's display and its editor.
    src/LatticeCage.cpp
    src/LatticeEditor.cpp
    src/UpdateLattice.cpp
)
set(OSGTRILINEAR_MATH_SOURCES
    src/math/Types.cpp
    src/math/Cuboid.cpp
    src/math/Grid.cpp
    src/math/GridBatch.cpp
    src/math/GridBatch.h
    src/math/Cubic.cpp
    src/math/Compose.cpp
    src/math/Inverse.cpp
    src/math/Deformations.cpp
    src/math/Bounds.cpp
)
# Attachments: anchors on deforming hosts drive DeformationGrids; uses osgAnimation.
set(OSGTRILINEAR_ATTACHMENT_SOURCES
    src/attachment/Anchor.cpp
    src/attachment/AttachmentHost.cpp
    src/attachment/Attachment.cpp
    src/attachment/AnchorPlacement.cpp
)

# The math core: GLM and the standard library only. Its library is linked with --no-undefined
# (a call into OpenSceneGraph fails the link), and an OpenSceneGraph include fails the configure.
foreach(file ${OSGTRILINEAR_MATH_HEADERS} ${OSGTRILINEAR_MATH_SOURCES})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${file} osg_includes
        REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](osg|OpenThreads)[A-Za-z]*/")
    list(FILTER osg_includes EXCLUDE REGEX "osgTrilinear/math/")
    if(osg_includes)
        message(FATAL_ERROR "${file}: the math core must not include OpenSceneGraph or the nodes: "
            "${osg_includes}")
    endif()
endforeach()
add_library(osgTrilinearMath SHARED ${OSGTRILINEAR_MATH_SOURCES} ${OSGTRILINEAR_MATH_HEADERS})
add_library(osgTrilinear::math ALIAS osgTrilinearMath)
set_target_properties(osgTrilinearMath PROPERTIES EXPORT_NAME math)
target_compile_definitions(osgTrilinearMath PRIVATE OSGTRILINEAR_MATH_LIBRARY)
osgtrilinear_library_properties(osgTrilinearMath)
target_include_directories(osgTrilinearMath PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(osgTrilinearMath PUBLIC glm::glm)
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    target_link_options(osgTrilinearMath PRIVATE "LINKER:--no-undefined")
endif()

# The GLSL files of shaders/ are compiled into the library (see Shaders.cpp for the override).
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
osgtrilinear_embed_shaders(${OSGTRILINEAR_EMBEDDED_SHADERS} HEADER EmbeddedShaders.h
    NAMESPACE osgTrilinear::embedded FILES ${OSGTRILINEAR_SHADER_FILES})

add_library(osgTrilinear SHARED ${OSGTRILINEAR_SOURCES} ${OSGTRILINEAR_EMBEDDED_SHADERS}
    ${OSGTRILINEAR_HEADERS})
target_include_directories(osgTrilinear PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
add_library(osgTrilinear::osgTrilinear ALIAS osgTrilinear)
target_compile_definitions(osgTrilinear PRIVATE OSGTRILINEAR_LIBRARY
    OSGTRILINEAR_VERSION_STRING="${PROJECT_VERSION}")
osgtrilinear_library_properties(osgTrilinear)
target_include_directories(osgTrilinear PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OpenSceneGraph has no imported targets: the installed package finds it again on the user's
# machine (cmake/osgTrilinearConfig.cmake.in) instead of exporting this machine's paths.
target_include_directories(osgTrilinear SYSTEM PUBLIC
    "$<BUILD_INTERFACE:${OPENSCENEGRAPH_INCLUDE_DIRS}>")
target_link_libraries(osgTrilinear PUBLIC osgTrilinearMath glm::glm
    "$<BUILD_INTERFACE:${OPENSCENEGRAPH_LIBRARIES}>")

# Attachments: the nodes that follow a deforming host (osgAnimation's rigs and morphs included).
add_library(osgTrilinearAttachment SHARED ${OSGTRILINEAR_ATTACHMENT_SOURCES}
    ${OSGTRILINEAR_ATTACHMENT_HEADERS})
add_library(osgTrilinear::Attachment ALIAS osgTrilinearAttachment)
set_target_properties(osgTrilinearAttachment PROPERTIES EXPORT_NAME Attachment)
target_compile_definitions(osgTrilinearAttachment PRIVATE OSGTRILINEAR_ATTACHMENT_LIBRARY)
osgtrilinear_library_properties(osgTrilinearAttachment)
target_link_libraries(osgTrilinearAttachment PUBLIC osgTrilinear)

install(TARGETS osgTrilinearMath osgTrilinear osgTrilinearAttachment EXPORT osgTrilinearTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/osgTrilinear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The headless renderer (OSMesa or EGL) of the tests, examples and benchmarks, installed for
# users' own programs (osgTrilinear::Headless): a library of its own, so that the nodekit never
# links a GL backend.
#
# OSG binds GL entry points in the global symbol scope (direct calls and dlsym(RTLD_DEFAULT)),
# where the first library loaded wins, and OSMesa and GLVND (libOpenGL/libGL, for EGL) both
# define every GL name. osgTrilinearGL defines them too, as jumps through slots that the chosen
# backend fills (src/headless/GLDispatch.cpp), and every executable that links the headless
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
add_library(osgTrilinearGL SHARED src/headless/GLDispatch.cpp src/headless/GLDispatch.h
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
    src/headless/HeadlessContext.cpp
    src/headless/HeadlessEGL.cpp
    src/headless/HeadlessOSMesa.cpp
    src/headless/HeadlessSurface.h
    src/headless/HeadlessViewer.cpp
    include/osgTrilinear/HeadlessExport
    include/osgTrilinear/HeadlessContext
    include/osgTrilinear/Headless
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
    "$<BUILD_INTERFACE:${OPENSCENEGRAPH_LIBRARIES}>" PRIVATE PkgConfig::EGL ${CMAKE_DL_LIBS})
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
