// The fixed-function lighting state that reaches a non-linear deformation, and its shader
// defines for the default program (internal).
#pragma once

#include <osg/Node>
#include <osg/StateSet>
#include <osgUtil/StateGraph>

namespace osgTrilinear
{

/** The fixed-function lighting state that reaches a deformation node. */
struct LightingState
{
    bool enabled = false;
    int mask = 0;      ///< bit i: GL_LIGHTi on
    int colorMode = 0; ///< 0 off, 1 ambient+diffuse, 2 ambient, 3 diffuse, 4 emission, 5 specular
    bool localViewer = false;
    bool twoSided = false;
    bool separateSpecular = false;
    bool program = false; ///< an osg::Program of the application's reaches the node

    bool operator==(const LightingState& o) const
    {
        return enabled == o.enabled && mask == o.mask && colorMode == o.colorMode &&
               localViewer == o.localViewer && twoSided == o.twoSided &&
               separateSpecular == o.separateSpecular && program == o.program;
    }
};

/** The state resolved from the StateSets the cull visitor has pushed (OVERRIDE and PROTECTED as
 *  osg::State applies them). */
LightingState resolveLighting(const osgUtil::StateGraph* stateGraph);

/** Sets the default program's defines (and GL_VERTEX_PROGRAM_TWO_SIDE, GL_COLOR_SUM) for a state.
 */
void applyLightingDefines(osg::StateSet& stateSet, const LightingState& lighting);

/** Mirrors the lighting modes, materials and light models of every StateSet in the subgraph into
 *  the default program's defines on the same StateSets, with the same OVERRIDE/PROTECTED bits:
 *  defines inherit down the graph like modes, so each drawable sees the state that applies to it.
 */
void mirrorLightingState(osg::Node& subgraph);

/** An integer-valued define; 0 sets it OFF (left out of the shader). */
void setDefineValue(osg::StateSet& stateSet, const char* name, int value, unsigned int flags = 0);

} // namespace osgTrilinear
