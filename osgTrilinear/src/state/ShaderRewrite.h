// SPDX-License-Identifier: MIT
// The vertex-shader rewrite that makes a program written for plain OpenSceneGraph deform
// (internal; ProgramAdapter derives programs with it).
#pragma once

#include <osg/Program>

#include <string>

namespace osgTrilinear
{

/** The result of rewriting one vertex shader's source. */
struct ShaderRewrite
{
    bool ok = false;
    std::string source;       ///< the rewritten source (valid when ok)
    std::string reason;       ///< why it cannot be adapted (when !ok)
    bool definesMain = false; ///< the shader holds main()
    bool transforms = false;  ///< it uses a model-view(-projection) matrix or ftransform()
};

/**
 * Rewrites a vertex shader written for plain OpenSceneGraph so that, where the define
 * OSGTRILINEAR_DEFORM is set, its model-view, projection, model-view-projection and normal
 * matrices (gl_ and osg_ names) and ftransform() are the deformation's local affine map at the
 * vertex; elsewhere the text means what it meant. main() is renamed and called twice by a new
 * main() (see shaders/osgTrilinear_adapter.glsl). gl_Vertex is left alone.
 */
ShaderRewrite rewriteVertexShader(const std::string& source, const std::string& name);

/** True when one of the program's vertex shaders calls or is one of the nodekit's functions
 *  (addDeformationShaders(), the default program, a derived program). */
bool isDeformationAware(const osg::Program& program);

} // namespace osgTrilinear
