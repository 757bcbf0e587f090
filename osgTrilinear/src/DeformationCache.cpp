#include "DeformationCache.h"

#include <osgTrilinear/Bake>
#include <osgTrilinear/Capabilities>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/math/Compose>

#include "Convert.h"
#include "LightingState.h"
#include "SubgraphSignature.h"

#include <osg/GLExtensions>
#include <osg/Geometry>
#include <osg/LightModel>
#include <osg/Material>
#include <osg/Notify>
#include <osg/Switch>
#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>
#include <osgUtil/PolytopeIntersector>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <algorithm>
#include <atomic>
#include <cstring>

namespace osgTrilinear
{

using namespace convert;

namespace
{

// One lock for every deformation cache: cull threads of several cameras may meet on the same
// path (its parent entries belong to other nodes), and composing is rare.
OpenThreads::Mutex& cacheMutex()
{
    static OpenThreads::Mutex mutex;
    return mutex;
}

std::atomic<unsigned int> g_compositions{0};
std::atomic<unsigned int> g_uploads{0};

// The non-linear deformations entered by the cull visitors of this thread, innermost last.
struct Active
{
    const osgUtil::CullVisitor* cv;
    std::shared_ptr<DeformationPath> path;
};
thread_local std::vector<Active> t_active;

std::shared_ptr<DeformationPath> activeParent(const osgUtil::CullVisitor* cv)
{
    for (auto it = t_active.rbegin(); it != t_active.rend(); ++it)
        if (it->cv == cv)
            return it->path;
    return nullptr;
}

// Uniform::set() marks a uniform modified, and the draw applies it again: only on change.
template <typename T> void setIfChanged(osg::Uniform& uniform, const T& value)
{
    T current;
    if (!uniform.get(current) || !(current == value))
        uniform.set(value);
}

// Paths unseen for this many frames are dropped.
const unsigned int PruneAfterFrames = 240;

} // namespace

DeformationNode::NormalMethod resolveNormalMethod(const osg::NodePath& path)
{
    for (auto it = path.rbegin(); it != path.rend(); ++it)
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(*it))
            if (d->getNormalMethod() != DeformationNode::INHERIT_NORMAL_METHOD)
                return d->getNormalMethod();
    return DeformationNode::DIRECT;
}

namespace
{

// Whether this context runs the GPU path; warns once per context that cannot.
bool useGpu(const osgUtil::CullVisitor& cv)
{
    if (getCpuDeformationForced())
        return false;
    const unsigned int contextID = cv.getState() ? cv.getState()->getContextID() : 0;
    if (!osg::GLExtensions::Get(contextID, false))
        return false; // extensions unknown yet: draw on the CPU this once
    if (isGpuPathSupported(contextID))
        return true;
    static OpenThreads::Mutex mutex;
    static std::vector<unsigned int> warned;
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(mutex);
    if (std::find(warned.begin(), warned.end(), contextID) == warned.end())
    {
        warned.push_back(contextID);
        const osg::GLExtensions* ext = osg::GLExtensions::Get(contextID, false);
        OSG_WARN << "osgTrilinear: the GL context " << contextID << " (OpenGL " << ext->glVersion
                 << ", GLSL " << ext->glslLanguageVersion
                 << ") lacks what the GPU path needs (OpenGL 3.0, GLSL 1.30, "
                 << "3D textures); non-linear deformations are applied on the CPU" << std::endl;
    }
    return false;
}

} // namespace

DeformationStatistics getDeformationStatistics()
{
    DeformationStatistics s;
    s.compositions = g_compositions.load();
    s.uploads = g_uploads.load();
    return s;
}

void resetDeformationStatistics()
{
    g_compositions = 0;
    g_uploads = 0;
}

