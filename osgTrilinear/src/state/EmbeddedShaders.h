// SPDX-License-Identifier: MIT
// The shader files of shaders/, compiled into the library (internal).
#pragma once

namespace osgTrilinear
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

} // namespace embedded
} // namespace osgTrilinear
