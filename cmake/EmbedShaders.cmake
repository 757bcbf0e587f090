# Writes a C++ source that holds the GLSL files given in SHADERS (a ;-list) as raw string
# literals, so that a program carries its shaders and they stay reviewable as real files.
# Usage: cmake -DOUTPUT=<file.cpp> -DSHADERS=<a;b> [-DHEADER=<h>] [-DNAMESPACE=<a::b>]
#        -P EmbedShaders.cmake
# HEADER (default EmbeddedShaders.h, the library's) declares, in NAMESPACE (default
# osgTrilinear::embedded), struct ShaderFile { const char* name; const char* source; } and
# the two definitions written here: shaderFiles[] and shaderFileCount.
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
