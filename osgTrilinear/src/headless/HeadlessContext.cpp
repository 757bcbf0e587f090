/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/HeadlessContext>

#include <osg/GL>
#include <osg/Notify>
#include <osg/State>

#include <GL/osmesa.h>

#include <cstdio>

namespace osgTrilinear
{

namespace
{

OSMesaContext asOSMesa(void* context)
{
    return static_cast<OSMesaContext>(context);
}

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

HeadlessContext::HeadlessContext(osg::GraphicsContext::Traits* traits)
{
    _traits = traits;
    if (!_traits.valid() || _traits->width <= 0 || _traits->height <= 0)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: invalid size, no context created" << std::endl;
        return;
    }

    OSMesaContext share = nullptr;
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
        share = asOSMesa(other->_context);
    }

    // Compatibility profile: OSG's fixed-function state (Material, LightModel) needs it.
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           _traits->depth > 0 ? 24 : 0,
                           OSMESA_STENCIL_BITS,
                           _traits->stencil > 0 ? 8 : 0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    _context = OSMesaCreateContextAttribs(attribs, share);
    if (!_context)
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: OSMesaCreateContextAttribs failed" << std::endl;
        return;
    }
    _buffer.assign(std::size_t(_traits->width) * std::size_t(_traits->height) * 4u, 0);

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

bool HeadlessContext::isCurrentOnThisThread() const
{
    return _context && OSMesaGetCurrentContext() == asOSMesa(_context);
}

bool HeadlessContext::realizeImplementation()
{
    if (_realized)
        return true;
    if (!valid())
        return false;

    // Read the GL strings now, restoring whatever context this thread had current.
    OSMesaContext previous = OSMesaGetCurrentContext();
    void* previousBuffer = nullptr;
    GLint previousWidth = 0, previousHeight = 0, previousFormat = 0;
    if (previous)
        OSMesaGetColorBuffer(previous, &previousWidth, &previousHeight, &previousFormat,
                             &previousBuffer);

    if (!makeCurrentImplementation())
    {
        OSG_WARN << "osgTrilinear::HeadlessContext: OSMesaMakeCurrent failed" << std::endl;
        return false;
    }
    _glInfo = GLInfo::queryCurrent();

    if (previous && previousBuffer)
        OSMesaMakeCurrent(previous, previousBuffer, GL_UNSIGNED_BYTE, previousWidth,
                          previousHeight);
    else
        OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);

    if (!_glInfo.valid())
    {
        // glGetString bound to libGL's (GLVND) instead of OSMesa's: OSG would fail the same way.
        OSG_WARN << "osgTrilinear::HeadlessContext: glGetString(GL_VERSION) returned null with "
                    "the OSMesa context current; libOSMesa must come before libGL/libOpenGL in "
                    "the executable's link line (link osgTrilinear::Headless)"
                 << std::endl;
        return false;
    }
    _realized = true;
    return true;
}

void HeadlessContext::closeImplementation()
{
    if (!_context)
        return;
    if (isCurrentOnThisThread())
        OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(asOSMesa(_context));
    _context = nullptr;
    _realized = false;
}

bool HeadlessContext::makeCurrentImplementation()
{
    if (!_context)
        return false;
    return OSMesaMakeCurrent(asOSMesa(_context), _buffer.data(), GL_UNSIGNED_BYTE, _traits->width,
                             _traits->height) == GL_TRUE;
}

bool HeadlessContext::makeContextCurrentImplementation(osg::GraphicsContext* /*readContext*/)
{
    // OSMesa has no separate read drawable.
    return makeCurrentImplementation();
}

bool HeadlessContext::releaseContextImplementation()
{
    if (isCurrentOnThisThread())
        return OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0) == GL_TRUE;
    return true;
}

void HeadlessContext::bindPBufferToTextureImplementation(GLenum /*buffer*/) {}

void HeadlessContext::swapBuffersImplementation()
{
    // Single-buffered: a swap only has to finish the rendering into the buffer.
    if (isCurrentOnThisThread())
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
