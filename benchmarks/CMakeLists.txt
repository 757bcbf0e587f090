# SPDX-License-Identifier: MIT
# Benchmarks (Google Benchmark); not part of the tests. Build them in Release.

# What the benchmark programs share (common/): the command line, the malloc settings, frame
# timing over the variants of a scene, meshes, and the bare minimal trilinear shader, whose GLSL
# files (shaders/) are embedded as the nodekit embeds its own.
set(OSGTRILINEAR_BENCH_SHADER_FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/bench_minimal.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/bench_minimal_filtered.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/bench_minimal_lit.vert
)
set(OSGTRILINEAR_BENCH_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/BenchEmbeddedShaders.cpp)
include(${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake)
osgtrilinear_embed_shaders(${OSGTRILINEAR_BENCH_EMBEDDED_SHADERS} HEADER BenchShaders.h
    NAMESPACE benchsupport::embedded FILES ${OSGTRILINEAR_BENCH_SHADER_FILES})
add_library(osgtrilinear_bench_support STATIC
    common/BenchSupport.cpp
    common/CommandLine.cpp
    common/FrameTiming.cpp
    common/MinimalDeformGroup.cpp
    ${OSGTRILINEAR_BENCH_EMBEDDED_SHADERS})
target_include_directories(osgtrilinear_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(osgtrilinear_bench_support PUBLIC osgTrilinear::Headless osgTrilinear::osgTrilinear)

add_executable(osgtrilinear_bench_math osgtrilinear_bench_math.cpp)
target_link_libraries(osgtrilinear_bench_math PRIVATE osgTrilinear::osgTrilinear benchmark::benchmark)

# Frame and cull times of the nodekit on the headless renderer (plain C++ timing loop); run it in
# Release and read the markdown table it prints.
add_executable(osgtrilinear_bench_render osgtrilinear_bench_render.cpp
    render/FrameExperiment.cpp render/CullExperiment.cpp render/HelixScene.cpp
    render/TwoCamerasExperiment.cpp render/HiddenExperiment.cpp)
target_include_directories(osgtrilinear_bench_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/render)
find_package(osgShadow REQUIRED)
target_include_directories(osgtrilinear_bench_render SYSTEM PRIVATE ${OSGSHADOW_INCLUDE_DIR})
target_link_libraries(osgtrilinear_bench_render PRIVATE osgtrilinear_bench_support
    osgTrilinear::Headless osgTrilinear::Attachment ${OSGSHADOW_LIBRARY})
if(OSGTRILINEAR_BUILD_TESTS)
    # Only that it runs: a few frames of small scenes, exit status 0.
    add_test(NAME RenderBenchmarkSmoke COMMAND osgtrilinear_bench_render --quick --shadowed)
    set_tests_properties(RenderBenchmarkSmoke PROPERTIES TIMEOUT 120 LABELS benchmark
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/support/lsan-mesa.supp")
    add_test(NAME RenderBenchmarkHiddenSmoke
        COMMAND osgtrilinear_bench_render --quick --hidden 100 --memory 100)
    set_tests_properties(RenderBenchmarkHiddenSmoke PROPERTIES TIMEOUT 120 LABELS benchmark
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/support/lsan-mesa.supp")
endif()

# Attachments: cost per frame of N anchors on an animated RigGeometry against its skinning.
add_executable(osgtrilinear_bench_attach osgtrilinear_bench_attach.cpp)
target_include_directories(osgtrilinear_bench_attach PRIVATE
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_attach)
target_link_libraries(osgtrilinear_bench_attach PRIVATE osgtrilinear_bench_support
    osgTrilinear::Attachment)
if(OSGTRILINEAR_BUILD_TESTS)
    add_test(NAME AttachBenchmarkSmoke COMMAND osgtrilinear_bench_attach --quick)
    set_tests_properties(AttachBenchmarkSmoke PROPERTIES TIMEOUT 120 LABELS benchmark)
endif()

# The paper's experiment table and depth sweep in one run (markdown table and PNG chart into
# --out); the scenes are those of the helix example.
add_executable(osgtrilinear_bench_paper osgtrilinear_bench_paper.cpp
    paper/TableExperiment.cpp paper/DepthSweep.cpp paper/PaperReport.cpp)
target_include_directories(osgtrilinear_bench_paper PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/paper
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_helix
    ${PROJECT_SOURCE_DIR}/examples/osgtrilinear_attach)
target_link_libraries(osgtrilinear_bench_paper PRIVATE osgtrilinear_bench_support
    osgTrilinear::Headless osgTrilinear::Attachment)
if(OSGTRILINEAR_BUILD_TESTS)
    # Only that it runs: a tiny configuration, exit status 0.
    add_test(NAME PaperBenchmarkSmoke
        COMMAND osgtrilinear_bench_paper --quick --out ${CMAKE_CURRENT_BINARY_DIR}/paper-smoke)
    set_tests_properties(PaperBenchmarkSmoke PROPERTIES TIMEOUT 60 LABELS benchmark
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/support/lsan-mesa.supp")
endif()

# Application programs below a deformation: per-frame and first-frame cost of derived programs
# against a program that calls the nodekit's functions, the default program and plain OSG.
add_executable(osgtrilinear_bench_programs osgtrilinear_bench_programs.cpp)
target_link_libraries(osgtrilinear_bench_programs PRIVATE osgtrilinear_bench_support
    osgTrilinear::Headless osgTrilinear::Attachment)
if(OSGTRILINEAR_BUILD_TESTS)
    add_test(NAME ProgramsBenchmarkSmoke COMMAND osgtrilinear_bench_programs --quick)
    set_tests_properties(ProgramsBenchmarkSmoke PROPERTIES TIMEOUT 60 LABELS benchmark
        ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/support/lsan-mesa.supp")
endif()

# The per-frame cost of following the fixed-function state below a deformation (the internal
# FixedFunctionState.cpp compiled in).
add_executable(osgtrilinear_bench_state osgtrilinear_bench_state.cpp
    ${PROJECT_SOURCE_DIR}/osgTrilinear/src/state/FixedFunctionState.cpp)
target_include_directories(osgtrilinear_bench_state PRIVATE ${PROJECT_SOURCE_DIR}/osgTrilinear/src)
target_include_directories(osgtrilinear_bench_state SYSTEM PRIVATE ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(osgtrilinear_bench_state PRIVATE ${OPENSCENEGRAPH_LIBRARIES}
    benchmark::benchmark)
