// SPDX-License-Identifier: MIT
// The fixed-function state that reaches a non-linear deformation, and its shader defines for the
// default program (internal).
#pragma once

#include "state/FixedFunctionState.h"

#include <osg/Node>
#include <osg/StateSet>
#include <osgUtil/StateGraph>

namespace osgTrilinear
{

/** The fixed-function state that reaches a deformation node, as the default program's defines. */
struct ReachingState
{
    FixedFunctionDefines defines;
    bool program = false; ///< an osg::Program of the application's reaches the node

    bool operator==(const ReachingState& o) const
    {
        return program == o.program && defines == o.defines;
    }
};

/** The state resolved from the StateSets the cull visitor has pushed (OVERRIDE and PROTECTED as
 *  osg::State applies them). */
ReachingState resolveReachingState(const osgUtil::StateGraph* stateGraph);

/** Sets the default program's defines (and GL_VERTEX_PROGRAM_TWO_SIDE, GL_COLOR_SUM,
 *  GL_VERTEX_PROGRAM_POINT_SIZE) for a state. */
void applyReachingStateDefines(osg::StateSet& stateSet, const ReachingState& state);

/** An integer-valued define; 0 sets it OFF (left out of the shader). */
void setDefineValue(osg::StateSet& stateSet, const char* name, int value, unsigned int flags = 0);

} // namespace osgTrilinear
