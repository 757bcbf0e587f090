// SPDX-License-Identifier: MIT
#include <osgTrilinear/Capabilities>

#include <osg/ApplicationUsage>
#include <osg/GLExtensions>

#include <atomic>
#include <cstdlib>
#include <cstring>

namespace osgTrilinear
{

namespace
{

// (osgviewer --help-env lists it, as OSG's own variables)
const osg::ApplicationUsageProxy
    forceCpuUsage(osg::ApplicationUsage::ENVIRONMENTAL_VARIABLE, "OSGTRILINEAR_FORCE_CPU <0|1>",
                  "1: osgTrilinear deforms on the CPU, never in a shader (read once per process)");

bool forcedFromEnvironment()
{
    const char* v = std::getenv("OSGTRILINEAR_FORCE_CPU");
    return v && std::strcmp(v, "0") != 0 && *v;
}

std::atomic<bool>& forced()
{
    static std::atomic<bool> value{forcedFromEnvironment()};
    return value;
}

} // namespace

bool isGpuPathSupported(const osg::GLExtensions& ext)
{
    return ext.glVersion >= 3.0f && ext.isGlslSupported && ext.glslLanguageVersion >= 1.3f &&
           ext.isTexture3DSupported;
}

bool isGpuPathSupported(unsigned int contextID)
{
    const osg::GLExtensions* ext = osg::GLExtensions::Get(contextID, false);
    return ext && isGpuPathSupported(*ext);
}

void setCpuDeformationForced(bool value)
{
    forced() = value;
}

bool getCpuDeformationForced()
{
    return forced();
}

} // namespace osgTrilinear
