// SPDX-License-Identifier: MIT
#include "state/ProgramAdapter.h"

#include "state/ProgramVariant.h"
#include "state/ShaderRewrite.h"

#include "Registry.h"

#include <osgTrilinear/Shaders>

#include <osg/Notify>
#include <osg/Shader>
#include <osg/State>
#include <osg/observer_ptr>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <atomic>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace osgTrilinear
{

namespace
{

OpenThreads::Mutex& sharedShaderMutex()
{
    return Registry::instance().programMutex();
}

std::map<std::string, osg::ref_ptr<osg::Shader>>& sharedShaders()
{
    static std::map<std::string, osg::ref_ptr<osg::Shader>> shaders;
    return shaders;
}

osg::Shader* sharedShader(const std::string& file)
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(sharedShaderMutex());
    std::map<std::string, osg::ref_ptr<osg::Shader>>& shaders = sharedShaders();
    osg::ref_ptr<osg::Shader>& s = shaders[file];
    if (!s)
    {
        s = new osg::Shader(osg::Shader::VERTEX, getShaderSource(file));
        s->setName(file);
    }
    return s.get();
}

// The nodekit's deformation shaders for a mode, as addDeformationShaders() gives them (one set,
// shared by every derived program).
const osg::Program& deformationShaders(DeformationNode::EvaluationMode mode)
{
    static osg::ref_ptr<osg::Program> programs[2];
    const int index = mode == DeformationNode::HARDWARE ? 1 : 0;
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(Registry::instance().programMutex());
    if (!programs[index])
    {
        programs[index] = new osg::Program;
        addDeformationShaders(programs[index].get(), mode);
    }
    return *programs[index];
}

void addShadersOf(const osg::Program& from, osg::Program& to)
{
    for (unsigned int i = 0; i < from.getNumShaders(); ++i)
        to.addShader(const_cast<osg::Shader*>(from.getShader(i)));
}

// A derived program that notes when it cannot be used: OSG falls back to the fixed pipeline for
// a program that failed to compile or link (known only in the draw thread, when it is applied);
// the next cull sends the subgraph to the CPU path instead.
class DerivedProgram : public osg::Program
{
public:
    DerivedProgram(const osg::Program& original, const osg::CopyOp& copyop)
        : osg::Program(original, copyop)
    {
    }

    void apply(osg::State& state) const override
    {
        if (isCurrentVariant(*this, state))
            return;
        applyVariant(*this, state);
        // Not linked: OSG left no program object applied (the GPU path has GLSL).
        if (!state.getLastAppliedProgramObject() && getNumShaders() > 0)
            _failed = true;
    }

    bool failed() const { return _failed; }

private:
    mutable std::atomic<bool> _failed{false};
};

bool derivedProgramFailed(const osg::Program* derived)
{
    const DerivedProgram* d = dynamic_cast<const DerivedProgram*>(derived);
    return d && d->failed();
}

osg::ref_ptr<osg::Program> derive(const osg::Program& original,
                                  DeformationNode::EvaluationMode mode, std::string& reason)
{
    std::vector<const osg::Shader*> vertex;
    for (unsigned int i = 0; i < original.getNumShaders(); ++i)
    {
        const osg::Shader* s = original.getShader(i);
        if (!s)
            continue;
        switch (s->getType())
        {
        case osg::Shader::GEOMETRY:
            reason = "it has a geometry shader";
            return nullptr;
        case osg::Shader::TESSCONTROL:
        case osg::Shader::TESSEVALUATION:
            reason = "it has a tessellation stage";
            return nullptr;
        case osg::Shader::COMPUTE:
            reason = "it is a compute program";
            return nullptr;
        case osg::Shader::VERTEX:
            vertex.push_back(s);
            break;
        default:
            break;
        }
    }

    osg::ref_ptr<osg::Program> derived = new DerivedProgram(original, osg::CopyOp::SHALLOW_COPY);
    derived->setName(original.getName() + " (osgTrilinear)");
    if (vertex.empty())
    {
        // Fragment stages only: the fixed-function vertex stage they expect is what the default
        // program emulates.
        addShadersOf(*getDefaultProgram(mode), *derived);
        return derived;
    }

    std::vector<ShaderRewrite> rewrites;
    int mains = 0;
    bool transforms = false;
    for (const osg::Shader* s : vertex)
    {
        const std::string name = s->getName().empty() ? original.getName() : s->getName();
        rewrites.push_back(rewriteVertexShader(s->getShaderSource(), name));
        if (!rewrites.back().ok)
        {
            reason = rewrites.back().reason;
            return nullptr;
        }
        mains += rewrites.back().definesMain;
        transforms = transforms || rewrites.back().transforms;
    }
    if (mains != 1)
    {
        reason = mains ? "its vertex shaders define main() more than once"
                       : "none of its vertex shaders defines main()";
        return nullptr;
    }
    if (!transforms)
    {
        reason = "its vertex shader places vertices with inputs the nodekit does not know (no "
                 "gl_ModelViewMatrix, gl_ModelViewProjectionMatrix, ftransform() or their osg_ "
                 "uniforms)";
        return nullptr;
    }
    for (std::size_t i = 0; i < vertex.size(); ++i)
    {
        derived->removeShader(const_cast<osg::Shader*>(vertex[i]));
        osg::ref_ptr<osg::Shader> s = new osg::Shader(osg::Shader::VERTEX, rewrites[i].source);
        s->setName(vertex[i]->getName() + " (osgTrilinear)");
        derived->addShader(s.get());
    }
    addShadersOf(deformationShaders(mode), *derived);
    derived->addShader(sharedShader("osgTrilinear_adapter.glsl"));
    return derived;
}

// What a derived program was made from: the original's shaders and their sources.
struct DerivedEntry
{
    osg::observer_ptr<const osg::Program> original;
    std::vector<std::pair<osg::ref_ptr<const osg::Shader>, std::string>> shaders;
    osg::ref_ptr<osg::Program> derived;
    std::string reason;
};

bool sameShaders(const DerivedEntry& e, const osg::Program& p)
{
    if (e.shaders.size() != p.getNumShaders())
        return false;
    for (unsigned int i = 0; i < p.getNumShaders(); ++i)
        if (e.shaders[i].first.get() != p.getShader(i) ||
            (p.getShader(i) && e.shaders[i].second != p.getShader(i)->getShaderSource()))
            return false;
    return true;
}

OpenThreads::Mutex& derivedMutex()
{
    return Registry::instance().programMutex();
}

std::map<std::pair<const osg::Program*, int>, DerivedEntry>& derivedCache()
{
    static std::map<std::pair<const osg::Program*, int>, DerivedEntry> cache;
    return cache;
}

} // namespace

