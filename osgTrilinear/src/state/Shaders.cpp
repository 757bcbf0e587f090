// SPDX-License-Identifier: MIT
#include <osgTrilinear/Shaders>

#include "Registry.h"

#include "EmbeddedShaders.h"
#include "state/ProgramAdapter.h"
#include "state/ProgramVariant.h"

#include <osg/ApplicationUsage>
#include <osg/ContextData>
#include <osg/GLObjects>
#include <osg/Notify>
#include <osg/Shader>
#include <osg/State>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace osgTrilinear
{

namespace
{
const osg::ApplicationUsageProxy shaderPathUsage(
    osg::ApplicationUsage::ENVIRONMENTAL_VARIABLE, "OSGTRILINEAR_SHADER_PATH <folder>",
    "a folder whose files replace osgTrilinear's built-in shader files of the same names");
} // namespace

std::string getShaderSource(const std::string& name)
{
    if (const char* dir = std::getenv("OSGTRILINEAR_SHADER_PATH"))
    {
        std::ifstream in(std::string(dir) + "/" + name);
        if (in)
        {
            std::ostringstream text;
            text << in.rdbuf();
            OSG_INFO << "osgTrilinear: shader " << name << " read from " << dir << std::endl;
            return text.str();
        }
    }
    for (unsigned int i = 0; i < embedded::shaderFileCount; ++i)
        if (name == embedded::shaderFiles[i].name)
            return embedded::shaderFiles[i].source;
    OSG_WARN << "osgTrilinear: no shader file named " << name << std::endl;
    return std::string();
}

namespace
{

osg::Shader* vertexShader(const std::string& file)
{
    osg::Shader* shader = new osg::Shader(osg::Shader::VERTEX, getShaderSource(file));
    shader->setName(file);
    return shader;
}

} // namespace

void addDeformationShaders(osg::Program* program, DeformationNode::EvaluationMode mode)
{
    if (!program)
        return;
    program->addShader(vertexShader(mode == DeformationNode::HARDWARE
                                        ? "osgTrilinear_hardware.glsl"
                                        : "osgTrilinear_precise.glsl"));
    program->addShader(vertexShader("osgTrilinear_cell.glsl"));
    program->addShader(vertexShader("osgTrilinear_inner.glsl"));
    program->addShader(vertexShader("osgTrilinear_deform.glsl"));
}

osg::Program* getDeformingProgram(const osg::Program* program, DeformationNode::EvaluationMode mode,
                                  std::string* reason)
{
    if (!program)
    {
        OSG_WARN << "osgTrilinear::getDeformingProgram: no program" << std::endl;
        if (reason)
            *reason = "no program";
        return nullptr;
    }
    return deformingProgram(*program, mode, reason);
}

namespace
{

// The default programs (PRECISE, HARDWARE), made on first use and kept for the process.
OpenThreads::Mutex& defaultProgramMutex()
{
    return Registry::instance().programMutex();
}

osg::ref_ptr<osg::Program> (&defaultPrograms())[2]
{
    static osg::ref_ptr<osg::Program> programs[2];
    return programs;
}

// The shared programs (default and derived) belong to no node: a context that closes releases
// its share of them (OSG calls every GraphicsObjectManager of the context when it closes), so
// that the next context given the same ID links them again, whether or not a deformation was
// left in the graph to release them. Registered by the first draw of a default program in a
// context (the draw thread, where ContextData may be changed).
class SharedProgramRelease : public osg::GraphicsObjectManager
{
public:
    explicit SharedProgramRelease(unsigned int contextID)
        : osg::GraphicsObjectManager("osgTrilinear::SharedProgramRelease", contextID)
    {
    }

    void flushDeletedGLObjects(double, double&) override {}
    void flushAllDeletedGLObjects() override {}
    void deleteAllGLObjects() override { release(); }
    void discardAllGLObjects() override { release(); }

private:
    void release()
    {
        osg::ref_ptr<osg::State> state = new osg::State;
        state->setContextID(getContextID());
        releaseDefaultPrograms(state.get());
        releaseDerivedPrograms(state.get());
    }
};

// The default programs: osg::Programs that register the release above for their context.
class DefaultProgram : public osg::Program
{
public:
    DefaultProgram() = default;
    DefaultProgram(const DefaultProgram& p, const osg::CopyOp& copyop = osg::CopyOp::SHALLOW_COPY)
        : osg::Program(p, copyop)
    {
    }
    META_StateAttribute(osgTrilinear, DefaultProgram, PROGRAM);

    void apply(osg::State& state) const override
    {
        if (isCurrentVariant(*this, state))
            return; // (registered at the first apply in this context)
        osg::get<SharedProgramRelease>(state.getContextID());
        applyVariant(*this, state);
    }

protected:
    ~DefaultProgram() override = default;
};

} // namespace

void releaseDefaultPrograms(osg::State* state)
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(defaultProgramMutex());
    for (const osg::ref_ptr<osg::Program>& program : defaultPrograms())
        if (program)
            program->releaseGLObjects(state);
}

void resizeDefaultPrograms(unsigned int maxSize)
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(defaultProgramMutex());
    for (const osg::ref_ptr<osg::Program>& program : defaultPrograms())
        if (program)
            program->resizeGLObjectBuffers(maxSize);
}

osg::Program* getDefaultProgram(DeformationNode::EvaluationMode mode)
{
    osg::ref_ptr<osg::Program>(&programs)[2] = defaultPrograms();
    const int index = mode == DeformationNode::HARDWARE ? 1 : 0;
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(defaultProgramMutex());
    if (!programs[index])
    {
        osg::ref_ptr<osg::Program> program = new DefaultProgram;
        program->setName(index ? "osgTrilinear_default_hardware" : "osgTrilinear_default_precise");
        addDeformationShaders(program.get(), mode);
        program->addShader(vertexShader("osgTrilinear_lighting.glsl"));
        program->addShader(vertexShader("osgTrilinear_texture.glsl"));
        program->addShader(vertexShader("osgTrilinear_default.vert"));
        programs[index] = program;
    }
    return programs[index].get();
}

namespace
{
std::atomic<unsigned int> g_gridUnit{7}, g_innerGridUnit{15};
} // namespace

unsigned int getGridTextureUnit()
{
    return g_gridUnit.load(std::memory_order_relaxed);
}

unsigned int getInnerGridTextureUnit()
{
    return g_innerGridUnit.load(std::memory_order_relaxed);
}

bool setGridTextureUnits(unsigned int grid, unsigned int innerGrid)
{
    // Within the 16 image units every OpenGL 3.0 vertex stage has.
    if (grid > 15 || innerGrid > 15 || grid == innerGrid)
    {
        OSG_WARN << "osgTrilinear::setGridTextureUnits: units " << grid << " and " << innerGrid
                 << " must be two different units of 0..15; unchanged (" << getGridTextureUnit()
                 << ", " << getInnerGridTextureUnit() << ")" << std::endl;
        return false;
    }
    g_gridUnit = grid;
    g_innerGridUnit = innerGrid;
    return true;
}

} // namespace osgTrilinear
