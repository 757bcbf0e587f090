# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# Pure tests (no GL context): one executable per library folder.
add_executable(osgTrilinearMathTest
    math/MathTestUtil.h
    math/TypesTest.cpp
    math/CuboidTest.cpp
    math/GridTestUtil.h
    math/GridTest.cpp
    math/GridInputTest.cpp
    math/ComposeTest.cpp
    math/InverseTest.cpp
    math/CubicTest.cpp
    math/BorderRuleTest.cpp
    math/DeformationsTest.cpp
)
# The math core alone: a math test that needs OpenSceneGraph or the nodes fails to build.
target_link_libraries(osgTrilinearMathTest PRIVATE osgTrilinear::math GTest::gtest_main)
gtest_discover_tests(osgTrilinearMathTest DISCOVERY_TIMEOUT 60)

# The node layer without a GL context: API, refused input, bounds, the linear matrix path.
add_executable(osgTrilinearNodesTest
    nodes/NodeTestUtil.h
    nodes/TrilinearTransformTest.cpp
    nodes/DeformationGridTest.cpp
    nodes/LinearPathTest.cpp
    nodes/NonLinearBoundTest.cpp
    nodes/LatticeCageTest.cpp
    nodes/CubicNodeTest.cpp
    nodes/BorderStrengthTest.cpp
    nodes/NodeApiTest.cpp
)
target_link_libraries(osgTrilinearNodesTest PRIVATE osgTrilinear::Lattice osgTrilinear::Attachment
    osgTrilinearSceneSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearNodesTest DISCOVERY_TIMEOUT 60)

# Attachments (anchors on deforming hosts) without a GL context; the figure of the example.
add_executable(osgTrilinearAttachmentTest
    attachment/AttachmentTestUtil.h
    attachment/AnchorTest.cpp
    attachment/AttachmentTest.cpp
    attachment/UpdateAttachmentTest.cpp
    attachment/RigHostTest.cpp
    attachment/PlacementTest.cpp
)
target_include_directories(osgTrilinearAttachmentTest PRIVATE
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_attach)
target_link_libraries(osgTrilinearAttachmentTest PRIVATE osgTrilinear::Attachment GTest::gtest_main)
gtest_discover_tests(osgTrilinearAttachmentTest DISCOVERY_TIMEOUT 60)