osg::Program* deformingProgram(const osg::Program& program, DeformationNode::EvaluationMode mode,
                               std::string* reason)
{
    if (isDeformationAware(program))
        return const_cast<osg::Program*>(&program);
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(derivedMutex());
    std::map<std::pair<const osg::Program*, int>, DerivedEntry>& cache = derivedCache();
    DerivedEntry& e = cache[std::make_pair(&program, int(mode))];
    if (e.original.get() != &program || !sameShaders(e, program))
    {
        // Entries of deleted programs go when their address is met again, or here.
        for (auto it = cache.begin(); it != cache.end();)
            it = it->second.original.valid() || &it->second == &e ? std::next(it) : cache.erase(it);
        e.original = &program;
        e.shaders.clear();
        for (unsigned int i = 0; i < program.getNumShaders(); ++i)
        {
            const osg::Shader* s = program.getShader(i);
            e.shaders.emplace_back(s, s ? s->getShaderSource() : std::string());
        }
        e.reason.clear();
        e.derived = derive(program, mode, e.reason);
        if (e.derived)
            OSG_INFO << "osgTrilinear: derived a deforming program from \"" << program.getName()
                     << "\"" << std::endl;
    }
    if (derivedProgramFailed(e.derived.get()))
    {
        if (reason)
            *reason = "its derived program failed to compile or link (OpenSceneGraph's log has "
                      "the GLSL errors)";
        return nullptr;
    }
    if (reason)
        *reason = e.reason;
    return e.derived.get();
}

void releaseDerivedPrograms(osg::State* state)
{
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(derivedMutex());
        for (auto& e : derivedCache())
            if (e.second.derived)
                e.second.derived->releaseGLObjects(state);
    }
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(sharedShaderMutex());
    for (auto& s : sharedShaders())
        s.second->releaseGLObjects(state);
}

void resizeDerivedPrograms(unsigned int maxSize)
{
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(derivedMutex());
        for (auto& e : derivedCache())
            if (e.second.derived)
                e.second.derived->resizeGLObjectBuffers(maxSize);
    }
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(sharedShaderMutex());
    for (auto& s : sharedShaders())
        s.second->resizeGLObjectBuffers(maxSize);
}

void warnOsgMatrixUniformsUnset(const osg::Program& program, const osg::State& state)
{
    if (state.getUseModelViewAndProjectionUniforms())
        return;
    // Each program is read once: whether it names a matrix uniform the State would set.
    if (!Registry::instance().firstNotice(&program, "osg_ matrix uniforms"))
        return;
    const char* const names[] = {"osg_ModelViewMatrix", "osg_ModelViewProjectionMatrix",
                                 "osg_ProjectionMatrix", "osg_NormalMatrix"};
    for (unsigned int i = 0; i < program.getNumShaders(); ++i)
        for (const char* name : names)
            if (program.getShader(i)->getShaderSource().find(name) != std::string::npos)
            {
                OSG_WARN << "osgTrilinear: the program \"" << program.getName() << "\" reads "
                         << name << ", which this context's osg::State does not set "
                         << "(setUseModelViewAndProjectionUniforms(true)): without a deformation "
                         << "it draws nothing; below one the deformation provides it" << std::endl;
                return;
            }
}

void warnProgramOnCpu(const osg::Object& object, const std::string& reason)
{
    if (!Registry::instance().firstNotice(&object, "on the CPU: " + reason))
        return;
    OSG_WARN << "osgTrilinear: the "
             << (dynamic_cast<const osg::Program*>(&object)                     ? "program"
                 : dynamic_cast<const osg::StateAttribute*>(&object) != nullptr ? "vertex program"
                                                                                : "StateSet")
             << " \"" << object.getName() << "\" cannot be adapted to a non-linear deformation ("
             << reason << "); its subgraph is deformed on the CPU" << std::endl;
}

} // namespace osgTrilinear
