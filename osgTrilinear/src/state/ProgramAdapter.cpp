#include "state/ProgramAdapter.h"

#include "Registry.h"

#include <osgTrilinear/Shaders>

#include <osg/Notify>
#include <osg/Shader>
#include <osg/State>
#include <osg/observer_ptr>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <atomic>
#include <cctype>
#include <cstring>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace osgTrilinear
{

namespace
{

// The matrices a derived shader substitutes: the name an application's shader uses, the name it
// is renamed to (no OpenSceneGraph built-in name may occur in it, since osg::State renames
// those by plain substring replacement when it compiles), the nodekit's per-vertex value, and
// the accessor other vertex shaders of the program reach it through.
struct Substitution
{
    const char* name;
    const char* renamed;
    const char* global;
    const char* accessor;
    bool transforms; ///< places vertices (a model-view or model-view-projection matrix)
};

const Substitution Substitutions[] = {
    {"gl_ModelViewMatrix", "osgTrilinear_glMV", "osgTrilinear_mv", "osgTrilinear_currentMV()",
     true},
    {"osg_ModelViewMatrix", "osgTrilinear_osgMV", "osgTrilinear_mv", "osgTrilinear_currentMV()",
     true},
    {"gl_ModelViewProjectionMatrix", "osgTrilinear_glMVP", "osgTrilinear_mvp",
     "osgTrilinear_currentMVP()", true},
    {"osg_ModelViewProjectionMatrix", "osgTrilinear_osgMVP", "osgTrilinear_mvp",
     "osgTrilinear_currentMVP()", true},
    {"gl_ProjectionMatrix", "osgTrilinear_glP", "osgTrilinear_p", "osgTrilinear_currentP()", false},
    {"osg_ProjectionMatrix", "osgTrilinear_osgP", "osgTrilinear_p", "osgTrilinear_currentP()",
     false},
    {"gl_NormalMatrix", "osgTrilinear_glNM", "osgTrilinear_nm", "osgTrilinear_currentNM()", false},
    {"osg_NormalMatrix", "osgTrilinear_osgNM", "osgTrilinear_nm", "osgTrilinear_currentNM()",
     false},
};

// Built-in matrices the derived shader does not provide: a shader using them is not adapted.
const char* const Unsupported[] = {
    "gl_ModelViewMatrix",  "gl_ModelViewProjectionMatrix",  "gl_ProjectionMatrix",
    "osg_ModelViewMatrix", "osg_ModelViewProjectionMatrix", "osg_ProjectionMatrix"};

bool identStart(char c)
{
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}

bool identChar(char c)
{
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

bool startsWith(const std::string& s, const char* prefix)
{
    return s.compare(0, std::char_traits<char>::length(prefix), prefix) == 0;
}

// Where the nodekit's declarations go: after the #version line (or osgText's $OSG_GLSL_VERSION)
// and the #extension lines, outside any conditional block, before the first line of code.
std::string::size_type insertionPoint(const std::string& src)
{
    std::string::size_type at = 0, pos = 0;
    int depth = 0;
    bool pending = false, inComment = false;
    while (pos < src.size())
    {
        std::string::size_type eol = src.find('\n', pos);
        const std::string::size_type next = eol == std::string::npos ? src.size() : eol + 1;
        std::string line = src.substr(pos, next - pos);
        const std::string::size_type first = line.find_first_not_of(" \t\r\n");
        line = first == std::string::npos ? std::string() : line.substr(first);
        pos = next;
        if (inComment)
        {
            if (line.find("*/") != std::string::npos)
                inComment = false;
        }
        else if (line.empty() || startsWith(line, "//"))
        {
        }
        else if (startsWith(line, "/*"))
            inComment = line.find("*/") == std::string::npos;
        else if (startsWith(line, "#version") || startsWith(line, "$OSG_GLSL_VERSION") ||
                 startsWith(line, "#extension"))
            pending = true;
        else if (startsWith(line, "#if"))
            ++depth;
        else if (startsWith(line, "#endif"))
            --depth;
        else if (line[0] != '#')
            break; // code (or osgText's other $OSG_ placeholders): the declarations go before it
        if (pending && depth == 0)
        {
            at = pos;
            pending = false;
        }
    }
    return at;
}

// Renames the substituted names, ftransform and main, token by token (comments and #pragma
// lines are copied as they are).
struct Renamer
{
    ShaderRewrite& result;
    std::set<const Substitution*> used;
    bool usesFtransform = false;
    bool declaring = false; // after mat4 / mat3, until the declaration's end or an initialiser

    std::string operator()(const std::string& src)
    {
        std::string out;
        out.reserve(src.size() + src.size() / 8);
        std::string previous; // the previous token
        bool lineStart = true, pragma = false;
        std::string::size_type i = 0;
        const std::string::size_type n = src.size();
        while (i < n)
        {
            const char c = src[i];
            if (c == '/' && i + 1 < n && (src[i + 1] == '/' || src[i + 1] == '*'))
            {
                const bool line = src[i + 1] == '/';
                std::string::size_type end = line ? src.find('\n', i) : src.find("*/", i + 2);
                end = end == std::string::npos ? n : (line ? end : end + 2);
                out.append(src, i, end - i);
                i = end;
                continue;
            }
            if (c == '\n')
            {
                lineStart = true;
                pragma = false;
                out += c;
                ++i;
                continue;
            }
            if (c == '#' && lineStart)
            {
                std::string::size_type j = i + 1;
                while (j < n && (src[j] == ' ' || src[j] == '\t'))
                    ++j;
                pragma = src.compare(j, 6, "pragma") == 0;
            }
            if (!std::isspace(static_cast<unsigned char>(c)))
                lineStart = false;
            if (!identStart(c) || (i > 0 && identChar(src[i - 1])))
            {
                if (std::strchr(";(){}=", c))
                    declaring = false;
                out += c;
                if (!std::isspace(static_cast<unsigned char>(c)))
                    previous.assign(1, c);
                ++i;
                continue;
            }
            std::string::size_type j = i;
            while (j < n && identChar(src[j]))
                ++j;
            const std::string token = src.substr(i, j - i);
            i = j;
            out += pragma ? token : rename(token, previous, src, j);
            if (token == "mat4" || token == "mat3")
                declaring = true;
            previous = token;
        }
        return out;
    }

    std::string rename(const std::string& token, const std::string& previous,
                       const std::string& src, std::string::size_type after)
    {
        if (!startsWith(token, "gl_") && !startsWith(token, "osg_") && token != "ftransform" &&
            token != "main")
            return token;
        for (const Substitution& s : Substitutions)
            if (token == s.name)
            {
                // A declaration of an osg_ uniform stays (also in a list: "mat4 a, b;"): the
                // renamed name is a macro.
                if (declaring && (previous == "mat4" || previous == "mat3" || previous == ","))
                    return token;
                used.insert(&s);
                result.transforms = result.transforms || s.transforms;
                return s.renamed;
            }
        for (const char* u : Unsupported)
            if (startsWith(token, u))
            {
                if (result.reason.empty())
                    result.reason = "its vertex shader uses " + token +
                                    ", which the nodekit does not provide below a deformation";
                return token;
            }
        if (token == "ftransform")
        {
            usesFtransform = true;
            result.transforms = true;
            return "osgTrilinear_fixedTransform";
        }
        if (token == "main")
        {
            std::string::size_type k = src.find_first_not_of(" \t\r\n", after);
            if (k != std::string::npos && src[k] == '(' && previous == "void")
                result.definesMain = true;
            return "osgTrilinear_userMain";
        }
        return token;
    }
};

const char* const MainWrapper = R"(
// osgTrilinear: below a deformation the shader's main() runs twice, a probe that finds the point
// it transforms, then with the deformation's local affine map at that point.
#ifdef OSGTRILINEAR_DEFORM
void osgTrilinear_probeMatrices(out mat4 modelView, out mat4 projection, out mat4 modelViewProjection,
                                out mat3 normalMatrix);
void osgTrilinear_deformedMatrices(vec4 probe, out mat4 modelView, out mat4 projection,
                                   out mat4 modelViewProjection, out mat3 normalMatrix);
mat4 osgTrilinear_currentMV() { return osgTrilinear_mv; }
mat4 osgTrilinear_currentMVP() { return osgTrilinear_mvp; }
mat4 osgTrilinear_currentP() { return osgTrilinear_p; }
mat3 osgTrilinear_currentNM() { return osgTrilinear_nm; }
void main()
{
    osgTrilinear_probeMatrices(osgTrilinear_mv, osgTrilinear_p, osgTrilinear_mvp, osgTrilinear_nm);
    osgTrilinear_userMain();
    osgTrilinear_deformedMatrices(gl_Position, osgTrilinear_mv, osgTrilinear_p, osgTrilinear_mvp,
                                  osgTrilinear_nm);
    osgTrilinear_userMain();
}
#else
void main()
{
    osgTrilinear_userMain();
}
#endif
)";

} // namespace

ShaderRewrite rewriteVertexShader(const std::string& source, const std::string& name)
{
    ShaderRewrite result;
    if (source.empty())
    {
        result.reason = "its vertex shader \"" + name + "\" has no source";
        return result;
    }
    const std::string::size_type at = insertionPoint(source);
    Renamer renamer{result, {}, false};
    const std::string head = renamer(source.substr(0, at));
    const std::string body = renamer(source.substr(at));
    if (!result.reason.empty())
        return result;

    std::string prelude = "\n// osgTrilinear: derived from \"" + name +
                          "\" to deform below non-linear deformations.\n"
                          "#pragma import_defines(OSGTRILINEAR_DEFORM)\n"
                          "#ifdef OSGTRILINEAR_DEFORM\n";
    if (result.definesMain)
        prelude += "mat4 osgTrilinear_mv;\nmat4 osgTrilinear_p;\nmat4 osgTrilinear_mvp;\n"
                   "mat3 osgTrilinear_nm;\n";
    else
        prelude += "mat4 osgTrilinear_currentMV();\nmat4 osgTrilinear_currentMVP();\n"
                   "mat4 osgTrilinear_currentP();\nmat3 osgTrilinear_currentNM();\n";
    for (const Substitution* s : renamer.used)
        prelude += std::string("#define ") + s->renamed + " " +
                   (result.definesMain ? s->global : s->accessor) + "\n";
    if (renamer.usesFtransform)
        prelude += std::string("#define osgTrilinear_fixedTransform() (") +
                   (result.definesMain ? "osgTrilinear_mvp" : "osgTrilinear_currentMVP()") +
                   " * gl_Vertex)\n";
    prelude += "#else\n";
    // Outside a deformation every name means what it meant.
    for (const Substitution* s : renamer.used)
        prelude += std::string("#define ") + s->renamed + " " + s->name + "\n";
    if (renamer.usesFtransform)
        prelude += "#define osgTrilinear_fixedTransform() ftransform()\n";
    prelude += "#endif\n";

    result.source = head + prelude + body + (result.definesMain ? MainWrapper : "");
    result.ok = true;
    return result;
}

bool isDeformationAware(const osg::Program& program)
{
    for (unsigned int i = 0; i < program.getNumShaders(); ++i)
    {
        const osg::Shader* s = program.getShader(i);
        if (s && s->getType() == osg::Shader::VERTEX &&
            s->getShaderSource().find("osgTrilinear_") != std::string::npos)
            return true;
    }
    return false;
}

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
        osg::Program::apply(state);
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
             << (dynamic_cast<const osg::Program*>(&object) ? "program" : "StateSet") << " \""
             << object.getName() << "\" cannot be adapted to a non-linear deformation (" << reason
             << "); its subgraph is deformed on the CPU" << std::endl;
}

} // namespace osgTrilinear
