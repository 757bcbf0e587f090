// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "GLDispatch.h"

#include <dlfcn.h>

#include <cstring>
#include <mutex>

#if OSGTRILINEAR_GL_TRAMPOLINES

// The generated table (cmake/GLDispatch.cmake): the names, and the slots the trampolines jump
// through.
extern "C"
{
    extern const unsigned osgtrilinear_gl_count;
    extern const char* const osgtrilinear_gl_names[];
    extern void* osgtrilinear_gl_slots[];
}

namespace osgTrilinear
{
namespace gldispatch
{

namespace
{

// A GL entry point neither library defines: returns 0 (whatever the signature, the caller cleans
// up its own arguments) rather than jumping to null.
extern "C" long osgtrilinear_gl_missing()
{
    return 0;
}

struct Glvnd
{
    void* openGL = nullptr;
    void* legacyGL = nullptr;
};

const Glvnd& glvnd()
{
    static const Glvnd libraries = []
    {
        Glvnd l;
        l.openGL = dlopen("libOpenGL.so.0", RTLD_LAZY | RTLD_LOCAL);
        l.legacyGL = dlopen("libGL.so.1", RTLD_LAZY | RTLD_LOCAL);
        return l;
    }();
    return libraries;
}

void* glvndFunction(const char* name)
{
    const Glvnd& l = glvnd();
    void* f = l.openGL ? dlsym(l.openGL, name) : nullptr;
    if (!f && l.legacyGL)
        f = dlsym(l.legacyGL, name);
    return f;
}

std::mutex& routeMutex()
{
    static std::mutex m;
    return m;
}

Route s_route = Route::GLVND;

void fill(void* osmesaHandle)
{
    for (unsigned i = 0; i < osgtrilinear_gl_count; ++i)
    {
        void* f = osmesaHandle ? dlsym(osmesaHandle, osgtrilinear_gl_names[i]) : nullptr;
        if (!f)
            f = glvndFunction(osgtrilinear_gl_names[i]);
        osgtrilinear_gl_slots[i] = f ? f : reinterpret_cast<void*>(&osgtrilinear_gl_missing);
    }
}

// The slots lead to GLVND from the start: a GL call before any headless context behaves as if
// this library were not there.
struct InitialRoute
{
    InitialRoute() { fill(nullptr); }
} s_initialRoute;

int indexOf(const char* name)
{
    unsigned lo = 0, hi = osgtrilinear_gl_count;
    while (lo < hi) // the names are sorted (byte order)
    {
        const unsigned mid = (lo + hi) / 2;
        const int c = std::strcmp(osgtrilinear_gl_names[mid], name);
        if (c == 0)
            return int(mid);
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return -1;
}

} // namespace

bool hasTrampolines()
{
    return true;
}

Route currentRoute()
{
    std::lock_guard<std::mutex> lock(routeMutex());
    return s_route;
}

bool routeToOSMesa(void* osmesaHandle)
{
    if (!osmesaHandle)
        return false;
    std::lock_guard<std::mutex> lock(routeMutex());
    fill(osmesaHandle);
    s_route = Route::OSMESA;
    return true;
}

bool routeToGLVND()
{
    std::lock_guard<std::mutex> lock(routeMutex());
    fill(nullptr);
    s_route = Route::GLVND;
    return true;
}

void* targetOf(const char* glName)
{
    const int i = glName ? indexOf(glName) : -1;
    return i < 0 ? nullptr : osgtrilinear_gl_slots[i];
}

} // namespace gldispatch
} // namespace osgTrilinear

#else // no trampolines for this processor: the executables link libOSMesa first instead

namespace osgTrilinear
{
namespace gldispatch
{
bool hasTrampolines()
{
    return false;
}
Route currentRoute()
{
    return Route::FIXED;
}
bool routeToOSMesa(void*)
{
    return false;
}
bool routeToGLVND()
{
    return false;
}
void* targetOf(const char*)
{
    return nullptr;
}
} // namespace gldispatch
} // namespace osgTrilinear

#endif
