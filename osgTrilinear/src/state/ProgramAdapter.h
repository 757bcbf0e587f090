// SPDX-License-Identifier: MIT
// Application programs below a non-linear deformation: the cache of the programs derived from
// them with their vertex shaders rewritten (state/ShaderRewrite.h), and the shared shaders
// (internal; the public entry is getDeformingProgram() in <osgTrilinear/Shaders>).
#pragma once

#include <osgTrilinear/DeformationNode>

#include <osg/Program>

#include <string>

namespace osgTrilinear
{

/**
 * The program to draw an application's program with below a non-linear deformation: the program
 * itself when its vertex shaders call the nodekit's functions, a derived program (cached per
 * program and mode; rebuilt when the program's shaders change), or null when it cannot be
 * adapted (reason says why) or when its derived program failed to compile or link in a context
 * (noticed when it was first applied there; until the program's shaders change).
 */
osg::Program* deformingProgram(const osg::Program& program, DeformationNode::EvaluationMode mode,
                               std::string* reason);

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
