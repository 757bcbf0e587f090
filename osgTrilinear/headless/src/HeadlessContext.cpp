// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/headless/HeadlessContext>

#include <osg/ApplicationUsage>
#include <osg/GL>
#include <osg/Notify>
#include <osg/State>

#include "GLDispatch.h"
#include "HeadlessSurface.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace osgTrilinear
{

namespace
{

const osg::ApplicationUsageProxy backendUsage(
    osg::ApplicationUsage::ENVIRONMENTAL_VARIABLE, "OSGTRILINEAR_HEADLESS <osmesa|egl|auto>",
    "the backend of osgTrilinear's headless contexts (auto: EGL on a GPU, else OSMesa)");

std::string glString(GLenum name)
{
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

// Reads the first "major.minor" in s (GL_VERSION may start with "OpenGL ES ").
void parseVersion(const std::string& s, int& major, int& minor)
{
    major = minor = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
    {
        if (s[i] >= '0' && s[i] <= '9')
        {
            std::sscanf(s.c_str() + i, "%d.%d", &major, &minor);
            return;
        }
    }
}

struct BackendChoice
{
    HeadlessContext::Backend backend = HeadlessContext::OSMESA;
    bool ok = false;
};

// OSGTRILINEAR_HEADLESS: "osmesa", "egl", or unset / "auto" (EGL on a hardware device, else
// OSMesa, else EGL on Mesa's software device).
BackendChoice chooseBackend()
{
    const char* env = std::getenv("OSGTRILINEAR_HEADLESS");
    const std::string asked = env ? env : "";
    std::string why;
    BackendChoice choice;
    if (asked == "osmesa")
    {
        choice.ok = headless::loadOSMesa(why);
    }
    else if (asked == "egl")
    {
        choice.backend = HeadlessContext::EGL;
        choice.ok = headless::loadEGL(false, why);
    }
    else
    {
        if (!asked.empty() && asked != "auto")
            OSG_WARN << "osgTrilinear::HeadlessContext: OSGTRILINEAR_HEADLESS=" << asked
                     << " is not osmesa, egl or auto; choosing automatically" << std::endl;
        std::string whyEGL, whyOSMesa;
        if (headless::loadEGL(true, whyEGL))
            choice = {HeadlessContext::EGL, true};
        else if (headless::loadOSMesa(whyOSMesa))
            choice = {HeadlessContext::OSMESA, true};
        else if (headless::loadEGL(false, why))
            choice = {HeadlessContext::EGL, true};
        else
            why = whyOSMesa + "; " + why;
    }
    if (!choice.ok)
        OSG_WARN << "osgTrilinear::HeadlessContext: the "
                 << HeadlessContext::getBackendName(choice.backend)
                 << " backend cannot be used: " << why << std::endl;
    else
        OSG_INFO << "osgTrilinear::HeadlessContext: backend "
                 << HeadlessContext::getBackendName(choice.backend) << std::endl;
    return choice;
}

} // namespace

GLInfo GLInfo::queryCurrent()
{
    GLInfo info;
    info.vendor = glString(GL_VENDOR);
    info.renderer = glString(GL_RENDERER);
    info.version = glString(GL_VERSION);
    info.glslVersion = glString(GL_SHADING_LANGUAGE_VERSION);
    parseVersion(info.version, info.majorVersion, info.minorVersion);
    parseVersion(info.glslVersion, info.glslMajorVersion, info.glslMinorVersion);
    return info;
}

osg::ref_ptr<osg::GraphicsContext::Traits> HeadlessContext::createTraits(int width, int height)
{
    osg::ref_ptr<osg::GraphicsContext::Traits> traits = new osg::GraphicsContext::Traits;
    traits->x = 0;
    traits->y = 0;
    traits->width = width;
    traits->height = height;
    traits->windowDecoration = false;
    traits->doubleBuffer = false;
    traits->pbuffer = true;
    traits->red = traits->green = traits->blue = traits->alpha = 8;
    traits->depth = 24;
    traits->stencil = 0;
    return traits;
}

HeadlessContext::Backend HeadlessContext::getProcessBackend(bool* ok)
{
    static const BackendChoice choice = chooseBackend(); // thread-safe, once
    if (ok)
        *ok = choice.ok;
    return choice.backend;
}

std::string HeadlessContext::getGLLibrary()
{
    void* f = gldispatch::hasTrampolines() ? gldispatch::targetOf("glGetString")
                                           : dlsym(RTLD_DEFAULT, "glGetString");
    Dl_info info;
    if (!f || !dladdr(f, &info) || !info.dli_fname)
        return std::string();
    return info.dli_fname;
}

const char* HeadlessContext::getBackendName(Backend backend)
{
    return backend == EGL ? "egl" : "osmesa";
}

HeadlessContext::HeadlessContext(osg::GraphicsContext::Traits* traits)
{
    _traits = traits;
    if (!_traits.valid() || _traits->width <= 0 || _traits->height <= 0)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: invalid size, no context created" << std::endl;
        return;
    }
    bool ok = false;
    _backend = getProcessBackend(&ok);
    if (!ok)
        return; // said when the backend was chosen

    Surface* share = nullptr;
    if (_traits->sharedContext.valid())
    {
        auto* other = dynamic_cast<HeadlessContext*>(_traits->sharedContext.get());
        if (!other || !other->valid())
        {
            OSG_WARN << "osgTrilinear::HeadlessContext: the shared context must be a valid "
                        "HeadlessContext, no context created"
                     << std::endl;
            return;
        }
        share = other->_surface;
    }
    _surface = _backend == EGL ? headless::createEGLSurface(*_traits, share)
                               : headless::createOSMesaSurface(*_traits, share);
    if (!_surface)
        return;

    setState(new osg::State);
    getState()->setGraphicsContext(this);
    if (share)
    {
        // Shared contexts share GL objects, hence OSG's per-context object caches.
        const unsigned int id = _traits->sharedContext->getState()->getContextID();
        getState()->setContextID(id);
        incrementContextIDUsageCount(id);
    }
    else
    {
        getState()->setContextID(osg::GraphicsContext::createNewContextID());
    }
}

HeadlessContext::~HeadlessContext()
{
    close(true);
}

bool HeadlessContext::valid() const
{
    return _surface != nullptr;
}

GLenum HeadlessContext::getDefaultBuffer() const
{
    return _surface ? _surface->defaultBuffer() : GL_FRONT;
}

const unsigned char* HeadlessContext::getColorBuffer() const
{
    return _surface ? _surface->colorBuffer() : nullptr;
}

std::string HeadlessContext::describe() const
{
    if (!_surface)
        return std::string(getBackendName(_backend)) + ": no context";
    std::string s = std::string(getBackendName(_backend)) + ": " + _surface->platform();
    if (_glInfo.valid())
        s += " | " + _glInfo.renderer + " | OpenGL " + _glInfo.version;
    return s;
}

bool HeadlessContext::realizeImplementation()
{
    if (_realized)
        return true;
    if (!valid())
        return false;

    // Read the GL strings now, restoring whatever context this thread had current.
    const std::function<void()> restore = _surface->saveCurrent();
    if (!_surface->makeCurrent())
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: making the " << getBackendName(_backend)
                 << " context current failed" << std::endl;
        return false;
    }
    _glInfo = GLInfo::queryCurrent();
    restore();

    if (!_glInfo.valid())
    {
        // The GL entry points do not lead to this backend's library: OSG would fail the same way.
        OSG_WARN << "osgTrilinear::HeadlessContext: glGetString(GL_VERSION) returned null with "
                    "the "
                 << getBackendName(_backend)
                 << " context current; the executable must link osgTrilinear::Headless (whose "
                    "GL entry library must come before libGL/libOpenGL on its link line)"
                 << std::endl;
        return false;
    }
    _realized = true;
    return true;
}

