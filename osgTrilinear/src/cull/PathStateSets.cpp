// SPDX-License-Identifier: MIT
#include "cull/PathStateSets.h"

#include <osgTrilinear/Shaders>

#include "cull/DeformedDepth.h"
#include "cull/InnerStage.h"
#include "state/ReachingState.h"

#include <osgUtil/CullVisitor>

#include <atomic>

namespace osgTrilinear
{

namespace
{

std::atomic<unsigned int> g_normalMethodEpoch{0};

// Uniform::set() marks a uniform modified, and the draw applies it again: only on change.
template <typename T> void setIfChanged(osg::Uniform& uniform, const T& value)
{
    T current;
    if (!uniform.get(current) || !(current == value))
        uniform.set(value);
}

const char* const InnerDefine = "OSGTRILINEAR_INNER";

osg::StateSet* newDynamicStateSet()
{
    osg::StateSet* ss = new osg::StateSet;
    // DYNAMIC: the viewer's threading models hold the next frame back until these are drawn.
    ss->setDataVariance(osg::Object::DYNAMIC);
    return ss;
}

} // namespace

unsigned int normalMethodEpoch()
{
    return g_normalMethodEpoch.load(std::memory_order_relaxed);
}

void bumpNormalMethodEpoch()
{
    ++g_normalMethodEpoch;
}

DeformationNode::NormalMethod resolveNormalMethod(const osg::NodePath& path)
{
    for (auto it = path.rbegin(); it != path.rend(); ++it)
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(*it))
            if (d->getNormalMethod() != DeformationNode::INHERIT_NORMAL_METHOD)
                return d->getNormalMethod();
    return DeformationNode::DIRECT;
}

namespace
{

// The define of a StateSet is set when the path's normal method or the StateSet is new (stamp:
// the epoch it is set for).
void updateNormalMethod(DeformationPath& entry, osg::StateSet& stateSet, unsigned int& stamp)
{
    const unsigned int epoch = normalMethodEpoch();
    if (stamp == epoch)
        return;
    stamp = epoch;
    setDefineValue(stateSet, "OSGTRILINEAR_NORMAL_METHOD", entry.normalMethod());
}

unsigned int frameNumberOf(const osgUtil::CullVisitor& cv)
{
    return cv.getFrameStamp() ? cv.getFrameStamp()->getFrameNumber() : 0u;
}

} // namespace

osg::StateSet* outermostStateSet(DeformationPath& entry, const GridTexture& outer,
                                 DeformationNode::EvaluationMode mode, osgUtil::CullVisitor& cv,
                                 const FrameMark& frame, PathDefines& below)
{
    DeformationPath::View& view = entry.view(viewKey(cv), frame);
    const unsigned int number = frameNumberOf(cv);
    // Drawables right below this node evaluate the identity inner stage when nested paths
    // exist below it too: the define then does not change between them and the nested ones,
    // so the draw does not select a program variant per object.
    const bool nested = cv.getFrameStamp() && entry.nestedBelow(number);
    below.inner = nested ? 1 : 0;
    const unsigned int epoch = normalMethodEpoch();
    const osgUtil::StateGraph* reaching = cv.getCurrentStateGraph();
    const ReachingState reachingState = resolveReachingState(reaching);

    DeformationPath::ViewSlot* v = &view.slots.current();
    const bool upToDate = v->stateSet && v->outerGeneration == outer.getGeneration() &&
                          nested == v->hasNested && v->normalMethodStamp == epoch &&
                          v->reachingSet && reachingState == v->reaching &&
                          ProgramBinding::isBound(*v->stateSet, v->program, reaching, mode);
    if (!upToDate)
    {
        v = &view.slots.toChange(number);
        if (!v->stateSet)
        {
            v->stateSet = newDynamicStateSet();
            v->stateSet->addUniform(
                new osg::Uniform("osgTrilinear_grid", int(getGridTextureUnit())));
            v->outerModelView =
                new osg::Uniform(osg::Uniform::FLOAT_MAT4, "osgTrilinear_outerModelView");
            v->outerModelView->setDataVariance(osg::Object::DYNAMIC);
            v->stateSet->addUniform(v->outerModelView.get());
            v->stateSet->addUniform(identityInnerCuboid());
        }
        osg::StateSet& ss = *v->stateSet;
        if (v->outerGeneration != outer.getGeneration())
        {
            outer.addTo(ss, getGridTextureUnit());
            v->outerGeneration = outer.getGeneration();
        }
        if (nested != v->hasNested)
        {
            if (nested)
                ss.setDefine(InnerDefine, "1");
            else
                ss.removeDefine(InnerDefine);
            v->hasNested = nested;
        }
        updateNormalMethod(entry, ss, v->normalMethodStamp);
        if (!v->reachingSet || !(reachingState == v->reaching))
        {
            applyReachingStateDefines(ss, reachingState);
            v->reaching = reachingState;
            v->reachingSet = true;
        }
        // The default program, the application's own or one derived from it.
        ProgramBinding::bind(ss, v->program, reaching, mode, cv.getState());
    }
    // The outer grid's points are relative to its point origin: the translation to it goes into
    // the model-view matrix in double, so that what reaches the GPU stays small.
    const osg::Vec3d origin(outer.getPointOrigin().x, outer.getPointOrigin().y,
                            outer.getPointOrigin().z);
    setIfChanged(*v->outerModelView,
                 osg::Matrixf(osg::Matrixd::translate(origin) * *cv.getModelViewMatrix()));
    view.slots.pushed(number);
    below.normalMethod = entry.normalMethod();
    return v->stateSet.get();
}