std::shared_ptr<DeformationPath> DeformationCache::find(const osg::NodePath& path,
                                                        unsigned int frame)
{
    for (const std::shared_ptr<DeformationPath>& p : _paths)
        if (p->path == path)
        {
            p->lastFrame = frame;
            return p;
        }
    // Drop paths that no traversal has reached for a while (removed parents, closed views).
    if (frame - _lastPrune > PruneAfterFrames)
    {
        _lastPrune = frame;
        _paths.erase(std::remove_if(_paths.begin(), _paths.end(),
                                    [frame](const std::shared_ptr<DeformationPath>& p)
                                    { return frame - p->lastFrame > PruneAfterFrames; }),
                     _paths.end());
    }
    auto p = std::make_shared<DeformationPath>();
    p->path = path;
    p->lastFrame = frame;
    _paths.push_back(p);
    return p;
}

void DeformationCache::compose(DeformationNode& node, DeformationPath& entry,
                               const osg::Matrixd& between)
{
    const math::Grid& own = node.getGrid();
    if (!entry.parent)
    {
        entry.composed = own;
        entry.error = 0.0;
        entry.capped = false;
    }
    else
    {
        // The linear transforms between the two deformations compose exactly with this grid;
        // the parent's grid is then sampled at a resolution that bounds the error.
        math::Grid local;
        math::compose(toMath(between), own, local);
        math::ComposeResult result;
        const math::Status status =
            math::compose(entry.parent->composed, local, math::ComposeOptions(), result);
        if (!status)
        {
            OSG_WARN << "osgTrilinear: composing " << node.className() << " \"" << node.getName()
                     << "\" with the deformations above it failed: " << status.message()
                     << std::endl;
            return;
        }
        if (result.capped && !entry.capped)
            OSG_NOTICE << "osgTrilinear: the composition of " << node.className() << " \""
                       << node.getName() << "\" reached the resolution cap; error " << result.error
                       << " over tolerance " << result.tolerance << std::endl;
        entry.composed = std::move(result.grid);
        entry.error = result.error;
        entry.capped = result.capped;
    }
    // One program evaluates the whole path: the outermost deformation's mode decides.
    const DeformationPath* root = &entry;
    while (root->parent)
        root = root->parent.get();
    entry.mode = root == &entry ? node.getEvaluationMode() : root->mode;
    ++entry.version;
    ++g_compositions;
    upload(entry);
}

void DeformationCache::upload(DeformationPath& entry)
{
    const math::Grid& g = entry.composed;
    const math::IVec3 n = g.resolution();
    const int s = n.x + 1, t = n.y + 1, r = n.z + 1;
    if (!entry.image || entry.image->s() != s || entry.image->t() != t || entry.image->r() != r)
    {
        entry.image = new osg::Image;
        entry.image->allocateImage(s, t, r, GL_RGBA, GL_FLOAT);
        entry.image->setInternalTextureFormat(GL_RGBA32F_ARB);
        entry.image->setDataVariance(osg::Object::DYNAMIC);
        if (!entry.texture)
        {
            entry.texture = new osg::Texture3D;
            entry.texture->setDataVariance(osg::Object::DYNAMIC);
            entry.texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
            entry.texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
            entry.texture->setWrap(osg::Texture::WRAP_R, osg::Texture::CLAMP_TO_EDGE);
            entry.texture->setResizeNonPowerOfTwoHint(false);
            entry.texture->setUseHardwareMipMapGeneration(false);
            entry.texture->setUnRefImageDataAfterApply(false);
            entry.texture->setInternalFormat(GL_RGBA32F_ARB);
            entry.texture->setSourceFormat(GL_RGBA);
            entry.texture->setSourceType(GL_FLOAT);
        }
        entry.texture->setImage(entry.image.get());
    }
    const osg::Texture::FilterMode filter =
        entry.mode == DeformationNode::HARDWARE ? osg::Texture::LINEAR : osg::Texture::NEAREST;
    entry.texture->setFilter(osg::Texture::MIN_FILTER, filter);
    entry.texture->setFilter(osg::Texture::MAG_FILTER, filter);

    float* data = reinterpret_cast<float*>(entry.image->data());
    for (const math::Vec3& p : g.points())
    {
        *data++ = float(p.x);
        *data++ = float(p.y);
        *data++ = float(p.z);
        *data++ = 1.0f;
    }
    entry.image->dirty();
    ++g_uploads;

    if (!entry.resolution)
    {
        entry.resolution = new osg::Uniform(osg::Uniform::INT_VEC3, "osgTrilinear_resolution");
        entry.domainMin = new osg::Uniform("osgTrilinear_domainMin", osg::Vec3f());
        entry.domainScale = new osg::Uniform("osgTrilinear_domainScale", osg::Vec3f());
        for (osg::Uniform* u :
             {entry.resolution.get(), entry.domainMin.get(), entry.domainScale.get()})
            u->setDataVariance(osg::Object::DYNAMIC);
    }
    entry.resolution->set(n.x, n.y, n.z);
    entry.domainMin->set(osg::Vec3f(toOsg(g.domain().min)));
    entry.domainScale->set(osg::Vec3f(toOsg(math::Vec3(n) / g.domain().size())));
}

