# SPDX-License-Identifier: MIT
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OSGTRILINEAR_BUILD_FUZZERS needs clang (libFuzzer)")
endif()
# The wrappers are linked in (their objects, the same as the plugin's), so libFuzzer sees their
# coverage; osgDB's own .osgt/.osgb reader (osgdb_osg) is loaded as a plugin.
add_executable(osgTrilinearSerializerFuzzer SerializerFuzzer.cpp
    $<TARGET_OBJECTS:osgTrilinearSerializers>)
target_link_libraries(osgTrilinearSerializerFuzzer PRIVATE osgTrilinear::osgTrilinear osgTrilinear::Attachment
    osgTrilinear::Lattice)
target_compile_options(osgTrilinearSerializerFuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(osgTrilinearSerializerFuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
