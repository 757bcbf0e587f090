// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// osgtrilinear_info: what this installation and this machine give the nodekit, as
// `osgearth_version --caps` does for osgEarth: the versions, the GL renderer of a headless
// context, the evaluation paths that context has (each mode's program compiled and linked
// there), where osgDB finds the nodekit's plugins, and the settings in effect.
//
//   osgtrilinear_info [--no-gl]
#include <osgTrilinear/Capabilities>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/Version>
#include <osgTrilinear/headless/HeadlessContext>

#include <osg/ApplicationUsage>
#include <osg/ArgumentParser>
#include <osg/GLExtensions>
#include <osg/Program>
#include <osg/State>
#include <osg/Version>
#include <osgDB/FileUtils>
#include <osgDB/ObjectWrapper>
#include <osgDB/Registry>

#include <glm/detail/setup.hpp>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

namespace
{

void line(const std::string& key, const std::string& value)
{
    std::cout << "  " << key << ": " << value << "\n";
}

std::string environment(const char* name)
{
    const char* value = std::getenv(name);
    return value ? std::string(name) + "=" + value : std::string(name) + " unset";
}

/** Where osgDB finds a plugin (its own search), or why not. */
std::string pluginFile(const std::string& extension)
{
    const std::string name = osgDB::Registry::instance()->createLibraryNameForExtension(extension);
    const std::string found = osgDB::findLibraryFile(name);
    return found.empty() ? "NOT FOUND (" + name + " on no folder of the library path)" : found;
}

/** Whether the program links in the current context: "yes", or the log's first line. */
std::string links(osg::Program* program, osg::State& state)
{
    if (!program)
        return "no program";
    program->compileGLObjects(state);
    const osg::Program::PerContextProgram* pcp = program->getPCP(state);
    if (pcp && pcp->isLinked())
        return "yes";
    std::string log;
    if (pcp)
        pcp->getInfoLog(log);
    // The log's first message (drivers join them without a line break).
    std::size_t end = std::min(log.find('\n'), log.find("error", 1));
    end = std::min<std::size_t>(end, 160);
    return "no (" + (log.empty() ? std::string("not linked") : log.substr(0, end)) + ")";
}

/** The GL part: a headless context of the process's backend, its strings and what it runs. */
bool printContext()
{
    std::cout << "GL context\n";
    bool ok = false;
    const osgTrilinear::HeadlessContext::Backend backend =
        osgTrilinear::HeadlessContext::getProcessBackend(&ok);
    line("headless backend", std::string(osgTrilinear::HeadlessContext::getBackendName(backend)) +
                                 (ok ? "" : " (cannot be used here)") + " (" +
                                 environment("OSGTRILINEAR_HEADLESS") + ")");
    if (!ok)
        return false;
    osg::ref_ptr<osgTrilinear::HeadlessContext> context = new osgTrilinear::HeadlessContext(
        osgTrilinear::HeadlessContext::createTraits(16, 16).get());
    if (!context->valid() || !context->realize() || !context->makeCurrent())
    {
        line("context", "could not be created (see the warning above)");
        return false;
    }
    line("GL library", osgTrilinear::HeadlessContext::getGLLibrary());
    const osgTrilinear::GLInfo& gl = context->getGLInfo();
    line("GL_VENDOR", gl.vendor);
    line("GL_RENDERER", gl.renderer);
    line("GL_VERSION", gl.version);
    line("GL_SHADING_LANGUAGE_VERSION", gl.glslVersion);

    osg::State& state = *context->getState();
    state.initializeExtensionProcs();
    const unsigned int id = state.getContextID();
    const osg::GLExtensions* ext = osg::GLExtensions::Get(id, true);
    line("3D textures",
         ext->isTexture3DSupported ? "yes, up to " + std::to_string(ext->maxTexture3DSize) : "no");

    std::cout << "Evaluation paths\n";
    const bool gpu = osgTrilinear::isGpuPathSupported(*ext);
    const bool forced = osgTrilinear::getCpuDeformationForced();
    line("GPU path (GL 3.0, GLSL 1.30, 3D textures)", gpu ? "supported" : "not supported");
    bool linked = false;
    if (gpu)
    {
        const std::string precise =
            links(osgTrilinear::getDefaultProgram(osgTrilinear::DeformationNode::PRECISE), state);
        const std::string hardware =
            links(osgTrilinear::getDefaultProgram(osgTrilinear::DeformationNode::HARDWARE), state);
        line("PRECISE program links", precise);
        line("HARDWARE program links", hardware);
        linked = precise == "yes" || hardware == "yes";
    }
    std::string drawnBy = "the GPU";
    if (forced)
        drawnBy = "the CPU (forced: OSGTRILINEAR_FORCE_CPU or setCpuDeformationForced)";
    else if (!gpu)
        drawnBy = "the CPU (the context lacks the GPU path)";
    else if (!linked)
        drawnBy = "the CPU (the nodekit's programs do not link here)";
    line("non-linear deformations drawn by", drawnBy);
    line("linear deformations drawn by", "OpenSceneGraph's matrix path (no shader)");
    context->releaseContext();
    context->close();
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    osg::ArgumentParser args(&argc, argv);
    args.getApplicationUsage()->setApplicationName(args.getApplicationName());
    args.getApplicationUsage()->setDescription(
        "What this installation and machine give osgTrilinear: versions, the GL renderer, the "
        "evaluation paths, where the plugins are found, the settings in effect.");
    args.getApplicationUsage()->addCommandLineOption("--no-gl", "skip the GL context");
    args.getApplicationUsage()->addCommandLineOption("-h or --help", "this text");
    if (args.read("-h") || args.read("--help"))
    {
        args.getApplicationUsage()->write(std::cout);
        return 0;
    }
    const bool noGL = args.read("--no-gl");
    args.reportRemainingOptionsAsUnrecognized();
    if (args.errors())
    {
        args.writeErrorMessages(std::cerr);
        return 1;
    }

    std::cout << "Versions\n";
    line("osgTrilinear", osgTrilinearGetVersion());
    line("osgTrilinear file format (serializer domain)",
         std::to_string(OSGTRILINEAR_SERIALIZER_VERSION));
    line("OpenSceneGraph", osgGetVersion());
    line("OpenSceneGraph soversion", osgGetSOVersion());
    line("GLM (built with)",
         std::to_string(GLM_VERSION_MAJOR) + "." + std::to_string(GLM_VERSION_MINOR) + "." +
             std::to_string(GLM_VERSION_PATCH) + "." + std::to_string(GLM_VERSION_REVISION));

    std::cout << "Plugins\n";
    line("serializers (osgTrilinear::* in .osgt/.osgb/.osgx)",
         pluginFile("serializers_osgtrilinear"));
    line("wrapper osgTrilinear::DeformationGrid",
         osgDB::Registry::instance()->getObjectWrapperManager()->findWrapper(
             "osgTrilinear::DeformationGrid")
             ? "loaded"
             : "NOT LOADED: files with the nodekit's nodes are read as empty groups");
    line(".deform pseudo-loader", pluginFile("deform"));
    std::string path;
    for (const std::string& folder : osgDB::Registry::instance()->getLibraryFilePathList())
        path += (path.empty() ? "" : ":") + folder;
    line("osgDB library path", path);

    bool glOk = true;
    if (!noGL)
        glOk = printContext();

    std::cout << "Settings\n";
    // Every environment variable the nodekit's libraries registered, as osgviewer --help-env
    // lists them, with its value here.
    for (const auto& entry : osg::ApplicationUsage::instance()->getEnvironmentalVariables())
    {
        const std::string name = entry.first.substr(0, entry.first.find(' '));
        if (name.compare(0, 13, "OSGTRILINEAR_") == 0)
            line("registered " + entry.first, environment(name.c_str()));
    }
    line("OSGTRILINEAR_FORCE_CPU",
         std::string(osgTrilinear::getCpuDeformationForced() ? "on" : "off") + " (" +
             environment("OSGTRILINEAR_FORCE_CPU") + ")");
    line("OSGTRILINEAR_SHADER_PATH", environment("OSGTRILINEAR_SHADER_PATH"));
    line("OSG_LIBRARY_PATH", environment("OSG_LIBRARY_PATH"));
    line("grid texture units", std::to_string(osgTrilinear::getGridTextureUnit()) + " (outer), " +
                                   std::to_string(osgTrilinear::getInnerGridTextureUnit()) +
                                   " (inner)");
    line("path grace frames", std::to_string(osgTrilinear::getPathGraceFrames()));
    std::cout.flush();
    return glOk ? 0 : 1;
}