DeformationPath::View& DeformationCache::view(DeformationPath& entry,
                                              const osgUtil::CullVisitor& cv)
{
    DeformationPath::View& v = entry.views[&cv];
    if (v.stateSet)
        return v;
    v.stateSet = new osg::StateSet;
    // DYNAMIC: the viewer's threading models hold the next frame back until these are drawn.
    v.stateSet->setDataVariance(osg::Object::DYNAMIC);
    if (entry.parent)
        return v; // a nested path inherits the rest from the outermost path's StateSet
    v.stateSet->addUniform(new osg::Uniform("osgTrilinear_grid", int(getGridTextureUnit())));
    v.outerModelView = new osg::Uniform(osg::Uniform::FLOAT_MAT4, "osgTrilinear_outerModelView");
    v.outerModelView->setDataVariance(osg::Object::DYNAMIC);
    v.stateSet->addUniform(v.outerModelView.get());
    return v;
}

void DeformationCache::cullOnCpu(DeformationNode& node, osgUtil::CullVisitor& cv)
{
    // Everything below is deformed into this node's parent space by the exact nested
    // evaluation; the copy is culled and drawn as plain geometry.
    const std::size_t signature = subgraphSignature(node);
    osg::ref_ptr<osg::Node> baked;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
        const unsigned int frame = cv.getFrameStamp() ? cv.getFrameStamp()->getFrameNumber() : 0;
        std::shared_ptr<DeformationPath> entry = find(cv.getNodePath(), frame);
        if (!entry->baked || entry->bakedSignature != signature)
        {
            osg::ref_ptr<osg::Group> group = new osg::Group;
            osg::ref_ptr<const DeformationNode> keep = &node;
            const DeformationNode::NormalMethod method = resolveNormalMethod(cv.getNodePath());
            for (unsigned int i = 0; i < node.getNumChildren(); ++i)
            {
                const PointMap map = [keep](const osg::Vec3d& x) { return keep->deform(x); };
                group->addChild(bakeDeformations(*node.getChild(i), map, method).get());
            }
            entry->baked = group;
            entry->bakedSignature = signature;
            ++g_compositions;
        }
        baked = entry->baked;
    }
    baked->accept(cv);
}

namespace
{

// Hits on the baked copy report the originals: drawable and node path.
template <class Hit> void restoreOrigins(Hit& hit, const BakeOrigins& origins)
{
    auto d = origins.find(hit.drawable.get());
    if (d == origins.end())
        return;
    hit.drawable = static_cast<osg::Drawable*>(d->second);
    for (osg::Node*& n : hit.nodePath)
    {
        auto o = origins.find(n);
        if (o != origins.end())
            n = o->second;
    }
}

template <class Intersector>
bool restoreOrigins(osgUtil::Intersector* intersector, const BakeOrigins& origins)
{
    Intersector* typed = dynamic_cast<Intersector*>(intersector);
    if (!typed)
        return false;
    // Rebuilt rather than edited in place: the set may order by the fields that change.
    typename Intersector::Intersections& hits = typed->getIntersections();
    std::vector<typename Intersector::Intersection> all(hits.begin(), hits.end());
    hits.clear();
    for (typename Intersector::Intersection& hit : all)
    {
        restoreOrigins(hit, origins);
        hits.insert(hit);
    }
    return true;
}

} // namespace

