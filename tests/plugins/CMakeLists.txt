# SPDX-License-Identifier: MIT
# Tests of the osgDB plugins (plugins/): serializers, the .deform pseudo-loader, a reader that
# survives bad files, OSG's own tools (osgconv; osgviewer under Xvfb in the GL test).

# An instrumented build's plugins need the sanitizer runtimes preloaded into OSG's tools.
set(tool_preload "")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=[^ ]*address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
        OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND tool_preload ${asan})
endif()
if(CMAKE_CXX_FLAGS MATCHES "sanitize=[^ ]*undefined" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
        OUTPUT_VARIABLE ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND tool_preload ${ubsan})
endif()
string(REPLACE ";" ":" tool_preload "${tool_preload}")

set(plugin_test_definitions
    OSGTRILINEAR_PLUGIN_LIB_DIR="${PROJECT_BINARY_DIR}/lib"
    OSGTRILINEAR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    OSGTRILINEAR_FUZZ_SEED_DIR="${PROJECT_BINARY_DIR}/fuzz-seeds"
    OSGTRILINEAR_TOOL_PRELOAD="${tool_preload}")
set(plugin_test_env "OSG_LIBRARY_PATH=${PROJECT_BINARY_DIR}/lib")

# Pure tests (no GL context).
add_executable(osgTrilinearPluginsTest
    PluginTestUtil.h
    SerializerRoundTripTest.cpp
    BadFileTest.cpp
    DeformLoaderTest.cpp
    ToolsTest.cpp
    KeyframedLatticeTest.cpp
    UnitsTest.cpp
    NameReaderTest.cpp
)
target_compile_definitions(osgTrilinearPluginsTest PRIVATE ${plugin_test_definitions})
# NameReaderTest calls the serializers' (header-only) name reader directly.
target_include_directories(osgTrilinearPluginsTest PRIVATE
    ${PROJECT_SOURCE_DIR}/plugins/serializers/osgTrilinear)
target_link_libraries(osgTrilinearPluginsTest PRIVATE osgTrilinear::Lattice osgTrilinear::Attachment
    GTest::gtest_main)
add_dependencies(osgTrilinearPluginsTest osgdb_serializers_osgtrilinear osgdb_deform)
# A time limit: a reader that loops at a truncated file (BadFileRead's unterminated name) fails
# as a time-out instead of holding the suite (ctest's default limit is 1500 s).
gtest_discover_tests(osgTrilinearPluginsTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${plugin_test_env}" TIMEOUT 120)

# An application linking the nodekit saves its nodes with no OSG_LIBRARY_PATH (nor
# LD_LIBRARY_PATH): the nodekit finds its plugins; a write that would drop them fails.
add_executable(osgTrilinearSaveWithoutPathTest PluginTestUtil.h SaveWithoutPathTest.cpp)
target_compile_definitions(osgTrilinearSaveWithoutPathTest PRIVATE ${plugin_test_definitions})
target_link_libraries(osgTrilinearSaveWithoutPathTest PRIVATE osgTrilinear::osgTrilinear
    GTest::gtest_main)
add_dependencies(osgTrilinearSaveWithoutPathTest osgdb_serializers_osgtrilinear)
gtest_discover_tests(osgTrilinearSaveWithoutPathTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT_MODIFICATION "OSG_LIBRARY_PATH=unset:;LD_LIBRARY_PATH=unset:")

# osgviewer under Xvfb against the nodekit's own headless render of the same file.
add_executable(osgTrilinearPluginsGLTest
    PluginTestUtil.h
    OsgviewerGLTest.cpp
)
target_compile_definitions(osgTrilinearPluginsGLTest PRIVATE ${plugin_test_definitions})
target_link_libraries(osgTrilinearPluginsGLTest PRIVATE
    osgTrilinear::Headless osgTrilinear::Lattice osgTrilinearTestSupport GTest::gtest_main)
add_dependencies(osgTrilinearPluginsGLTest osgdb_serializers_osgtrilinear osgdb_deform)
gtest_discover_tests(osgTrilinearPluginsGLTest DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV}" TIMEOUT 240)

# osgtrilinear_edit run as a program (apps/): bake, save, headless image.
if(OSGTRILINEAR_BUILD_APPS)
    add_executable(osgTrilinearEditToolGLTest PluginTestUtil.h EditToolTestUtil.h
        EditToolGLTest.cpp EditToolErrorsTest.cpp EditBatchTest.cpp EditViewGLTest.cpp)
    target_compile_definitions(osgTrilinearEditToolGLTest PRIVATE ${plugin_test_definitions}
        OSGTRILINEAR_EDIT_TOOL="$<TARGET_FILE:osgtrilinear_edit>")
    target_link_libraries(osgTrilinearEditToolGLTest PRIVATE osgTrilinear::Headless
        osgTrilinear::Lattice osgTrilinear::Attachment osgTrilinearSceneSupport osgTrilinearTestSupport
        GTest::gtest_main)
    add_dependencies(osgTrilinearEditToolGLTest osgtrilinear_edit osgdb_serializers_osgtrilinear
        osgdb_deform)
    gtest_discover_tests(osgTrilinearEditToolGLTest DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV};${plugin_test_env}")
endif()

# Every ```bash command line of README.md, docs/*.md and plugins/README.md run against this
# build, and the docs' C++ programs compiled (tests/docs/run-doc-commands.sh; osgviewer under
# Xvfb). It needs the editor and the plugins. Not in an instrumented build: the docs' lines run
# OSG's uninstrumented tools, Xvfb and bash, which the sanitizer runtimes would have to be
# preloaded into; the Release pass of CI runs it.
if(OSGTRILINEAR_BUILD_APPS AND NOT tool_preload)
    add_test(NAME DocCommandLines
        COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docs/run-doc-commands.sh
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
    set_tests_properties(DocCommandLines PROPERTIES
        ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV};DOC_CXX=${CMAKE_CXX_COMPILER}" TIMEOUT 300)
endif()

# Blender's Lattice modifier against the nodekit (issue 32): scripts/blender-lattice-export.py
# run inside Blender on random lattices, the nodekit's bake against Blender's evaluated vertices.
# Registered only where Blender is found at configure time, so that a machine without it has no
# such test (rather than a skipped test counted as passing).
find_program(OSGTRILINEAR_BLENDER blender)
if(OSGTRILINEAR_BLENDER)
    add_executable(osgTrilinearBlenderLatticeCompare ../blender/BlenderLatticeCompare.cpp)
    target_link_libraries(osgTrilinearBlenderLatticeCompare PRIVATE osgTrilinear::osgTrilinear
        osgTrilinear::Headless
        osgTrilinearTestSupport)
    add_dependencies(osgTrilinearBlenderLatticeCompare osgdb_serializers_osgtrilinear)
    add_test(NAME BlenderLattice
        COMMAND sh ${PROJECT_SOURCE_DIR}/tests/blender/run.sh ${OSGTRILINEAR_BLENDER}
            ${PROJECT_SOURCE_DIR} $<TARGET_FILE:osgTrilinearBlenderLatticeCompare>
            ${CMAKE_CURRENT_BINARY_DIR}/blender-lattice)
    set_tests_properties(BlenderLattice PROPERTIES
        ENVIRONMENT "${OSGTRILINEAR_GLTEST_ENV};OSGTRILINEAR_HEADLESS=osmesa;${plugin_test_env}"
        TIMEOUT 300)
endif()
