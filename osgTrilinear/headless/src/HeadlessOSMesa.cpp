// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "GLDispatch.h"
#include "HeadlessSurface.h"

#include <osg/Notify>

#include <GL/osmesa.h>

#include <dlfcn.h>

#include <vector>

#ifndef OSGTRILINEAR_OSMESA_SONAME
#define OSGTRILINEAR_OSMESA_SONAME "libOSMesa.so.8"
#endif

namespace osgTrilinear
{
namespace headless
{

namespace
{

// OSMesa's API, taken from the library opened at run time: a process on the EGL backend (a GPU
// server without Mesa) needs no libOSMesa.
struct OSMesaApi
{
    decltype(&OSMesaCreateContextAttribs) createContextAttribs = nullptr;
    decltype(&OSMesaDestroyContext) destroyContext = nullptr;
    decltype(&OSMesaMakeCurrent) makeCurrent = nullptr;
    decltype(&OSMesaGetCurrentContext) getCurrentContext = nullptr;
    decltype(&OSMesaGetColorBuffer) getColorBuffer = nullptr;
    void* handle = nullptr;
};

OSMesaApi s_api;

template <typename F> bool bind(void* handle, F& f, const char* name)
{
    f = reinterpret_cast<F>(dlsym(handle, name));
    return f != nullptr;
}

class OSMesaSurface : public HeadlessContext::Surface
{
public:
    OSMesaSurface(OSMesaContext context, int width, int height)
        : _context(context), _width(width), _height(height),
          _buffer(std::size_t(width) * std::size_t(height) * 4u, 0)
    {
    }

    ~OSMesaSurface() override
    {
        release();
        s_api.destroyContext(_context);
    }

    OSMesaContext context() const { return _context; }

    bool makeCurrent() override
    {
        return s_api.makeCurrent(_context, _buffer.data(), GL_UNSIGNED_BYTE, _width, _height) ==
               GL_TRUE;
    }

    bool release() override
    {
        if (isCurrent())
            return s_api.makeCurrent(nullptr, nullptr, 0, 0, 0) == GL_TRUE;
        return true;
    }

    bool isCurrent() const override { return s_api.getCurrentContext() == _context; }

    std::function<void()> saveCurrent() const override
    {
        OSMesaContext previous = s_api.getCurrentContext();
        void* buffer = nullptr;
        GLint width = 0, height = 0, format = 0;
        if (previous)
            s_api.getColorBuffer(previous, &width, &height, &format, &buffer);
        return [previous, buffer, width, height]
        {
            if (previous && buffer)
                s_api.makeCurrent(previous, buffer, GL_UNSIGNED_BYTE, width, height);
            else
                s_api.makeCurrent(nullptr, nullptr, 0, 0, 0);
        };
    }

    const unsigned char* colorBuffer() const override { return _buffer.data(); }
    GLenum defaultBuffer() const override { return GL_FRONT; }
    std::string platform() const override { return "OSMesa"; }

private:
    OSMesaContext _context;
    int _width, _height;
    std::vector<unsigned char> _buffer;
};

} // namespace

bool loadOSMesa(std::string& why)
{
    void* handle = dlopen(OSGTRILINEAR_OSMESA_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!handle)
    {
        const char* error = dlerror();
        why = std::string("cannot open " OSGTRILINEAR_OSMESA_SONAME ": ") + (error ? error : "");
        return false;
    }
    OSMesaApi api;
    api.handle = handle;
    if (!bind(handle, api.createContextAttribs, "OSMesaCreateContextAttribs") ||
        !bind(handle, api.destroyContext, "OSMesaDestroyContext") ||
        !bind(handle, api.makeCurrent, "OSMesaMakeCurrent") ||
        !bind(handle, api.getCurrentContext, "OSMesaGetCurrentContext") ||
        !bind(handle, api.getColorBuffer, "OSMesaGetColorBuffer"))
    {
        why = OSGTRILINEAR_OSMESA_SONAME " lacks OSMesaCreateContextAttribs (Mesa 12 or later)";
        dlclose(handle);
        return false;
    }
    s_api = api;
    // Without trampolines the link order already sends GL calls to libOSMesa.
    if (gldispatch::hasTrampolines())
        gldispatch::routeToOSMesa(handle);
    return true;
}

HeadlessContext::Surface* createOSMesaSurface(const osg::GraphicsContext::Traits& traits,
                                              HeadlessContext::Surface* share)
{
    OSMesaContext shared = nullptr;
    if (share)
    {
        auto* other = dynamic_cast<OSMesaSurface*>(share);
        if (!other)
        {
            OSG_WARN << "osgTrilinear::HeadlessContext: the shared context is not an OSMesa one, "
                        "no context created"
                     << std::endl;
            return nullptr;
        }
        shared = other->context();
    }
    // Compatibility profile: OSG's fixed-function state (Material, LightModel) needs it.
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           traits.depth > 0 ? 24 : 0,
                           OSMESA_STENCIL_BITS,
                           traits.stencil > 0 ? 8 : 0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    OSMesaContext context = s_api.createContextAttribs(attribs, shared);
    if (!context)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: OSMesaCreateContextAttribs failed" << std::endl;
        return nullptr;
    }
    return new OSMesaSurface(context, traits.width, traits.height);
}

} // namespace headless
} // namespace osgTrilinear