void DeformationCache::intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv)
{
    const std::size_t signature = subgraphSignature(node);
    osg::ref_ptr<osg::Node> baked;
    std::shared_ptr<const BakeOrigins> origins;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
        if (!_pickBaked || _pickSignature != signature)
        {
            auto map = std::make_shared<BakeOrigins>();
            osg::ref_ptr<osg::Group> group = new osg::Group;
            osg::ref_ptr<const DeformationNode> keep = &node;
            const PointMap deform = [keep](const osg::Vec3d& x) { return keep->deform(x); };
            for (unsigned int i = 0; i < node.getNumChildren(); ++i)
                group->addChild(bakeDeformations(*node.getChild(i), deform,
                                                 DeformationNode::INHERIT_NORMAL_METHOD, map.get())
                                    .get());
            _pickBaked = group;
            _pickOrigins = map;
            _pickSignature = signature;
        }
        baked = _pickBaked;
        origins = _pickOrigins;
    }
    baked->accept(iv);
    osgUtil::Intersector* root = iv.getIntersector();
    if (!restoreOrigins<osgUtil::LineSegmentIntersector>(root, *origins))
        restoreOrigins<osgUtil::PolytopeIntersector>(root, *origins);
}

bool DeformationCache::usesGpu(const osgUtil::CullVisitor& cv) const
{
    return useGpu(cv);
}

void DeformationCache::cull(DeformationNode& node, osgUtil::CullVisitor& cv)
{
    if (!useGpu(cv))
    {
        cullOnCpu(node, cv);
        return;
    }
    const unsigned int frame = cv.getFrameStamp() ? cv.getFrameStamp()->getFrameNumber() : 0;
    const osg::Matrixd modelView = *cv.getModelViewMatrix();
    std::shared_ptr<DeformationPath> entry;
    DeformationPath::View* v = nullptr;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
        entry = find(cv.getNodePath(), frame);
        std::shared_ptr<DeformationPath> parent = activeParent(&cv);
        if (!parent)
            prepareSubgraph(node);
        // Below another non-linear deformation the model-view matrix holds only the linear
        // transforms between the two (the parent pushed an absolute identity).
        const osg::Matrixd between = parent ? modelView : osg::Matrixd();
        if (!entry->composedOnce || entry->parent != parent ||
            entry->ownRevision != node.getRevision() ||
            (parent && (entry->parentVersion != parent->version || entry->between != between)))
        {
            // A path that becomes outermost (or nested) needs StateSets of the other kind: an
            // outermost one carries the model-view matrix and the lighting, a nested one inherits.
            if (entry->composedOnce && bool(entry->parent) != bool(parent))
                entry->views.clear();
            entry->parent = parent;
            entry->parentVersion = parent ? parent->version : 0;
            entry->ownRevision = node.getRevision();
            entry->between = between;
            entry->composedOnce = true;
            compose(node, *entry, between);
        }
        if (!entry->texture)
            return; // composition failed: nothing valid to draw with
        v = &view(*entry, cv);
        if (v->version != entry->version || !v->bound)
        {
            // The texture object and the uniforms of a path only change with a new composition.
            v->stateSet->setTextureAttribute(getGridTextureUnit(), entry->texture.get());
            for (osg::Uniform* u :
                 {entry->resolution.get(), entry->domainMin.get(), entry->domainScale.get()})
                v->stateSet->addUniform(u);
            v->version = entry->version;
            v->bound = true;
        }

        const int normalMethod = int(resolveNormalMethod(cv.getNodePath()));
        if (normalMethod != v->normalMethod)
        {
            setDefineValue(*v->stateSet, "OSGTRILINEAR_NORMAL_METHOD", normalMethod);
            v->normalMethod = normalMethod;
        }
        if (!entry->parent)
        {
            // The outermost deformation's model-view matrix carries the camera and the linear
            // transforms above it, and the lighting state reaching it; nested paths inherit both.
            setIfChanged(*v->outerModelView, osg::Matrixf(modelView));
            const LightingState lighting = resolveLighting(cv.getCurrentStateGraph());
            if (!v->lightingSet || !(lighting == v->lighting))
            {
                applyLightingDefines(*v->stateSet, lighting);
                // The default program only where the application has none of its own above; its
                // own program must call the deformation functions (addDeformationShaders()).
                if (lighting.program)
                    v->stateSet->removeAttribute(osg::StateAttribute::PROGRAM);
                else
                    v->stateSet->setAttributeAndModes(getDefaultProgram(entry->mode));
                v->lighting = lighting;
                v->lightingSet = true;
            }
        }
    }

    // Near and far planes from the deformed bound, once for the outermost deformation: below
    // it the model-view matrices do not reach eye space.
    const osgUtil::CullVisitor::ComputeNearFarMode nearFarMode = cv.getComputeNearFarMode();
    if (!entry->parent && nearFarMode != osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR)
    {
        node.getBound();
        const osg::BoundingBoxd& box = node.getDeformedBox();
        if (box.valid())
            cv.updateCalculatedNearFar(modelView, osg::BoundingBox(box._min, box._max));
    }

    // Culling below works in a space it cannot see (the shader deforms later): switch it off
    // for the subtree; the node itself was culled against its deformed bound.
    osg::CullingSet& projection = cv.getProjectionCullingStack().back();
    const osg::CullingSet::Mask savedMask = projection.getCullingMask();
    if (!entry->parent)
    {
        projection.setCullingMask(0);
        cv.setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    }

    cv.pushStateSet(v->stateSet.get());
    static const osg::ref_ptr<osg::RefMatrix> identity = new osg::RefMatrix;
    cv.pushModelViewMatrix(identity.get(), osg::Transform::ABSOLUTE_RF);
    t_active.push_back(Active{&cv, entry});

    node.osg::Transform::traverse(cv);

    t_active.pop_back();
    cv.popModelViewMatrix();
    cv.popStateSet();
    if (!entry->parent)
    {
        cv.setComputeNearFarMode(nearFarMode);
        projection.setCullingMask(savedMask);
    }
}

