// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/headless/Headless>

#include <osg/GL>
#include <osg/NodeVisitor>
#include <osg/Notify>
#include <osg/Texture>
#include <osg/VertexArrayState>
#include <osg/Viewport>
#include <osgDB/DatabasePager>
#include <osgDB/Registry>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>

#include <unistd.h>

namespace
{

/** Keeps the images of every texture of a scene after their upload. OSG's loaders let a texture
 *  drop its image once applied: a later viewer (a new context) would draw it empty. */
class KeepTextureImages : public osg::NodeVisitor
{
public:
    KeepTextureImages() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    void apply(osg::Node& node) override
    {
        if (osg::StateSet* state = node.getStateSet())
            for (osg::StateSet::AttributeList& unit : state->getTextureAttributeList())
                for (auto& entry : unit)
                    if (osg::Texture* texture = entry.second.first->asTexture())
                        texture->setUnRefImageDataAfterApply(false);
        traverse(node);
    }
};

/**
 * Makes the draw bind every buffer object again at the start of a frame's draw.
 *
 * OSG 3.6's Geometry::compileGLObjects() (run by the viewer's compile after setSceneData(), and by
 * compile operations) binds the buffers it uploads and then binds buffer 0 with plain GL calls,
 * while the context's VertexArrayState keeps the buffer object it bound last as current. When the
 * frame then draws first from that same buffer object (an orphaned GL buffer object handed to a
 * new geometry by the compile, or the same geometry drawn again), the bind is skipped and the
 * arrays are read from client memory at the buffer offsets: a crash in the driver. Forgetting the
 * current buffer objects costs one bind per frame.
 */
class ForgetBoundBuffers : public osg::Camera::DrawCallback
{
public:
    void operator()(osg::RenderInfo& renderInfo) const override
    {
        if (osg::State* state = renderInfo.getState())
            if (osg::VertexArrayState* arrays = state->getCurrentVertexArrayState())
            {
                state->disableAllVertexArrays();
                arrays->resetBufferObjectPointers();
            }
    }
};

} // namespace

namespace osgTrilinear
{

/**
 * Runs on the draw thread after the camera has drawn: reads the buffers back and tells the
 * thread waiting in renderFrame() which frame it was.
 */
class HeadlessViewer::CaptureCallback : public osg::Camera::DrawCallback
{
public:
    void request(bool color, bool depth)
    {
        std::lock_guard<std::mutex> lock(_mutex);
        _wantColor = color;
        _wantDepth = depth;
    }

    void operator()(osg::RenderInfo& renderInfo) const override
    {
        bool wantColor = false, wantDepth = false;
        {
            std::lock_guard<std::mutex> lock(_mutex);
            wantColor = _wantColor;
            wantDepth = _wantDepth;
        }

        FrameCapture capture;
        const osg::FrameStamp* stamp = renderInfo.getState()->getFrameStamp();
        capture.frameNumber = stamp ? stamp->getFrameNumber() : 0;
        capture.simulationTime = stamp ? stamp->getSimulationTime() : 0.0;
        capture.drawn = true;

        const osg::Camera* camera = renderInfo.getCurrentCamera();
        const osg::Viewport* viewport = camera ? camera->getViewport() : nullptr;
        if (viewport && (wantColor || wantDepth))
        {
            const int x = int(viewport->x()), y = int(viewport->y());
            const int w = int(viewport->width()), h = int(viewport->height());
            if (wantColor)
            {
                capture.color = new osg::Image;
                capture.color->readPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE);
            }
            if (wantDepth)
            {
                capture.depth = new osg::Image;
                capture.depth->readPixels(x, y, w, h, GL_DEPTH_COMPONENT, GL_FLOAT);
            }
        }
        else
        {
            // Frame timing needs the rendering to have finished, read back or not.
            glFinish();
        }

        {
            std::lock_guard<std::mutex> lock(_mutex);
            _last = capture;
            _hasFrame = true;
        }
        _drawn.notify_all();
    }

