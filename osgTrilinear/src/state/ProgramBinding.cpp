// SPDX-License-Identifier: MIT
#include "state/ProgramBinding.h"

#include "Registry.h"

#include "Fnv1a.h"
#include "state/ProgramAdapter.h"
#include "state/ShaderRewrite.h"

#include <osgTrilinear/Shaders>

#include <osgUtil/CullVisitor>
#include <osgUtil/StateGraph>

#include <OpenThreads/ScopedLock>

#include <algorithm>
#include <functional>
#include <map>

namespace osgTrilinear
{

namespace
{

const unsigned int OverrideBits = osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;

// An ARB vertex program (osg::VertexProgram: osgFX's AnisotropicLighting, BumpMapping's ARB
// technique) replaces the vertex stage; a GLSL program bound with it wins, so the deformation
// cannot run beside it and the subgraph is deformed on the CPU.
const osg::StateAttribute* arbVertexProgram(const osg::StateSet& ss)
{
    return ss.getAttribute(osg::StateAttribute::VERTEXPROGRAM);
}

// The program the state graph's StateSets apply (OVERRIDE and PROTECTED as osg::State does);
// with vertexProgram, also the first ARB vertex program up the graph (nullptr where none).
const osg::StateSet::RefAttributePair*
reachingProgram(const osgUtil::StateGraph* sg, const osg::StateAttribute** vertexProgram = nullptr)
{
    thread_local std::vector<const osg::StateSet*> chain;
    chain.clear();
    for (; sg; sg = sg->_parent)
        if (const osg::StateSet* ss = sg->getStateSet())
        {
            chain.push_back(ss);
            if (vertexProgram && !*vertexProgram)
                *vertexProgram = arbVertexProgram(*ss);
        }
    const osg::StateSet::RefAttributePair* result = nullptr;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it)
        if (const osg::StateSet::RefAttributePair* p =
                (*it)->getAttributePair(osg::StateAttribute::PROGRAM))
            if (!result || !(result->second & osg::StateAttribute::OVERRIDE) ||
                (p->second & osg::StateAttribute::PROTECTED))
                result = p;
    return result && result->first.valid() ? result : nullptr;
}

const char* const ArbVertexProgramReason =
    "an ARB vertex program (osg::VertexProgram) takes the vertex stage, which a GLSL deformation "
    "cannot share";

const osg::Program* asProgram(const osg::StateSet::RefAttributePair* p)
{
    return p ? dynamic_cast<const osg::Program*>(p->first.get()) : nullptr;
}

// What a copy of a StateSet must agree on with its original to draw the same.
std::size_t fingerprint(const osg::StateSet& ss)
{
    Fnv1a h;
    auto mix = [&h](std::size_t v) { h.mix(v); };
    auto mixPtr = [&mix](const void* p) { mix(reinterpret_cast<std::size_t>(p)); };
    const std::hash<std::string> text;
    for (const auto& m : ss.getModeList())
        mix(m.first), mix(m.second);
    for (const auto& a : ss.getAttributeList())
        mix(a.first.first), mix(a.first.second), mixPtr(a.second.first.get()), mix(a.second.second);
    for (const auto& unit : ss.getTextureModeList())
    {
        mix(unit.size());
        for (const auto& m : unit)
            mix(m.first), mix(m.second);
    }
    for (const auto& unit : ss.getTextureAttributeList())
    {
        mix(unit.size());
        for (const auto& a : unit)
            mix(a.first.first), mixPtr(a.second.first.get()), mix(a.second.second);
    }
    for (const auto& u : ss.getUniformList())
        mix(text(u.first)), mixPtr(u.second.first.get()), mix(u.second.second);
    for (const auto& d : ss.getDefineList())
        mix(text(d.first)), mix(text(d.second.first)), mix(d.second.second);
    mix(std::size_t(ss.getRenderingHint())), mix(std::size_t(ss.getRenderBinMode()));
    mix(std::size_t(ss.getBinNumber())), mix(text(ss.getBinName()));
    mix(std::size_t(ss.getNestRenderBins()));
    return std::size_t(h.value);
}

// Copies of application StateSets with the derived program, per StateSet and mode. A copy is
// never changed once made (a draw thread may be using it): a changed original gets a new one.
struct Substitute
{
    osg::observer_ptr<const osg::StateSet> original;
    std::size_t fingerprint = 0;
    osg::ref_ptr<osg::StateSet> copy;
};

OpenThreads::Mutex& substituteMutex()
{
    return Registry::instance().programMutex();
}

// The StateSet to draw original with below a deformation; null when its program cannot be
// adapted (reason says why). A program that reads osg_ matrix uniforms the State of the context
// (state) does not set is warned about when its first substitute is made.
osg::StateSet* substituteFor(const osg::StateSet& original, const osg::Program& program,
                             unsigned int value, DeformationNode::EvaluationMode mode,
                             const osg::State* state, std::string& reason)
{
    osg::Program* derived = deformingProgram(program, mode, &reason);
    if (!derived)
        return nullptr;
    static std::map<std::pair<const osg::StateSet*, int>, Substitute> substitutes;
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(substituteMutex());
    Substitute& s = substitutes[std::make_pair(&original, int(mode))];
    const std::size_t print = fingerprint(original);
    if (s.original.get() != &original || s.fingerprint != print ||
        s.copy->getAttribute(osg::StateAttribute::PROGRAM) != derived)
    {
        for (auto it = substitutes.begin(); it != substitutes.end();)
            it = it->second.original.valid() || &it->second == &s ? std::next(it)
                                                                  : substitutes.erase(it);
        s.original = &original;
        s.fingerprint = print;
        s.copy = new osg::StateSet(original, osg::CopyOp::SHALLOW_COPY);
        s.copy->setName(original.getName());
        s.copy->setAttribute(derived, value);
        if (state)
            warnOsgMatrixUniformsUnset(program, *state);
    }
    return s.copy.get();
}

// Marks a deformation's state graph node whose subgraph holds substituted StateSets.
struct SubstitutedMark : public osg::Referenced
{
};

osg::Referenced* substitutedMark()
{
    static osg::ref_ptr<SubstitutedMark> mark = new SubstitutedMark;
    return mark.get();
}

// The nodekit's own StateSets (those a deformation pushes) carry uniforms of its prefix.
bool isNodekitStateSet(const osg::StateSet& ss)
{
    for (const auto& u : ss.getUniformList())
        if (u.first.compare(0, 13, "osgTrilinear_") == 0)
            return true;
    return false;
}

// A texture of the application's on a unit that carries the nodekit's grids.
const osg::StateAttribute* gridUnitTexture(const osg::StateSet& ss)
{
    const osg::StateSet::TextureAttributeList& units = ss.getTextureAttributeList();
    for (unsigned int unit : {getGridTextureUnit(), getInnerGridTextureUnit()})
        if (unit < units.size() && !units[unit].empty())
            if (const osg::StateAttribute* texture =
                    ss.getTextureAttribute(unit, osg::StateAttribute::TEXTURE))
                return isNodekitStateSet(ss) ? nullptr : texture;
    return nullptr;
}

const osg::StateAttribute* blockingAttribute(const osg::StateSet& ss, bool texture,
                                             osg::StateAttribute::Type type)
{
    return texture ? gridUnitTexture(ss) : ss.getAttribute(type);
}

void clearLeaves(osgUtil::StateGraph& sg)
{
    sg._leaves.clear();
    for (auto& child : sg._children)
        clearLeaves(*child.second);
}

} // namespace