namespace
{

// Sets (value != 0) or removes a define, when what is set differs.
void setOwnDefine(osg::StateSet& ss, const char* name, int value, int& current)
{
    if (value == current)
        return;
    if (value)
        setDefineValue(ss, name, value);
    else
        ss.removeDefine(name);
    current = value;
}

} // namespace

namespace
{

// The inner stage into a nested StateSet: the cuboid's uniform, or the grid's texture.
void bindInnerStage(DeformationPath& entry, osg::StateSet& ss)
{
    if (entry.kind() == DeformationPath::INNER_CUBOID)
    {
        ss.removeTextureAttribute(getInnerGridTextureUnit(), osg::StateAttribute::TEXTURE);
        ss.removeUniform("osgTrilinear_innerGrid");
        ss.addUniform(entry.cuboid());
    }
    else if (entry.kind() == DeformationPath::INNER_GRID)
    {
        ss.removeUniform(InnerCuboidUniform);
        entry.innerTexture()->addTo(ss, getInnerGridTextureUnit());
        ss.addUniform(new osg::Uniform("osgTrilinear_innerGrid", int(getInnerGridTextureUnit())));
    }
}

} // namespace

osg::StateSet* nestedStateSet(const std::shared_ptr<DeformationPath>& path,
                              const osgUtil::CullVisitor& cv, const PathDefines& above,
                              PathDefines& below)
{
    DeformationPath& entry = *path;
    const unsigned int frame = frameNumberOf(cv);
    // A nested StateSet holds only what differs from the StateSets above it: the per-object
    // state stays one uniform, and the draw meets no define change between objects.
    // What this path sets of its own is what differs from above; either way, below it the
    // defines have its values.
    below.normalMethod = entry.normalMethod();
    below.inner = entry.kind() == DeformationPath::INNER_GRID ? 2 : 1;
    const int ownNormal = below.normalMethod == above.normalMethod ? 0 : below.normalMethod;
    const int ownInner = below.inner == above.inner ? 0 : below.inner;

    DeformationPath::Nested* slot = &entry.nested().current();
    if (!slot->stateSet || slot->boundInnerVersion != entry.innerVersion() ||
        slot->ownNormalDefine != ownNormal || slot->ownInnerDefine != ownInner)
    {
        // A change: written into the current StateSet only when no draw may still read it (it
        // was not pushed in this frame or the one before), else into the other of the pair.
        slot = &entry.nested().toChange(frame);
        if (!slot->stateSet)
        {
            slot->stateSet = newDynamicStateSet();
            markNestedStateSet(*slot->stateSet, path); // (for the depths of the leaves below)
            slot->ownInnerDefine = slot->ownNormalDefine = 0;
            slot->boundInnerVersion = ~0u;
        }
        osg::StateSet& ss = *slot->stateSet;
        if (slot->boundInnerVersion != entry.innerVersion())
        {
            bindInnerStage(entry, ss);
            slot->boundInnerVersion = entry.innerVersion();
        }
        setOwnDefine(ss, "OSGTRILINEAR_NORMAL_METHOD", ownNormal, slot->ownNormalDefine);
        setOwnDefine(ss, InnerDefine, ownInner, slot->ownInnerDefine);
    }
    entry.nested().pushed(frame);
    return slot->stateSet.get();
}

} // namespace osgTrilinear
