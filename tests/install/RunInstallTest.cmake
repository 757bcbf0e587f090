# SPDX-License-Identifier: MIT
# Installs a build tree into a fresh prefix, then configures, builds and runs the outside
# project of project/ against that prefix only. Run with cmake -P and:
#   BUILD_DIR  the osgTrilinear build tree to install
#   WORK_DIR   a scratch folder (wiped first)
#   GENERATOR  the CMake generator for the outside project
#   CXX_COMPILER, CXX_FLAGS, EXE_LINKER_FLAGS, BUILD_TYPE  forwarded so that an instrumented
#              (sanitizer) build links the same way
cmake_minimum_required(VERSION 3.25)

foreach(var BUILD_DIR WORK_DIR GENERATOR)
    if(NOT DEFINED ${var})
        message(FATAL_ERROR "RunInstallTest.cmake: ${var} is not set")
    endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(project_build ${WORK_DIR}/project-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run step)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    message(STATUS "${step}:\n${out}${err}")
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "${step} failed (${rc})")
    endif()
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# Only the prefix may provide the package: no package registry, no build tree.
run("configure" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/project -B ${project_build}
    -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")

file(STRINGS ${project_build}/CMakeCache.txt dir_line REGEX "^osgTrilinear_DIR:")
string(REGEX REPLACE "^[^=]*=" "" found_dir "${dir_line}")
file(REAL_PATH "${found_dir}" found_dir)
file(REAL_PATH "${prefix}" real_prefix)
string(FIND "${found_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
    message(FATAL_ERROR "osgTrilinear was found in '${found_dir}', not in the install prefix")
endif()

run("build" ${CMAKE_COMMAND} --build ${project_build})

# The executables must run against the installed libraries, not the build tree's.
foreach(name osgtrilinear_install_math osgtrilinear_install_headless osgtrilinear_install_parts)
    file(GLOB other ${project_build}/${name} ${project_build}/*/${name})
    run("run ${name}" ${other})
endforeach()
file(GLOB exe ${project_build}/osgtrilinear_install_check ${project_build}/*/osgtrilinear_install_check)
# It saves and reads a node: the installed nodekit must find its installed plugin on its own.
run("run" ${CMAKE_COMMAND} -E env --unset=OSG_LIBRARY_PATH --unset=LD_LIBRARY_PATH ${exe})
execute_process(COMMAND ldd ${exe} OUTPUT_VARIABLE ldd_out ERROR_QUIET)
string(REGEX MATCH "libosgTrilinear[^\n]*" lib_line "${ldd_out}")
message(STATUS "resolved: ${lib_line}")
if(lib_line AND NOT lib_line MATCHES "${real_prefix}|${prefix}")
    message(FATAL_ERROR "the outside project loaded ${lib_line}, not the installed library")
endif()

# The same programs built with pkg-config alone (the .pc files of the prefix, found from their
# own folder), as a Makefile user builds them: they must link and run against the prefix too.
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
    message(FATAL_ERROR "pkg-config is missing: the install's .pc files cannot be checked")
endif()
file(GLOB pc_dir ${prefix}/lib*/pkgconfig ${prefix}/lib/*/pkgconfig)
if(NOT pc_dir)
    message(FATAL_ERROR "the install has no pkgconfig folder")
endif()
set(ENV{PKG_CONFIG_PATH} "${pc_dir}")
set(ENV{PKG_CONFIG_LIBDIR} "${pc_dir}:/usr/lib/x86_64-linux-gnu/pkgconfig:/usr/lib/pkgconfig:/usr/share/pkgconfig")
execute_process(COMMAND ${PKG_CONFIG} --modversion osgTrilinear OUTPUT_VARIABLE pc_version
    OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
separate_arguments(extra_flags UNIX_COMMAND "${CXX_FLAGS} ${EXE_LINKER_FLAGS}")
get_filename_component(pc_libdir "${pc_dir}" DIRECTORY)
foreach(entry "main.cpp=osgTrilinear" "headless.cpp=osgTrilinearHeadless osgTrilinear"
        "parts.cpp=osgTrilinearLattice osgTrilinearAttachment")
    string(REPLACE "=" ";" entry "${entry}")
    list(GET entry 0 source)
    list(GET entry 1 modules)
    separate_arguments(modules UNIX_COMMAND "${modules}")
    execute_process(COMMAND ${PKG_CONFIG} --cflags --libs ${modules}
        OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "pkg-config ${modules}: ${err}")
    endif()
    separate_arguments(flags UNIX_COMMAND "${flags}")
    set(exe ${WORK_DIR}/pc_${source}.bin)
    run("pkg-config build of ${source}" ${CXX_COMPILER} ${extra_flags} -o ${exe}
        "-DEXPECTED_VERSION=\"${pc_version}\"" ${CMAKE_CURRENT_LIST_DIR}/project/${source} ${flags}
        "-Wl,-rpath,${pc_libdir}")
    run("run the pkg-config build of ${source}" ${CMAKE_COMMAND} -E env --unset=OSG_LIBRARY_PATH
        --unset=LD_LIBRARY_PATH ${exe})
endforeach()
file(READ ${CMAKE_CURRENT_LIST_DIR}/../../CMakeLists.txt top)
string(REGEX MATCH "project\\(osgTrilinear VERSION ([0-9.]+)" _ "${top}")
if(NOT pc_version STREQUAL CMAKE_MATCH_1)
    message(FATAL_ERROR "pkg-config says version '${pc_version}', the project '${CMAKE_MATCH_1}'")
endif()
