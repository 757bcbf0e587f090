// SPDX-License-Identifier: MIT
// The vertex-shader rewrite that makes a program written for plain OpenSceneGraph deform.
#include "state/ShaderRewrite.h"

#include <osg/Program>
#include <osg/Shader>

#include <cctype>
#include <cstring>
#include <string>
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

} // namespace osgTrilinear