    /** Waits until the draw of frame frameNumber (or a later one) has finished. */
    bool waitFor(unsigned int frameNumber, double timeoutSeconds, FrameCapture& result)
    {
        std::unique_lock<std::mutex> lock(_mutex);
        const bool done =
            _drawn.wait_for(lock, std::chrono::duration<double>(timeoutSeconds),
                            [&] { return _hasFrame && _last.frameNumber >= frameNumber; });
        if (done)
        {
            result = _last;
            _last = FrameCapture(); // hand the images over, keep no reference
            _last.frameNumber = result.frameNumber;
        }
        return done;
    }

private:
    mutable std::mutex _mutex;
    mutable std::condition_variable _drawn;
    bool _wantColor = true;
    bool _wantDepth = false;
    mutable bool _hasFrame = false;
    mutable FrameCapture _last;
};

HeadlessViewer::HeadlessViewer(const RenderOptions& options) : _options(options)
{
    if (_options.frameTimeStep &&
        !(std::isfinite(*_options.frameTimeStep) && *_options.frameTimeStep > 0.0))
    {
        OSG_WARN << "osgTrilinear::HeadlessViewer: frameTimeStep " << *_options.frameTimeStep
                 << " is not a finite time above 0; the frames follow the clock" << std::endl;
        _options.frameTimeStep.reset();
    }
    osg::ref_ptr<osg::GraphicsContext::Traits> traits =
        HeadlessContext::createTraits(options.width, options.height);
    _context = new HeadlessContext(traits.get());
    if (!_context->valid())
    {
        OSG_WARN << "osgTrilinear::HeadlessViewer: no headless context, nothing will render"
                 << std::endl;
        _context = nullptr;
        return;
    }

    _viewer = new osgViewer::Viewer;
    _viewer->setThreadingModel(options.threadingModel);
    _viewer->setKeyEventSetsDone(0);
    _viewer->setQuitEventSetsDone(false);
    _viewer->setLightingMode(options.headlight ? osg::View::HEADLIGHT : osg::View::NO_LIGHT);

    osg::Camera* camera = _viewer->getCamera();
    camera->setGraphicsContext(_context.get());
    camera->setViewport(new osg::Viewport(0, 0, options.width, options.height));
    camera->setDrawBuffer(_context->getDefaultBuffer()); // OSMesa: GL_FRONT, EGL: GL_BACK
    camera->setReadBuffer(_context->getDefaultBuffer());
    camera->setClearColor(options.clearColor);
    if (options.projectionMatrix)
        camera->setProjectionMatrix(*options.projectionMatrix);
    else
        camera->setProjectionMatrixAsPerspective(options.fovy,
                                                 double(options.width) / double(options.height),
                                                 options.zNear, options.zFar);
    if (!options.computeNearFar)
        camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    camera->setViewMatrix(options.viewMatrix ? *options.viewMatrix : osg::Matrixd());

    _capture = new CaptureCallback;
    camera->setFinalDrawCallback(_capture.get());
    camera->addInitialDrawCallback(new ForgetBoundBuffers);

    _viewer->realize();
    _valid = _context->isRealized();
    if (!_valid)
        OSG_WARN << "osgTrilinear::HeadlessViewer: the headless context could not be realized"
                 << std::endl;
}

HeadlessViewer::~HeadlessViewer()
{
    // The viewer stops its threads and closes the context before the context goes.
    _viewer = nullptr;
    _context = nullptr;
}

void HeadlessViewer::setSceneData(osg::Node* node)
{
    if (!_viewer.valid())
        return;
    if (node)
    {
        KeepTextureImages keep;
        node->accept(keep);
    }
    _viewer->setSceneData(node);
    // Subgraphs the pager loads keep theirs too.
    if (osgDB::DatabasePager* pager = _viewer->getDatabasePager())
        pager->setUnrefImageDataAfterApplyPolicy(true, false);
    if (!_options.viewMatrix)
        home();
}