void HeadlessContext::closeImplementation()
{
    delete _surface; // releases it from this thread first
    _surface = nullptr;
    _realized = false;
}

bool HeadlessContext::makeCurrentImplementation()
{
    return _surface && _surface->makeCurrent();
}

bool HeadlessContext::makeContextCurrentImplementation(osg::GraphicsContext* /*readContext*/)
{
    // One drawable per context: no separate read drawable.
    return makeCurrentImplementation();
}

bool HeadlessContext::releaseContextImplementation()
{
    return !_surface || _surface->release();
}

void HeadlessContext::bindPBufferToTextureImplementation(GLenum /*buffer*/) {}

void HeadlessContext::swapBuffersImplementation()
{
    // Nothing is shown: a swap only has to finish the rendering into the buffer.
    if (_surface && _surface->isCurrent())
        glFinish();
}

void HeadlessContext::resizedImplementation(int /*x*/, int /*y*/, int width, int height)
{
    // The buffer stays bound on the draw thread, so it cannot be reallocated from here.
    if (_traits.valid() && (width != _traits->width || height != _traits->height))
        OSG_WARN << "osgTrilinear::HeadlessContext: cannot be resized (" << _traits->width << "x"
                 << _traits->height << " kept); create a new context" << std::endl;
}

} // namespace osgTrilinear
