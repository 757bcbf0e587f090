// SPDX-License-Identifier: MIT
// The cull side of application programs below a non-linear deformation (internal): which program
// the deformation's StateSet carries, the derived programs for programs set on StateSets below
// it, and the CPU fallback for programs that cannot be adapted.
//
// Programs below a deformation are never changed in the application's StateSets (its draw
// thread may be using them, and they may be drawn elsewhere undeformed): after the subgraph is
// culled, the state graph nodes the cull visitor made for them (owned by this cull visitor's
// render stage, so no draw thread reads them now) are pointed at copies of the StateSets that
// carry the derived program, and pointed back before the next traversal.
#pragma once

#include <osgTrilinear/DeformationNode>

#include <osg/Program>
#include <osg/StateSet>
#include <osg/Uniform>
#include <osg/observer_ptr>

#include <OpenThreads/Mutex>

#include <utility>
#include <vector>

namespace osgUtil
{
class CullVisitor;
class StateGraph;
} // namespace osgUtil

namespace osgTrilinear
{

/** What a deformation's StateSet holds of the program (one per pushed StateSet). */
struct ProgramSlot
{
    bool bound = false;
    osg::ref_ptr<const osg::Program> reaching; ///< the application's program it was bound for
    unsigned int reachingValue = 0;
    DeformationNode::EvaluationMode mode = DeformationNode::PRECISE;
    /// The grid's interpolation uniform on the StateSet and the OSGTRILINEAR_INTERPOLATION value
    /// set from it (-1: none), so the program is specialised to the grid it draws.
    osg::ref_ptr<const osg::Uniform> interpolation;
    int interpolationDefine = -1;
};

class ProgramBinding
{
public:
    /** True when the deformation must be drawn on the CPU: the program reaching it, or one found
     *  below it in an earlier frame, cannot be adapted (warned once per program). */
    bool needsCpu(osgUtil::CullVisitor& cv);

    /** On an outermost deformation's StateSet: the OSGTRILINEAR_DEFORM define and the program for
     *  the state reaching it (the default program where there is none, the application's own if
     *  it calls the nodekit's functions, else the derived one). */
    static void bind(osg::StateSet& stateSet, ProgramSlot& slot,
                     const osgUtil::StateGraph* reaching, DeformationNode::EvaluationMode mode,
                     const osg::State* state);

    /** Whether bind() would leave stateSet as it is (the grid's interpolation included: the
     *  uniform's value changes with the grid, the StateSet it is on stays). */
    static bool isBound(const osg::StateSet& stateSet, const ProgramSlot& slot,
                        const osgUtil::StateGraph* reaching, DeformationNode::EvaluationMode mode);

    /** Before the subgraph is culled below root (the deformation's state graph node). */
    void beginSubgraph(osgUtil::StateGraph& root);

    /** Whether endSubgraph() has anything to look at below a StateSet of the subgraph: an
     *  application program, or a texture on a unit of the deformation's grids. */
    static bool concerns(const osg::StateSet& stateSet);

    /** After: substitutes the derived programs; false when a program cannot be adapted, with the
     *  subgraph's render leaves of this frame removed (draw it on the CPU instead). */
    bool endSubgraph(osgUtil::StateGraph& root, DeformationNode::EvaluationMode mode,
                     const osg::State* state);

private:
    OpenThreads::Mutex _mutex;
    // What below could not be adapted: a StateSet and its program, or its texture on the grid's
    // unit. The CPU path stays while the StateSet still holds it.
    struct Blocking
    {
        osg::observer_ptr<const osg::StateSet> stateSet;
        osg::observer_ptr<const osg::StateAttribute> attribute;
        bool texture = false;
        /// The attribute's type where it is not a texture: a program or an ARB vertex program.
        osg::StateAttribute::Type type = osg::StateAttribute::PROGRAM;
    };
    std::vector<Blocking> _blocking;
};

} // namespace osgTrilinear
