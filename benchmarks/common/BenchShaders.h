// SPDX-License-Identifier: MIT
// The GLSL files of benchmarks/shaders/, compiled into the benchmark support library by
// cmake/EmbedShaders.cmake (as the nodekit embeds shaders/).
#pragma once

namespace benchsupport
{
namespace embedded
{

struct ShaderFile
{
    const char* name;
    const char* source;
};

extern const ShaderFile shaderFiles[];
extern const unsigned int shaderFileCount;

/** The source of the embedded file of that name (e.g. "bench_minimal.vert"); nullptr when
 *  there is none. */
const char* findShader(const char* name);

} // namespace embedded
} // namespace benchsupport