void DeformationCache::dirtySubgraphState()
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
    _preparedChildren.clear();
    _preparedChildren.push_back(nullptr); // matches no child list: mirrored again at the next cull
}

void DeformationCache::prepareSubgraph(DeformationNode& node)
{
    // Once, and again when the children change.
    bool same = _preparedChildren.size() == node.getNumChildren();
    for (unsigned int i = 0; same && i < node.getNumChildren(); ++i)
        same = _preparedChildren[i] == node.getChild(i);
    if (same)
        return;
    _preparedChildren.resize(node.getNumChildren());
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        _preparedChildren[i] = node.getChild(i);
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        mirrorLightingState(*node.getChild(i));
}

void DeformationCache::resizeGLObjectBuffers(unsigned int maxSize)
{
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
    for (const std::shared_ptr<DeformationPath>& p : _paths)
    {
        if (p->texture)
            p->texture->resizeGLObjectBuffers(maxSize);
        for (auto& v : p->views)
            v.second.stateSet->resizeGLObjectBuffers(maxSize);
        if (p->baked)
            p->baked->resizeGLObjectBuffers(maxSize);
    }
}

void DeformationCache::releaseGLObjects(osg::State* state) const
{
    // The StateSets pushed in cull carry the default program and the grid textures: release
    // them with the node, or a context created later under the same ID would meet stale names.
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
    for (const std::shared_ptr<DeformationPath>& p : _paths)
    {
        if (p->texture)
            p->texture->releaseGLObjects(state);
        for (const auto& v : p->views)
            v.second.stateSet->releaseGLObjects(state);
        if (p->baked)
            p->baked->releaseGLObjects(state);
    }
}

} // namespace osgTrilinear
