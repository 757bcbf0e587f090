# SPDX-License-Identifier: MIT
# Embeds GLSL files into a C++ source as raw string literals, so that a program carries its
# shaders and they stay reviewable as real files.
#
# As a module (include(${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake)):
# osgtrilinear_embed_shaders(<output.cpp> HEADER <h> NAMESPACE <a::b> FILES <glsl...>) adds the
# custom command that writes <output.cpp>.
# As a script (cmake -DOUTPUT=<file.cpp> -DSHADERS=<a;b> [-DHEADER=<h>] [-DNAMESPACE=<a::b>]
# -P EmbedShaders.cmake): writes it. HEADER (default EmbeddedShaders.h, the library's)
# declares, in NAMESPACE (default osgTrilinear::embedded), struct ShaderFile { const char* name;
# const char* source; } and the two definitions written here: shaderFiles[] and shaderFileCount.
if(NOT CMAKE_SCRIPT_MODE_FILE)
    set(OSGTRILINEAR_EMBED_SHADERS_SCRIPT ${CMAKE_CURRENT_LIST_FILE})
    function(osgtrilinear_embed_shaders output)
        cmake_parse_arguments(EMBED "" "HEADER;NAMESPACE" "FILES" ${ARGN})
        add_custom_command(OUTPUT ${output}
            COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} "-DSHADERS=${EMBED_FILES}"
                    -DHEADER=${EMBED_HEADER} -DNAMESPACE=${EMBED_NAMESPACE}
                    -P ${OSGTRILINEAR_EMBED_SHADERS_SCRIPT}
            DEPENDS ${EMBED_FILES} ${OSGTRILINEAR_EMBED_SHADERS_SCRIPT}
            COMMENT "Embedding the GLSL shaders of ${EMBED_NAMESPACE}"
            VERBATIM)
    endfunction()
    return()
endif()

if(NOT HEADER)
    set(HEADER EmbeddedShaders.h)
endif()
if(NOT NAMESPACE)
    set(NAMESPACE osgTrilinear::embedded)
endif()
string(REPLACE "::" ";" namespaces "${NAMESPACE}")
set(content "// Generated from GLSL files by cmake/EmbedShaders.cmake: do not edit.\n")
string(APPEND content "#include \"${HEADER}\"\n\n")
foreach(name IN LISTS namespaces)
    string(APPEND content "namespace ${name}\n{\n")
endforeach()
string(APPEND content "\nconst ShaderFile shaderFiles[] = {\n")
set(count 0)
foreach(file IN LISTS SHADERS)
    get_filename_component(name "${file}" NAME)
    file(READ "${file}" source)
    string(FIND "${source}" ")osgt_glsl\"" clash)
    if(NOT clash EQUAL -1)
        message(FATAL_ERROR "${file} contains the raw string delimiter")
    endif()
    string(APPEND content "    {\"${name}\", R\"osgt_glsl(${source})osgt_glsl\"},\n")
    math(EXPR count "${count} + 1")
endforeach()
string(APPEND content "};\n\nconst unsigned int shaderFileCount = ${count};\n\n")
list(REVERSE namespaces)
foreach(name IN LISTS namespaces)
    string(APPEND content "} // namespace ${name}\n")
endforeach()
file(WRITE "${OUTPUT}.tmp" "${content}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
