// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#ifndef OSGTRILINEAR_HEADLESS_GLDISPATCH_H
#define OSGTRILINEAR_HEADLESS_GLDISPATCH_H 1

// Where the process's GL calls go (library osgTrilinearGL, private to the headless renderer).
//
// OpenSceneGraph calls GL entry points by name in the global symbol scope (direct calls, and
// dlsym(RTLD_DEFAULT) for everything past GL 1.1), where the first library loaded that defines
// a name wins. OSMesa and GLVND (libOpenGL/libGL, which EGL contexts need) both define every GL
// name, and only one of them can be first. So osgTrilinearGL is loaded first (every executable
// linking the headless library has it as its first needed library) and defines each GL name as an
// indirect jump through a slot: at load the slots hold GLVND's functions, and choosing the OSMesa
// backend points them at OSMesa's. One backend serves the whole process.

#if defined(OSGTRILINEAR_GL_LIBRARY)
#define OSGTRILINEAR_GL_EXPORT __attribute__((visibility("default")))
#else
#define OSGTRILINEAR_GL_EXPORT
#endif

namespace osgTrilinear
{
namespace gldispatch
{

/** Where the GL entry points of the process currently lead. */
enum class Route
{
    GLVND,  ///< libOpenGL / libGL: contexts made by EGL or GLX
    OSMESA, ///< libOSMesa: contexts made by OSMesa
    FIXED   ///< no trampolines on this platform: the link order decides (libOSMesa first)
};

/** True when this build has the trampolines (else the route is FIXED). */
OSGTRILINEAR_GL_EXPORT bool hasTrampolines();

/** The current route. */
OSGTRILINEAR_GL_EXPORT Route currentRoute();

/** Points every GL entry point at the functions of the library opened as osmesaHandle
 *  (a dlopen handle of libOSMesa); names it lacks keep GLVND's. False when there are no
 *  trampolines. Call before any OSMesa context is made current. */
OSGTRILINEAR_GL_EXPORT bool routeToOSMesa(void* osmesaHandle);

/** Points every GL entry point at GLVND's functions again. */
OSGTRILINEAR_GL_EXPORT bool routeToGLVND();

/** The function a GL entry point of the process leads to now (null when unknown), e.g. for
 *  dladdr() to name its library. */
OSGTRILINEAR_GL_EXPORT void* targetOf(const char* glName);

} // namespace gldispatch
} // namespace osgTrilinear

#endif