bool ProgramBinding::concerns(const osg::StateSet& stateSet)
{
    return stateSet.getAttribute(osg::StateAttribute::PROGRAM) || gridUnitTexture(stateSet) ||
           arbVertexProgram(stateSet);
}

bool ProgramBinding::needsCpu(osgUtil::CullVisitor& cv)
{
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_mutex);
        // A program below that could not be adapted keeps the CPU path while it is there.
        _blocking.erase(std::remove_if(_blocking.begin(), _blocking.end(),
                                       [](const Blocking& b)
                                       {
                                           osg::ref_ptr<const osg::StateSet> ss;
                                           return !b.stateSet.lock(ss) || !b.attribute.valid() ||
                                                  blockingAttribute(*ss, b.texture, b.type) !=
                                                      b.attribute.get();
                                       }),
                        _blocking.end());
        if (!_blocking.empty())
            return true;
    }
    const osg::StateAttribute* vertexProgram = nullptr;
    const osg::Program* program =
        asProgram(reachingProgram(cv.getCurrentStateGraph(), &vertexProgram));
    if (vertexProgram)
    {
        warnProgramOnCpu(*vertexProgram, ArbVertexProgramReason);
        return true;
    }
    if (!program)
        return false;
    std::string reason;
    // Whether it can be adapted does not depend on the evaluation mode.
    if (deformingProgram(*program, DeformationNode::PRECISE, &reason))
        return false;
    warnProgramOnCpu(*program, reason);
    return true;
}

