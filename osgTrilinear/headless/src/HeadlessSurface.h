// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#ifndef OSGTRILINEAR_HEADLESS_SURFACE_H
#define OSGTRILINEAR_HEADLESS_SURFACE_H 1

#include <osgTrilinear/headless/HeadlessContext>

#include <functional>
#include <string>

namespace osgTrilinear
{

/** A backend's context and colour/depth target (what HeadlessContext drives). */
class HeadlessContext::Surface
{
public:
    virtual ~Surface() = default;

    /** Makes the context current on the calling thread with its buffers. */
    virtual bool makeCurrent() = 0;
    /** Releases the context from the calling thread when it is current there. */
    virtual bool release() = 0;
    /** True when the context is current on the calling thread. */
    virtual bool isCurrent() const = 0;
    /** A function that makes current again whatever the calling thread has current now. */
    virtual std::function<void()> saveCurrent() const = 0;

    /** The colour buffer in memory, when the backend renders into one. */
    virtual const unsigned char* colorBuffer() const { return nullptr; }
    /** GL_FRONT or GL_BACK: where the colour buffer is. */
    virtual GLenum defaultBuffer() const = 0;
    /** e.g. "OSMesa", "EGL device (NVIDIA)", "EGL surfaceless (Mesa)". */
    virtual std::string platform() const = 0;
};

namespace headless
{

/** Opens libOSMesa and sends the process's GL calls to it; false (with why) when it cannot. */
bool loadOSMesa(std::string& why);
/** Initializes the process's EGL display: a hardware device only when hardwareOnly, else also
 *  Mesa's surfaceless platform or a software device; sends the GL calls to GLVND. */
bool loadEGL(bool hardwareOnly, std::string& why);

/** The backend's context for traits (sharing with share, of the same backend, when not null);
 *  null with a warning on failure. */
HeadlessContext::Surface* createOSMesaSurface(const osg::GraphicsContext::Traits& traits,
                                              HeadlessContext::Surface* share);
HeadlessContext::Surface* createEGLSurface(const osg::GraphicsContext::Traits& traits,
                                           HeadlessContext::Surface* share);

} // namespace headless
} // namespace osgTrilinear

#endif