osg::Camera* HeadlessViewer::addSlaveCamera(const osg::Matrixd& viewOffset)
{
    if (!_valid)
        return nullptr;
    osg::Camera* master = getCamera();
    osg::ref_ptr<osg::Camera> slave = new osg::Camera;
    slave->setGraphicsContext(master->getGraphicsContext());
    slave->setViewport(new osg::Viewport(*master->getViewport()));
    slave->setClearMask(GL_DEPTH_BUFFER_BIT);
    slave->setDrawBuffer(master->getDrawBuffer());
    slave->setReadBuffer(master->getReadBuffer());
    slave->setRenderOrder(osg::Camera::POST_RENDER);
    slave->setFinalDrawCallback(_capture.get());
    master->setFinalDrawCallback(nullptr);
    _viewer->addSlave(slave.get(), osg::Matrixd(), viewOffset, true);
    _viewer->stopThreading();
    _viewer->startThreading();
    return slave.get();
}

void HeadlessViewer::setViewMatrix(const osg::Matrixd& view)
{
    _options.viewMatrix = view;
    if (osg::Camera* camera = getCamera())
        camera->setViewMatrix(view);
}

void HeadlessViewer::home()
{
    osg::Camera* camera = getCamera();
    if (!camera)
        return;
    _options.viewMatrix.reset();
    const osg::Node* scene = _viewer->getSceneData();
    const osg::BoundingSphere bound = scene ? scene->getBound() : osg::BoundingSphere();
    camera->setViewMatrix(computeHomeViewMatrix(bound, camera->getProjectionMatrix()));
}

osg::Matrixd HeadlessViewer::computeHomeViewMatrix(const osg::BoundingSphere& bound,
                                                   const osg::Matrixd& projection)
{
    if (!bound.valid())
        return osg::Matrixd();

    // As osgGA::CameraManipulator::computeHomePosition with a bounding sphere.
    double dist = 3.5 * bound.radius();
    double left, right, bottom, top, zNear, zFar;
    if (projection.getFrustum(left, right, bottom, top, zNear, zFar))
    {
        const double vertical2 = std::fabs(right - left) / zNear / 2.0;
        const double horizontal2 = std::fabs(top - bottom) / zNear / 2.0;
        const double dim = horizontal2 < vertical2 ? horizontal2 : vertical2;
        const double viewAngle = std::atan2(dim, 1.0);
        dist = bound.radius() / std::sin(viewAngle);
    }
    else if (projection.getOrtho(left, right, bottom, top, zNear, zFar))
    {
        dist = std::fabs(zFar - zNear) / 2.0;
    }
    const osg::Vec3d center = bound.center();
    return osg::Matrixd::lookAt(center + osg::Vec3d(0.0, -dist, 0.0), center,
                                osg::Vec3d(0.0, 0.0, 1.0));
}

FrameCapture HeadlessViewer::renderFrame()
{
    if (_options.frameTimeStep)
        return render(*_options.frameTimeStep * double(_framesRendered));
    return render(USE_REFERENCE_TIME);
}

FrameCapture HeadlessViewer::renderFrame(double simulationTime)
{
    if (!std::isfinite(simulationTime))
    {
        OSG_WARN << "osgTrilinear::HeadlessViewer::renderFrame: simulation time " << simulationTime
                 << " is not finite; no frame rendered" << std::endl;
        return FrameCapture();
    }
    return render(simulationTime);
}

FrameCapture HeadlessViewer::renderFrame(double simulationTime, unsigned int frameNumber)
{
    if (!std::isfinite(simulationTime))
    {
        OSG_WARN << "osgTrilinear::HeadlessViewer::renderFrame: simulation time " << simulationTime
                 << " is not finite; no frame rendered" << std::endl;
        return FrameCapture();
    }
    return render(simulationTime, &frameNumber);
}