namespace
{

bool upToDate(const osg::StateSet& stateSet, const ProgramSlot& slot,
              const osg::StateSet::RefAttributePair* reaching, DeformationNode::EvaluationMode mode)
{
    const osg::Program* program = asProgram(reaching);
    const unsigned int value = reaching ? reaching->second : 0u;
    if (!slot.bound || slot.reaching.get() != program || slot.reachingValue != value ||
        slot.mode != mode)
        return false;
    // The same program; a derived one is rebuilt (a new object) when its shaders change.
    return !program || isDeformationAware(*program) ||
           stateSet.getAttribute(osg::StateAttribute::PROGRAM) ==
               deformingProgram(*program, mode, nullptr);
}

// The outer grid's interpolation as the shaders read it (osgTrilinear_interpolation, put on
// the StateSet with the grid's texture); -1 where there is none.
int interpolationOf(const ProgramSlot& slot)
{
    int value = -1;
    return slot.interpolation && slot.interpolation->get(value) ? value : -1;
}

// OSGTRILINEAR_INTERPOLATION from the grid's uniform: the evaluation files then compile only
// the grid's interpolation (osgTrilinear_precise.glsl), one program variant per interpolation
// the scene draws. The uniform is looked up here only (the cull checks the cached one).
void bindInterpolation(osg::StateSet& stateSet, ProgramSlot& slot)
{
    static const std::string uniformName = "osgTrilinear_interpolation";
    static const std::string defineName = "OSGTRILINEAR_INTERPOLATION";
    slot.interpolation = stateSet.getUniform(uniformName);
    const int value = interpolationOf(slot);
    if (value == slot.interpolationDefine)
        return;
    if (value < 0)
        stateSet.removeDefine(defineName);
    else
        stateSet.setDefine(defineName, std::to_string(value)); // 0 too: trilinear only
    slot.interpolationDefine = value;
}

} // namespace

bool ProgramBinding::isBound(const osg::StateSet& stateSet, const ProgramSlot& slot,
                             const osgUtil::StateGraph* reachingGraph,
                             DeformationNode::EvaluationMode mode)
{
    // The uniform object stays with the StateSet until the grid's texture is put on it again
    // (a new generation), which binds again.
    return interpolationOf(slot) == slot.interpolationDefine &&
           upToDate(stateSet, slot, reachingProgram(reachingGraph), mode);
}

