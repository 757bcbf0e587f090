// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "GLDispatch.h"
#include "HeadlessSurface.h"

#include <osg/Notify>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace osgTrilinear
{
namespace headless
{

namespace
{

// The process's EGL display, initialized once and never terminated (some drivers fail when a
// display is terminated while another thread still holds a context).
struct Display
{
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
};

Display s_display;

bool hasExtension(const char* list, const char* name)
{
    if (!list)
        return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name))
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return true;
    return false;
}

template <typename F> F proc(const char* name)
{
    return reinterpret_cast<F>(eglGetProcAddress(name));
}

// The devices EGL enumerates, hardware ones first: a device is software when it says so
// (EGL_MESA_device_software, Mesa's llvmpipe).
std::vector<std::pair<EGLDeviceEXT, bool>> enumerateDevices()
{
    std::vector<std::pair<EGLDeviceEXT, bool>> devices;
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_EXT_device_enumeration") &&
        !hasExtension(client, "EGL_EXT_device_base"))
        return devices;
    auto queryDevices = proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryString = proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    EGLint count = 0;
    if (!queryDevices || !queryString || !queryDevices(0, nullptr, &count) || count <= 0)
        return devices;
    std::vector<EGLDeviceEXT> found(static_cast<std::size_t>(count));
    if (!queryDevices(count, found.data(), &count))
        return devices;
    for (EGLint i = 0; i < count; ++i)
    {
        const bool software =
            hasExtension(queryString(found[i], EGL_EXTENSIONS), "EGL_MESA_device_software");
        devices.emplace_back(found[i], !software);
    }
    std::stable_partition(devices.begin(), devices.end(),
                          [](const std::pair<EGLDeviceEXT, bool>& d) { return d.second; });
    return devices;
}

bool initialize(EGLDisplay display, const std::string& platform)
{
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
        return false;
    const char* vendor = eglQueryString(display, EGL_VENDOR);
    s_display.display = display;
    s_display.platform = platform + " (" + (vendor ? vendor : "?") + ", EGL " +
                         std::to_string(major) + "." + std::to_string(minor) + ")";
    return true;
}

class EGLSurfaceImpl : public HeadlessContext::Surface
{
public:
    EGLSurfaceImpl(EGLContext context, EGLSurface surface) : _context(context), _surface(surface) {}

    ~EGLSurfaceImpl() override
    {
        release();
        eglDestroySurface(s_display.display, _surface);
        eglDestroyContext(s_display.display, _context);
    }

    EGLContext context() const { return _context; }

    bool makeCurrent() override
    {
        // The bound API is per thread: the draw thread may be new.
        eglBindAPI(EGL_OPENGL_API);
        return eglMakeCurrent(s_display.display, _surface, _surface, _context) == EGL_TRUE;
    }

    bool release() override
    {
        if (isCurrent())
            return eglMakeCurrent(s_display.display, EGL_NO_SURFACE, EGL_NO_SURFACE,
                                  EGL_NO_CONTEXT) == EGL_TRUE;
        return true;
    }

    bool isCurrent() const override { return eglGetCurrentContext() == _context; }

    std::function<void()> saveCurrent() const override
    {
        EGLDisplay display = eglGetCurrentDisplay();
        EGLContext context = eglGetCurrentContext();
        EGLSurface draw = eglGetCurrentSurface(EGL_DRAW);
        EGLSurface read = eglGetCurrentSurface(EGL_READ);
        return [=]
        {
            if (context != EGL_NO_CONTEXT)
                eglMakeCurrent(display, draw, read, context);
            else
                eglMakeCurrent(s_display.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        };
    }

    GLenum defaultBuffer() const override { return GL_BACK; } // a pbuffer's colour buffer
    std::string platform() const override { return "EGL " + s_display.platform; }

private:
    EGLContext _context;
    EGLSurface _surface;
};

EGLContext createContext(EGLConfig config, EGLContext share)
{
    // A compatibility profile of 3.0 or later; then whatever the driver's default context is.
    const EGLint compatibility[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    0,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                    EGL_NONE};
    EGLContext context = eglCreateContext(s_display.display, config, share, compatibility);
    if (context == EGL_NO_CONTEXT)
        context = eglCreateContext(s_display.display, config, share, nullptr);
    return context;
}

} // namespace