FrameCapture HeadlessViewer::render(double simulationTime, const unsigned int* chosenNumber)
{
    FrameCapture result;
    if (!_valid)
    {
        if (!_warnedInvalid)
            OSG_WARN << "osgTrilinear::HeadlessViewer: renderFrame() without a valid context"
                     << std::endl;
        _warnedInvalid = true;
        return result;
    }

    if (chosenNumber)
    {
        // The viewer's advance() counts the stamp on by one: set the number before it. Going
        // back would confuse what keeps state per frame (the database pager, the nodekit's
        // per-path grace frames).
        const unsigned int last = _viewer->getFrameStamp()->getFrameNumber();
        if (*chosenNumber <= last)
        {
            OSG_WARN << "osgTrilinear::HeadlessViewer::renderFrame: frame number " << *chosenNumber
                     << " is not above the last frame's " << last << "; no frame rendered"
                     << std::endl;
            return result;
        }
        _viewer->getFrameStamp()->setFrameNumber(*chosenNumber - 1);
    }
    _capture->request(_options.captureColor, _options.captureDepth);
    // (USE_REFERENCE_TIME: the simulation time is the viewer's clock.)
    _viewer->frame(simulationTime);
    ++_framesRendered;
    // In the threaded models frame() returns before the draw thread has finished the frame.
    const unsigned int frameNumber = _viewer->getFrameStamp()->getFrameNumber();
    if (!_capture->waitFor(frameNumber, _options.drawTimeoutSeconds, result))
    {
        OSG_WARN << "osgTrilinear::HeadlessViewer: frame " << frameNumber
                 << " was not drawn within " << _options.drawTimeoutSeconds << " s" << std::endl;
        return FrameCapture();
    }
    return result;
}

std::vector<FrameCapture>
HeadlessViewer::renderFrames(unsigned int count,
                             const std::function<void(unsigned int, HeadlessViewer&)>& beforeFrame)
{
    std::vector<FrameCapture> frames;
    frames.reserve(count);
    for (unsigned int i = 0; i < count; ++i)
    {
        if (beforeFrame)
            beforeFrame(i, *this);
        FrameCapture capture = renderFrame();
        if (!capture.drawn)
            break;
        frames.push_back(capture);
    }
    return frames;
}

GLInfo HeadlessViewer::getGLInfo() const
{
    return _context.valid() ? _context->getGLInfo() : GLInfo();
}

osg::ref_ptr<osg::Image> renderToImage(osg::Node* node, const RenderOptions& options)
{
    RenderOptions colorOptions = options;
    colorOptions.captureColor = true;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(colorOptions);
    if (!viewer->valid())
        return nullptr;
    viewer->setSceneData(node);
    return viewer->renderFrame().color;
}

bool renderToPNG(osg::Node* node, const std::string& path, const RenderOptions& options)
{
    osg::ref_ptr<osg::Image> image = renderToImage(node, options);
    return image.valid() && writePNG(image.get(), path);
}

namespace
{

/** Why path cannot be written, in the system's words: OSG's png plugin fails without a
 *  message. Opened for appending, so that an existing file is not truncated; a file this
 *  creates is removed again. */
std::string writeFailureReason(const std::string& path)
{
    const bool existed = ::access(path.c_str(), F_OK) == 0;
    errno = 0;
    if (std::FILE* file = std::fopen(path.c_str(), "ab"))
    {
        std::fclose(file);
        if (!existed)
            std::remove(path.c_str());
        return "the png plugin failed to encode the image";
    }
    return std::strerror(errno);
}

} // namespace

bool writePNG(const osg::Image* image, const std::string& path)
{
    if (!image || !image->data())
    {
        OSG_WARN << "osgTrilinear::writePNG: no image to write to " << path << std::endl;
        return false;
    }
    osgDB::ReaderWriter* png = osgDB::Registry::instance()->getReaderWriterForExtension("png");
    if (!png)
    {
        OSG_WARN << "osgTrilinear::writePNG: osgDB's png plugin is missing" << std::endl;
        return false;
    }
    const osgDB::ReaderWriter::WriteResult result = png->writeImage(*image, path);
    if (!result.success())
    {
        OSG_WARN << "osgTrilinear::writePNG: cannot write " << path << ": "
                 << (result.message().empty() ? writeFailureReason(path) : result.message())
                 << std::endl;
        return false;
    }
    return true;
}

} // namespace osgTrilinear