void ProgramBinding::bind(osg::StateSet& stateSet, ProgramSlot& slot,
                          const osgUtil::StateGraph* reachingGraph,
                          DeformationNode::EvaluationMode mode, const osg::State* state)
{
    const osg::StateSet::RefAttributePair* reaching = reachingProgram(reachingGraph);
    const osg::Program* program = asProgram(reaching);
    const unsigned int value = reaching ? reaching->second : 0u;
    bindInterpolation(stateSet, slot);
    if (upToDate(stateSet, slot, reaching, mode))
        return;
    if (!slot.bound)
        stateSet.setDefine("OSGTRILINEAR_DEFORM");
    slot.bound = true;
    slot.reaching = program;
    slot.reachingValue = value;
    slot.mode = mode;
    if (!program)
    {
        stateSet.setAttributeAndModes(getDefaultProgram(mode));
        return;
    }
    if (state)
        warnOsgMatrixUniformsUnset(*program, *state);
    osg::Program* derived = deformingProgram(*program, mode, nullptr);
    if (!derived || derived == program)
    {
        // The application's program calls the nodekit's functions itself (or goes to the CPU).
        stateSet.removeAttribute(osg::StateAttribute::PROGRAM);
        return;
    }
    // Against an OVERRIDE above, the derived program must be PROTECTED, and overrides in turn.
    const unsigned int flags = (value & osg::StateAttribute::OVERRIDE) ? OverrideBits : 0u;
    stateSet.setAttribute(derived, osg::StateAttribute::ON | flags);
}

void ProgramBinding::beginSubgraph(osgUtil::StateGraph& root)
{
    if (root.getUserData() != substitutedMark())
        return;
    // The traversal must meet the application's StateSets (the cull visitor reads them on push
    // and the state graph's on pop).
    std::function<void(osgUtil::StateGraph&)> restore = [&restore](osgUtil::StateGraph& sg)
    {
        for (auto& child : sg._children)
        {
            if (child.second->getStateSet() != child.first)
                child.second->setStateSet(child.first);
            restore(*child.second);
        }
    };
    restore(root);
    root.setUserData(nullptr);
}

bool ProgramBinding::endSubgraph(osgUtil::StateGraph& root, DeformationNode::EvaluationMode mode,
                                 const osg::State* state)
{
    bool substituted = false;
    Blocking blocking;
    const osg::Object* named = nullptr;
    std::string reason;
    std::function<void(osgUtil::StateGraph&)> visit = [&](osgUtil::StateGraph& sg)
    {
        for (auto& child : sg._children)
        {
            if (named)
                return;
            const osg::StateSet* original = child.first;
            const osg::StateSet::RefAttributePair* pair =
                original->getAttributePair(osg::StateAttribute::PROGRAM);
            const osg::Program* program = asProgram(pair);
            if (const osg::StateAttribute* vp = arbVertexProgram(*original))
            {
                blocking = Blocking{original, vp, false, osg::StateAttribute::VERTEXPROGRAM};
                named = vp;
                reason = ArbVertexProgramReason;
                return;
            }
            if (const osg::StateAttribute* texture = gridUnitTexture(*original))
            {
                blocking = Blocking{original, texture, true};
                named = program ? static_cast<const osg::Object*>(program) : original;
                reason = "it uses texture unit " + std::to_string(getGridTextureUnit()) + " or " +
                         std::to_string(getInnerGridTextureUnit()) +
                         ", which carry the deformation's grids";
                return;
            }
            if (program && !isDeformationAware(*program))
            {
                osg::StateSet* copy =
                    substituteFor(*original, *program, pair->second, mode, state, reason);
                if (!copy)
                {
                    blocking = Blocking{original, program, false};
                    named = program;
                    return;
                }
                child.second->setStateSet(copy);
                substituted = true;
            }
            visit(*child.second);
        }
    };
    visit(root);
    root.setUserData(substituted ? substitutedMark() : nullptr);
    if (!named)
        return true;
    warnProgramOnCpu(*named, reason);
    clearLeaves(root);
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_mutex);
    _blocking.push_back(blocking);
    return false;
}

} // namespace osgTrilinear
