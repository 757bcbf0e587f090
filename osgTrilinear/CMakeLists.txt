set(OSGTRILINEAR_MATH_HEADERS
    include/osgTrilinear/math/Types
    include/osgTrilinear/math/Cuboid
    include/osgTrilinear/math/Grid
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
    src/math/Types.cpp
    src/math/Cuboid.cpp
    src/math/Grid.cpp
    src/math/Compose.cpp
    src/math/Inverse.cpp
    src/math/Deformations.cpp
    src/math/Bounds.cpp
    # Attachments (issue 5): anchors on deforming hosts drive DeformationGrids; uses osgAnimation.
    src/attachment/Anchor.cpp
    src/attachment/AttachmentHost.cpp
    src/attachment/Attachment.cpp
    src/attachment/AnchorPlacement.cpp
)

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
add_custom_command(OUTPUT ${OSGTRILINEAR_EMBEDDED_SHADERS}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${OSGTRILINEAR_EMBEDDED_SHADERS}
            "-DSHADERS=${OSGTRILINEAR_SHADER_FILES}"
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    DEPENDS ${OSGTRILINEAR_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    COMMENT "Embedding the GLSL shaders"
    VERBATIM)

add_library(osgTrilinear SHARED ${OSGTRILINEAR_SOURCES} ${OSGTRILINEAR_EMBEDDED_SHADERS}
    ${OSGTRILINEAR_HEADERS} ${OSGTRILINEAR_MATH_HEADERS})
target_include_directories(osgTrilinear PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
add_library(osgTrilinear::osgTrilinear ALIAS osgTrilinear)
target_compile_definitions(osgTrilinear PRIVATE OSGTRILINEAR_LIBRARY
    OSGTRILINEAR_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(osgTrilinear PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(osgTrilinear PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OpenSceneGraph has no imported targets: the installed package finds it again on the user's
# machine (cmake/osgTrilinearConfig.cmake.in) instead of exporting this machine's paths.
target_include_directories(osgTrilinear SYSTEM PUBLIC
    "$<BUILD_INTERFACE:${OPENSCENEGRAPH_INCLUDE_DIRS}>")
target_link_libraries(osgTrilinear PUBLIC glm::glm "$<BUILD_INTERFACE:${OPENSCENEGRAPH_LIBRARIES}>")

install(TARGETS osgTrilinear EXPORT osgTrilinearTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The headless renderer is not installed: neither are its headers.
install(DIRECTORY include/osgTrilinear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    PATTERN "Headless*" EXCLUDE)

# The headless renderer (OSMesa) of the tests, examples and benchmarks: a library of its own, so
# that the nodekit never links OSMesa. Not installed.
add_library(osgTrilinearHeadless SHARED
    src/headless/HeadlessContext.cpp
    src/headless/HeadlessViewer.cpp
    include/osgTrilinear/HeadlessExport
    include/osgTrilinear/HeadlessContext
    include/osgTrilinear/Headless
)
add_library(osgTrilinear::Headless ALIAS osgTrilinearHeadless)
target_compile_definitions(osgTrilinearHeadless PRIVATE OSGTRILINEAR_HEADLESS_LIBRARY)
set_target_properties(osgTrilinearHeadless PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(osgTrilinearHeadless PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(osgTrilinearHeadless SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(osgTrilinearHeadless PUBLIC PkgConfig::OSMESA ${OPENSCENEGRAPH_LIBRARIES})
# OSG binds GL entry points in the global symbol scope (dlsym(RTLD_DEFAULT)), where the first
# library loaded wins: libOSMesa must come before libGL/libOpenGL (GLVND), or every GL call goes
# to a context-less libGL. So every executable that links this library gets libOSMesa as its
# FIRST needed library, ahead of the objects and of everything else on its link line.
target_link_options(osgTrilinearHeadless INTERFACE
    "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:SHELL:-Wl,--push-state,--no-as-needed ${OSMESA_LINK_LIBRARIES} -Wl,--pop-state>")