# Support for the GL tests: image comparison (diff PNGs land in the test's working folder).
add_library(osgTrilinearTestSupport STATIC support/ImageCompare.cpp support/ImageCompare.h)
target_include_directories(osgTrilinearTestSupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(osgTrilinearTestSupport SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(osgTrilinearTestSupport PUBLIC ${OPENSCENEGRAPH_LIBRARIES} GTest::gtest)

# Meshes, textures and deformation nodes the tests share (the nodekit, no GL context).
add_library(osgTrilinearSceneSupport STATIC support/TestScenes.cpp support/TestScenes.h
    support/FarDeformations.cpp support/FarDeformations.h)
target_include_directories(osgTrilinearSceneSupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osgTrilinearSceneSupport PUBLIC osgTrilinear::osgTrilinear)

# The identity oracle of issue 10 (needs the headless renderer).
add_library(osgTrilinearOracleSupport STATIC
    support/DropInOracle.cpp support/DropInOracle.h)
target_link_libraries(osgTrilinearOracleSupport PUBLIC
    osgTrilinear::Headless osgTrilinearSceneSupport osgTrilinearTestSupport)

# GL tests (*GLTest): headless, through osgTrilinear::Headless (OSMesa or EGL, llvmpipe here).
add_executable(osgTrilinearHeadlessGLTest
    headless/HeadlessGLTest.cpp
    headless/RepeatedRenderGLTest.cpp
    headless/ReplacedGeometryGLTest.cpp
    headless/FrameTimeGLTest.cpp
)
target_link_libraries(osgTrilinearHeadlessGLTest PRIVATE
    osgTrilinear::Headless osgTrilinearTestSupport GTest::gtest_main)
# Under AddressSanitizer, OSMesa's own small per-context leaks are suppressed.
set(OSGTRILINEAR_GLTEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan-mesa.supp")
# The headless tests run with each backend: OSMesa, and EGL (on Mesa's surfaceless platform
# here, on the GPU where one is). The other GL tests take the backend from OSGTRILINEAR_HEADLESS
# (.ci/run runs them once with each).
gtest_discover_tests(osgTrilinearHeadlessGLTest DISCOVERY_TIMEOUT 60 TEST_SUFFIX .osmesa
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV};OSGTRILINEAR_HEADLESS=osmesa")
gtest_discover_tests(osgTrilinearHeadlessGLTest DISCOVERY_TIMEOUT 60 TEST_SUFFIX .egl
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV};OSGTRILINEAR_HEADLESS=egl")

# The nodekit's drawables in a plain osgViewer::Viewer while geometry is freed and made (its own
# program: it replaces the process's operator new, so that freed blocks come back first).
add_executable(osgTrilinearPlainViewerGLTest headless/PlainViewerGLTest.cpp)
target_link_libraries(osgTrilinearPlainViewerGLTest PRIVATE osgTrilinear::Headless
    osgTrilinearSceneSupport osgTrilinearTestSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearPlainViewerGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# A folded lattice reported once when culled (its own small program: one GL test).
add_executable(osgTrilinearFoldReportGLTest nodes/NodeTestUtil.h nodes/FoldReportGLTest.cpp)
target_link_libraries(osgTrilinearFoldReportGLTest PRIVATE osgTrilinear::Headless osgTrilinearSceneSupport
    osgTrilinear::osgTrilinear GTest::gtest_main)
gtest_discover_tests(osgTrilinearFoldReportGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

add_executable(osgTrilinearNodesGLTest
    nodes/DeformationGLTest.cpp
    nodes/PositionReadbackGLTest.cpp
    nodes/BorderStrengthGLTest.cpp
    nodes/NormalMethodGLTest.cpp
    nodes/PickingGLTest.cpp
    nodes/FixedFunctionScene.h
    nodes/FixedFunctionFidelityCases.cpp
    nodes/FixedFunctionFidelityGLTest.cpp
    nodes/FixedFunctionFidelityMoreGLTest.cpp
    nodes/UserShaderGLTest.cpp
    nodes/StagedTestUtil.h
    nodes/StagedEvaluationGLTest.cpp
    nodes/LargeCoordinatesGLTest.cpp
    nodes/DropInCorpus.h
    nodes/DropInCorpusScenes.cpp
    nodes/DropInCorpusTextureCases.cpp
    nodes/DropInCorpusStateCases.cpp
    nodes/DropInCorpusGLTest.cpp
    nodes/LatticeEditorGLTest.cpp
    nodes/PlacedNodesGLTest.cpp
    nodes/CompositionSettingsGLTest.cpp
    nodes/GridUnitsGLTest.cpp
)
target_link_libraries(osgTrilinearNodesGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::Attachment osgTrilinear::Lattice osgTrilinearTestSupport
    osgTrilinearOracleSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearNodesGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Application programs below deformations (derived programs, the CPU fallback, osgText).
find_package(osgText REQUIRED)
find_package(osgParticle REQUIRED)
add_executable(osgTrilinearProgramsGLTest
    nodes/AppProgramTestUtil.h
    nodes/AppProgramGLTest.cpp
    nodes/AppProgramNodekitsGLTest.cpp
)
target_include_directories(osgTrilinearProgramsGLTest SYSTEM PRIVATE
    ${OSGTEXT_INCLUDE_DIR} ${OSGPARTICLE_INCLUDE_DIR})
target_include_directories(osgTrilinearProgramsGLTest PRIVATE
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_attach)
target_link_libraries(osgTrilinearProgramsGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::Attachment osgTrilinearSceneSupport
    osgTrilinearTestSupport ${OSGTEXT_LIBRARY}
    ${OSGPARTICLE_LIBRARY}
    GTest::gtest_main)
gtest_discover_tests(osgTrilinearProgramsGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Attachments on the GPU: read-back of attached content against the anchors' exact grid.
add_executable(osgTrilinearAttachmentGLTest
    attachment/AttachmentGLTest.cpp
)
target_link_libraries(osgTrilinearAttachmentGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::Attachment osgTrilinearTestSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearAttachmentGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Attachments and anchors through the serializer plugin (found with OSG_LIBRARY_PATH).
if(OSGTRILINEAR_BUILD_PLUGINS)
    add_executable(osgTrilinearAttachmentSerializerTest attachment/AttachmentSerializerTest.cpp
        attachment/AttachmentSerializerTestUtil.h attachment/UpdateAttachmentSerializerTest.cpp)
    target_link_libraries(osgTrilinearAttachmentSerializerTest PRIVATE
        osgTrilinear::Attachment GTest::gtest_main)
    target_compile_definitions(osgTrilinearAttachmentSerializerTest PRIVATE
        OSGTRILINEAR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
    add_dependencies(osgTrilinearAttachmentSerializerTest osgdb_serializers_osgtrilinear)
    gtest_discover_tests(osgTrilinearAttachmentSerializerTest DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "OSG_LIBRARY_PATH=${PROJECT_BINARY_DIR}/lib")
endif()

# The examples' scenes, rendered small (the scene builders are headers of the example folders).
add_executable(osgTrilinearExamplesGLTest
    examples/Figure1GLTest.cpp
    examples/NormalsGLTest.cpp
    examples/CuboidGLTest.cpp
    examples/TilesGLTest.cpp
    examples/HelixGLTest.cpp
)
target_include_directories(osgTrilinearExamplesGLTest PRIVATE
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_figure1
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_normals
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_cuboid
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_tiles
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_helix)
target_link_libraries(osgTrilinearExamplesGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::osgTrilinear osgTrilinearTestSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearExamplesGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# The attachment example as a program: its headless frames differ from each other and do not
# depend on the render speed.
# Also with an animated osgAnimation model file, placed away from the origin (written by
# osgTrilinearAttachFrameTool): the example frames that model and it animates.
if(TARGET osgtrilinear_attach)
    add_executable(osgTrilinearAttachFrameTool examples/AttachFrameTool.cpp)
    target_include_directories(osgTrilinearAttachFrameTool PRIVATE
        ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_attach)
    target_link_libraries(osgTrilinearAttachFrameTool PRIVATE osgTrilinear::Attachment)
    add_test(NAME AttachExampleFrames COMMAND bash
        ${CMAKE_CURRENT_SOURCE_DIR}/examples/attach-frames.sh $<TARGET_FILE:osgtrilinear_attach>
        ${CMAKE_CURRENT_BINARY_DIR}/attach-frames $<TARGET_FILE:osgTrilinearAttachFrameTool>)
    set_tests_properties(AttachExampleFrames PROPERTIES TIMEOUT 300
        ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")
endif()

# The public headers close their META_ macros with ';' (issue 33).
add_test(NAME PublicHeadersCloseMetaMacros COMMAND bash
    ${CMAKE_CURRENT_SOURCE_DIR}/headers/meta-macros.sh ${PROJECT_SOURCE_DIR})

# osgtrilinear_info as a program: each value it prints against another source.
if(TARGET osgtrilinear_info AND TARGET osgdb_serializers_osgtrilinear AND TARGET osgdb_deform)
    add_test(NAME InfoApp COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/info-app.sh
        $<TARGET_FILE:osgtrilinear_info> ${PROJECT_VERSION}
        $<TARGET_FILE:osgdb_serializers_osgtrilinear> ${PROJECT_SOURCE_DIR}/shaders)
    set_tests_properties(InfoApp PROPERTIES TIMEOUT 120 ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")
endif()

# Installs this build into a scratch prefix, then configures, builds and runs a tiny outside
# project that uses find_package(osgTrilinear) and osgTrilinear::osgTrilinear.
add_test(NAME InstallTest COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/RunInstallTest.cmake)
# (its headless program renders with OSMesa under the sanitizer: the same suppressions)
set_tests_properties(InstallTest PROPERTIES TIMEOUT 300 LABELS install
    ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# The osgDB plugins (plugins/): serializers, the .deform pseudo-loader, OSG's tools.
if(OSGTRILINEAR_BUILD_PLUGINS)
    add_subdirectory(plugins)
endif()

# Deformed content below osgShadow's ShadowedScene, against the CPU bake.
find_package(osgShadow REQUIRED)
add_executable(osgTrilinearShadowGLTest nodes/ShadowGLTest.cpp)
target_include_directories(osgTrilinearShadowGLTest SYSTEM PRIVATE ${OSGSHADOW_INCLUDE_DIR})
target_link_libraries(osgTrilinearShadowGLTest PRIVATE
    osgTrilinearOracleSupport ${OSGSHADOW_LIBRARY} GTest::gtest_main)
gtest_discover_tests(osgTrilinearShadowGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Every shadow technique of osgShadow, lights and deformations far beyond the undeformed box,
# against the bake drawn through the same technique (one test per technique).
add_executable(osgTrilinearShadowTechniquesGLTest nodes/ShadowTechniquesGLTest.cpp)
target_include_directories(osgTrilinearShadowTechniquesGLTest SYSTEM PRIVATE
    ${OSGSHADOW_INCLUDE_DIR})
target_link_libraries(osgTrilinearShadowTechniquesGLTest PRIVATE
    osgTrilinearOracleSupport ${OSGSHADOW_LIBRARY} GTest::gtest_main)
gtest_discover_tests(osgTrilinearShadowTechniquesGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Everything OSG frames from bounds (near/far, small features, ComputeBoundsVisitor, occlusion
# queries, clip planes, RTT cameras, osgSim's overlay and impostor, osgFX) against the bake.
find_package(osgSim REQUIRED)
find_package(osgFX REQUIRED)
add_executable(osgTrilinearFramedFromBoundsGLTest nodes/FramedFromBoundsGLTest.cpp)
target_include_directories(osgTrilinearFramedFromBoundsGLTest SYSTEM PRIVATE
    ${OSGSIM_INCLUDE_DIR} ${OSGFX_INCLUDE_DIR})
target_link_libraries(osgTrilinearFramedFromBoundsGLTest PRIVATE
    osgTrilinearOracleSupport ${OSGSIM_LIBRARY} ${OSGFX_LIBRARY} GTest::gtest_main)
gtest_discover_tests(osgTrilinearFramedFromBoundsGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Churn: the per-path state under graphs that change every frame, paged content.
add_executable(osgTrilinearChurnGLTest
    churn/ChurnTestUtil.h
    churn/ChurnGLTest.cpp
)
target_link_libraries(osgTrilinearChurnGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::osgTrilinear osgTrilinearSceneSupport
    osgTrilinearTestSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearChurnGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")
if(OSGTRILINEAR_BUILD_PLUGINS)
    # The tiles hold deformation nodes: the DatabasePager reads them with this build's plugin.
    add_executable(osgTrilinearPagedGLTest
        churn/ChurnTestUtil.h
        churn/PagedScene.h
        churn/PagedGLTest.cpp
    )
    target_compile_definitions(osgTrilinearPagedGLTest PRIVATE
        OSGTRILINEAR_PLUGIN_LIB_DIR="${PROJECT_BINARY_DIR}/lib")
    target_link_libraries(osgTrilinearPagedGLTest PRIVATE
        osgTrilinear::Headless osgTrilinear::osgTrilinear osgTrilinearTestSupport GTest::gtest_main)
    add_dependencies(osgTrilinearPagedGLTest osgdb_serializers_osgtrilinear)
    gtest_discover_tests(osgTrilinearPagedGLTest DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")
    # The soak: two views over the paged scene with random edits, 1,000 frames (scripts/soak.sh
    # runs 10,000).
    add_executable(osgTrilinearSoakGLTest
        churn/ChurnTestUtil.h
        churn/PagedScene.h
        churn/SoakGLTest.cpp
    )
    target_compile_definitions(osgTrilinearSoakGLTest PRIVATE
        OSGTRILINEAR_PLUGIN_LIB_DIR="${PROJECT_BINARY_DIR}/lib")
    target_link_libraries(osgTrilinearSoakGLTest PRIVATE
        osgTrilinear::Headless osgTrilinear::osgTrilinear GTest::gtest_main)
    add_dependencies(osgTrilinearSoakGLTest osgdb_serializers_osgtrilinear)
    gtest_discover_tests(osgTrilinearSoakGLTest DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}" TIMEOUT 240)
endif()

# The threading contract: every threading model with animated deformations and two cull threads,
# an application thread's edits through an update callback. .ci/run also builds it alone with
# ThreadSanitizer (build-tsan/).
add_executable(osgTrilinearThreadingGLTest threading/ThreadingGLTest.cpp)
target_link_libraries(osgTrilinearThreadingGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::osgTrilinear osgTrilinearOracleSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearThreadingGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# Views and contexts: a CompositeViewer's views and contexts coming and going, GL objects
# released with their nodes (images against the CPU bake, GL object counts).
add_executable(osgTrilinearViewsContextsGLTest churn/ViewsContextsGLTest.cpp)
target_link_libraries(osgTrilinearViewsContextsGLTest PRIVATE
    osgTrilinearOracleSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearViewsContextsGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")

# The randomized differential test of whole graphs: random DAGs of transforms, deformations,
# Switches and LODs edited frame after frame, against every path's exact evaluation drawn by
# plain OSG (GPU and CPU paths). scripts/differential.sh runs it longer.
add_library(osgTrilinearRandomSupport STATIC
    random/RandomScenario.h
    random/RandomScenario.cpp
    random/GraphBuilder.h
    random/GraphBuilder.cpp
    random/PathOracle.h
    random/PathOracle.cpp
    random/DifferentialRun.h
    random/DifferentialRun.cpp
)
target_link_libraries(osgTrilinearRandomSupport PUBLIC osgTrilinearOracleSupport
    osgTrilinear::Attachment ${OSGSHADOW_LIBRARY} GTest::gtest)
target_include_directories(osgTrilinearRandomSupport SYSTEM PRIVATE ${OSGSHADOW_INCLUDE_DIR})
# The attachments' hosts: the skinned figure of the attachment example.
target_include_directories(osgTrilinearRandomSupport PRIVATE
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_attach)
add_executable(osgTrilinearRandomGLTest random/DifferentialGLTest.cpp)
target_link_libraries(osgTrilinearRandomGLTest PRIVATE osgTrilinearRandomSupport GTest::gtest_main)
gtest_discover_tests(osgTrilinearRandomGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}")