bool loadEGL(bool hardwareOnly, std::string& why)
{
    auto platformDisplay = proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::vector<std::pair<EGLDeviceEXT, bool>> devices = enumerateDevices();
    bool done = false;
    if (platformDisplay && hasExtension(client, "EGL_EXT_platform_device"))
    {
        for (const auto& device : devices)
        {
            if (device.second &&
                initialize(platformDisplay(EGL_PLATFORM_DEVICE_EXT, device.first, nullptr),
                           "device"))
            {
                done = true;
                break;
            }
        }
    }
    if (!done && hardwareOnly)
    {
        why = devices.empty() ? "EGL enumerates no device" : "EGL has no hardware device";
        return false;
    }
    if (!done && platformDisplay && hasExtension(client, "EGL_MESA_platform_surfaceless"))
        done =
            initialize(platformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                       "surfaceless");
    if (!done && platformDisplay && hasExtension(client, "EGL_EXT_platform_device"))
        for (const auto& device : devices)
            if (!done)
                done = initialize(platformDisplay(EGL_PLATFORM_DEVICE_EXT, device.first, nullptr),
                                  "software device");
    if (!done)
    {
        why = "no EGL display could be initialized (device or surfaceless platform)";
        return false;
    }
    if (gldispatch::hasTrampolines())
        gldispatch::routeToGLVND();
    else
        OSG_WARN << "osgTrilinear::HeadlessContext: without GL trampolines on this processor the "
                    "GL calls go to libOSMesa; only Mesa's EGL renders"
                 << std::endl;
    return true;
}

HeadlessContext::Surface* createEGLSurface(const osg::GraphicsContext::Traits& traits,
                                           HeadlessContext::Surface* share)
{
    EGLContext shared = EGL_NO_CONTEXT;
    if (share)
    {
        auto* other = dynamic_cast<EGLSurfaceImpl*>(share);
        if (!other)
        {
            OSG_WARN << "osgTrilinear::HeadlessContext: the shared context is not an EGL one, no "
                        "context created"
                     << std::endl;
            return nullptr;
        }
        shared = other->context();
    }
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE,
                                    EGL_PBUFFER_BIT,
                                    EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT,
                                    EGL_RED_SIZE,
                                    8,
                                    EGL_GREEN_SIZE,
                                    8,
                                    EGL_BLUE_SIZE,
                                    8,
                                    EGL_ALPHA_SIZE,
                                    8,
                                    EGL_DEPTH_SIZE,
                                    traits.depth > 0 ? 24 : 0,
                                    EGL_STENCIL_SIZE,
                                    traits.stencil > 0 ? 8 : 0,
                                    EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglBindAPI(EGL_OPENGL_API) ||
        !eglChooseConfig(s_display.display, configAttribs, &config, 1, &configs) || configs < 1)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: EGL has no RGBA8 pbuffer config with desktop "
                    "OpenGL (error 0x"
                 << std::hex << eglGetError() << std::dec << ")" << std::endl;
        return nullptr;
    }
    const EGLint surfaceAttribs[] = {EGL_WIDTH, traits.width, EGL_HEIGHT, traits.height, EGL_NONE};
    EGLSurface surface = eglCreatePbufferSurface(s_display.display, config, surfaceAttribs);
    if (surface == EGL_NO_SURFACE)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: eglCreatePbufferSurface failed (error 0x"
                 << std::hex << eglGetError() << std::dec << ")" << std::endl;
        return nullptr;
    }
    EGLContext context = createContext(config, shared);
    if (context == EGL_NO_CONTEXT)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: eglCreateContext failed (error 0x" << std::hex
                 << eglGetError() << std::dec << ")" << std::endl;
        eglDestroySurface(s_display.display, surface);
        return nullptr;
    }
    return new EGLSurfaceImpl(context, surface);
}

} // namespace headless
} // namespace osgTrilinear
