// Application programs below a non-linear deformation: the vertex-shader rewrite that makes a
// program written for plain OpenSceneGraph deform, and the cache of the derived programs
// (internal; the public entry is getDeformingProgram() in <osgTrilinear/Shaders>).
#pragma once

#include <osgTrilinear/DeformationNode>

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

/**
 * The program to draw an application's program with below a non-linear deformation: the program
 * itself when its vertex shaders call the nodekit's functions, a derived program (cached per
 * program and mode; rebuilt when the program's shaders change), or null when it cannot be
 * adapted (reason says why) or when its derived program failed to compile or link in a context
 * (noticed when it was first applied there; until the program's shaders change).
 */
osg::Program* deformingProgram(const osg::Program& program, DeformationNode::EvaluationMode mode,
                               std::string* reason);

/** True when one of the program's vertex shaders calls or is one of the nodekit's functions
 *  (addDeformationShaders(), the default program, a derived program). */
bool isDeformationAware(const osg::Program& program);

/** Releases (or resizes) the GL objects of every derived program and of the shaders they share:
 *  derived programs live beyond the scene that used them, and a context created later under the
 *  same ID must not meet their stale names. */
void releaseDerivedPrograms(osg::State* state);
void resizeDerivedPrograms(unsigned int maxSize);

/** The same for the default programs (getDefaultProgram()): the StateSets that carry them are
 *  per path and view and go when no cull reaches them, so a deformation node whose paths are
 *  gone (hidden, culled away) would otherwise leave them with stale names for a later context
 *  under the same ID. */
void releaseDefaultPrograms(osg::State* state);
void resizeDefaultPrograms(unsigned int maxSize);

/** Warns once per program (or StateSet) and reason that its subgraph is deformed on the CPU. */
void warnProgramOnCpu(const osg::Object& object, const std::string& reason);

/** Warns once per program when it reads OSG's matrix uniforms (osg_ModelViewMatrix, ...) in a
 *  context whose osg::State does not set them (setUseModelViewAndProjectionUniforms()): without
 *  the deformation such a program draws nothing, below it the derived program provides them,
 *  so the application's mistake would show only where nothing deforms. */
void warnOsgMatrixUniformsUnset(const osg::Program& program, const osg::State& state);

} // namespace osgTrilinear
