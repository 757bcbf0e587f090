#include "DeformationCache.h"

#include <osgTrilinear/Bake>
#include <osgTrilinear/Capabilities>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/math/Compose>

#include "Convert.h"

#include <osg/GLExtensions>
#include <osg/Geometry>
#include <osg/LightModel>
#include <osg/Material>
#include <osg/Notify>
#include <osg/Switch>
#include <osgUtil/CullVisitor>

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

// The fixed-function lighting state that reaches the deformation node, resolved from the
// StateSets the cull visitor has pushed (OVERRIDE and PROTECTED as osg::State applies them).
struct Lighting
{
    bool enabled = false;
    int mask = 0;
    int colorMode = 0;
    bool localViewer = false;
    bool twoSided = false;
    bool program = false; ///< an osg::Program of the application's reaches the node
    bool separateSpecular = false;
};

// The shader's code for a material's colour mode (0 when colour material is off).
int colorModeIndex(const osg::Material* material)
{
    if (!material)
        return 0;
    switch (material->getColorMode())
    {
    case osg::Material::AMBIENT_AND_DIFFUSE:
        return 1;
    case osg::Material::AMBIENT:
        return 2;
    case osg::Material::DIFFUSE:
        return 3;
    case osg::Material::EMISSION:
        return 4;
    case osg::Material::SPECULAR:
        return 5;
    default:
        return 0;
    }
}

bool overrides(unsigned int current, unsigned int incoming)
{
    return !((current & osg::StateAttribute::OVERRIDE) &&
             !(incoming & osg::StateAttribute::PROTECTED));
}

Lighting resolveLighting(const osgUtil::StateGraph* sg)
{
    thread_local std::vector<const osg::StateSet*> chain;
    chain.clear();
    for (; sg; sg = sg->_parent)
        if (sg->_stateset)
            chain.push_back(sg->_stateset);
    std::reverse(chain.begin(), chain.end());

    const osg::StateAttribute::GLMode modes[9] = {GL_LIGHTING, GL_LIGHT0, GL_LIGHT1,
                                                  GL_LIGHT2,   GL_LIGHT3, GL_LIGHT4,
                                                  GL_LIGHT5,   GL_LIGHT6, GL_LIGHT7};
    unsigned int values[9];
    std::fill(values, values + 9, osg::StateAttribute::OFF);
    const osg::Material* material = nullptr;
    unsigned int materialValue = osg::StateAttribute::OFF;
    const osg::LightModel* lightModel = nullptr;
    unsigned int lightModelValue = osg::StateAttribute::OFF;
    bool program = false;
    unsigned int programValue = osg::StateAttribute::OFF;
    for (const osg::StateSet* ss : chain)
    {
        for (int m = 0; m < 9; ++m)
        {
            const unsigned int v = ss->getMode(modes[m]);
            if (!(v & osg::StateAttribute::INHERIT) && overrides(values[m], v))
                values[m] = v;
        }
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::MATERIAL))
            if (overrides(materialValue, p->second))
            {
                material = static_cast<const osg::Material*>(p->first.get());
                materialValue = p->second;
            }
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::PROGRAM))
            if (overrides(programValue, p->second))
            {
                program = true; // a StateSet keeps only an attribute's OVERRIDE/PROTECTED bits
                programValue = p->second;
            }
        if (const osg::StateSet::RefAttributePair* p =
                ss->getAttributePair(osg::StateAttribute::LIGHTMODEL))
            if (overrides(lightModelValue, p->second))
            {
                lightModel = static_cast<const osg::LightModel*>(p->first.get());
                lightModelValue = p->second;
            }
    }
    Lighting l;
    l.enabled = (values[0] & osg::StateAttribute::ON) != 0;
    for (int i = 0; i < 8; ++i)
        if (values[i + 1] & osg::StateAttribute::ON)
            l.mask |= 1 << i;
    l.colorMode = colorModeIndex(material);
    l.program = program;
    if (lightModel)
    {
        l.localViewer = lightModel->getLocalViewer();
        l.twoSided = lightModel->getTwoSided();
        l.separateSpecular =
            lightModel->getColorControl() == osg::LightModel::SEPARATE_SPECULAR_COLOR;
    }
    return l;
}

// The lighting state that StateSets below a deformation change, mirrored into the uniforms of
// the default program with the same OVERRIDE/PROTECTED flags: uniforms inherit down the graph
// like modes, so each drawable sees the state that applies to it.
class LightingUniformVisitor : public osg::NodeVisitor
{
public:
    LightingUniformVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    void apply(osg::Node& node) override
    {
        if (node.getStateSet())
            mirror(*node.getStateSet());
        traverse(node);
    }

    void apply(osg::Drawable& drawable) override
    {
        if (drawable.getStateSet())
            mirror(*drawable.getStateSet());
    }

private:
    static void setUniform(osg::StateSet& ss, const char* name, int value, unsigned int flags,
                           bool isBool)
    {
        osg::Uniform* u = ss.getUniform(name);
        if (!u)
        {
            u = isBool ? new osg::Uniform(name, value != 0) : new osg::Uniform(name, value);
            ss.addUniform(u,
                          flags & (osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED));
        }
        else if (isBool)
            u->set(value != 0);
        else
            u->set(value);
    }

    void mirror(osg::StateSet& ss)
    {
        const unsigned int lighting = ss.getMode(GL_LIGHTING);
        if (!(lighting & osg::StateAttribute::INHERIT))
            setUniform(ss, "osgTrilinear_lightingEnabled",
                       (lighting & osg::StateAttribute::ON) ? 1 : 0, lighting, true);
        for (int i = 0; i < 8; ++i)
        {
            const unsigned int v = ss.getMode(GL_LIGHT0 + i);
            if (!(v & osg::StateAttribute::INHERIT))
            {
                const std::string name = "osgTrilinear_light" + std::to_string(i);
                setUniform(ss, name.c_str(), (v & osg::StateAttribute::ON) ? 1 : 0, v, true);
            }
        }
        if (const osg::StateSet::RefAttributePair* p =
                ss.getAttributePair(osg::StateAttribute::MATERIAL))
            setUniform(ss, "osgTrilinear_colorMode",
                       colorModeIndex(static_cast<const osg::Material*>(p->first.get())), p->second,
                       false);
        if (const osg::StateSet::RefAttributePair* p =
                ss.getAttributePair(osg::StateAttribute::LIGHTMODEL))
        {
            const osg::LightModel* model = static_cast<const osg::LightModel*>(p->first.get());
            setUniform(ss, "osgTrilinear_localViewer", model->getLocalViewer() ? 1 : 0, p->second,
                       true);
            setUniform(ss, "osgTrilinear_twoSided", model->getTwoSided() ? 1 : 0, p->second, true);
            const bool separate =
                model->getColorControl() == osg::LightModel::SEPARATE_SPECULAR_COLOR;
            setUniform(ss, "osgTrilinear_separateSpecular", separate ? 1 : 0, p->second, true);
            if (ss.getMode(GL_COLOR_SUM) & osg::StateAttribute::INHERIT)
                ss.setMode(GL_COLOR_SUM,
                           (separate ? osg::StateAttribute::ON : osg::StateAttribute::OFF) |
                               (p->second &
                                (osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED)));
            if (ss.getMode(GL_VERTEX_PROGRAM_TWO_SIDE) & osg::StateAttribute::INHERIT)
                ss.setMode(
                    GL_VERTEX_PROGRAM_TWO_SIDE,
                    (model->getTwoSided() ? osg::StateAttribute::ON : osg::StateAttribute::OFF) |
                        (p->second &
                         (osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED)));
        }
    }
};

// What a subgraph's CPU-deformed copy depends on: its structure, matrices, deformation
// revisions, switch values and vertex arrays.
class SignatureVisitor : public osg::NodeVisitor
{
public:
    SignatureVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    std::size_t hash = 1469598103934665603ull;

    void mix(std::size_t v) { hash = (hash ^ v) * 1099511628211ull; }
    void mix(double d)
    {
        std::size_t v = 0;
        std::memcpy(&v, &d, sizeof(v) < sizeof(d) ? sizeof(v) : sizeof(d));
        mix(v);
    }

    void apply(osg::Node& node) override
    {
        mix(reinterpret_cast<std::size_t>(&node));
        mix(std::size_t(node.getNodeMask()));
        traverse(node);
    }

    void apply(osg::Group& group) override
    {
        mix(std::size_t(group.getNumChildren()));
        apply(static_cast<osg::Node&>(group));
    }

    void apply(osg::Switch& node) override
    {
        for (bool on : node.getValueList())
            mix(std::size_t(on));
        apply(static_cast<osg::Group&>(node));
    }

    void apply(osg::Transform& transform) override
    {
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(&transform))
            mix(std::size_t(d->getRevision()));
        else
        {
            osg::Matrixd m;
            transform.computeLocalToWorldMatrix(m, this);
            for (int i = 0; i < 16; ++i)
                mix(m.ptr()[i]);
        }
        apply(static_cast<osg::Group&>(transform));
    }

    void apply(osg::Drawable& drawable) override
    {
        mix(reinterpret_cast<std::size_t>(&drawable));
        if (const osg::Geometry* g = drawable.asGeometry())
            if (const osg::Array* v = g->getVertexArray())
            {
                mix(reinterpret_cast<std::size_t>(v));
                mix(std::size_t(v->getModifiedCount()));
                mix(std::size_t(v->getNumElements()));
            }
    }
};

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
    auto add = [&v](osg::Uniform* u)
    {
        u->setDataVariance(osg::Object::DYNAMIC);
        v.stateSet->addUniform(u);
        return u;
    };
    v.normalMethod =
        add(new osg::Uniform("osgTrilinear_normalMethod", int(DeformationNode::DIRECT)));
    if (entry.parent)
        return v; // a nested path inherits the rest from the outermost path's StateSet
    v.stateSet->addUniform(new osg::Uniform("osgTrilinear_grid", int(getGridTextureUnit())));
    v.outerModelView =
        add(new osg::Uniform(osg::Uniform::FLOAT_MAT4, "osgTrilinear_outerModelView"));
    v.lightingEnabled = add(new osg::Uniform("osgTrilinear_lightingEnabled", false));
    for (int i = 0; i < 8; ++i)
        v.lights[i] =
            add(new osg::Uniform(("osgTrilinear_light" + std::to_string(i)).c_str(), false));
    v.colorMode = add(new osg::Uniform("osgTrilinear_colorMode", 0));
    v.localViewer = add(new osg::Uniform("osgTrilinear_localViewer", false));
    v.twoSided = add(new osg::Uniform("osgTrilinear_twoSided", false));
    v.separateSpecular = add(new osg::Uniform("osgTrilinear_separateSpecular", false));
    v.stateSet->setMode(GL_COLOR_SUM, osg::StateAttribute::OFF);
    v.stateSet->setMode(GL_VERTEX_PROGRAM_TWO_SIDE, osg::StateAttribute::OFF);
    return v;
}

void DeformationCache::cullOnCpu(DeformationNode& node, osgUtil::CullVisitor& cv)
{
    // Everything below is deformed into this node's parent space by the exact nested
    // evaluation; the copy is culled and drawn as plain geometry.
    SignatureVisitor signature;
    signature.mix(std::size_t(node.getRevision()));
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        node.getChild(i)->accept(signature);
    osg::ref_ptr<osg::Node> baked;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(cacheMutex());
        const unsigned int frame = cv.getFrameStamp() ? cv.getFrameStamp()->getFrameNumber() : 0;
        std::shared_ptr<DeformationPath> entry = find(cv.getNodePath(), frame);
        if (!entry->baked || entry->bakedSignature != signature.hash)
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
            entry->bakedSignature = signature.hash;
            ++g_compositions;
        }
        baked = entry->baked;
    }
    baked->accept(cv);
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

        setIfChanged(*v->normalMethod, int(resolveNormalMethod(cv.getNodePath())));
        if (!entry->parent)
        {
            // The outermost deformation's model-view matrix carries the camera and the linear
            // transforms above it, and the lighting state reaching it; nested paths inherit both.
            setIfChanged(*v->outerModelView, osg::Matrixf(modelView));
            const Lighting lighting = resolveLighting(cv.getCurrentStateGraph());
            setIfChanged(*v->lightingEnabled, lighting.enabled);
            for (int i = 0; i < 8; ++i)
                setIfChanged(*v->lights[i], (lighting.mask & (1 << i)) != 0);
            setIfChanged(*v->colorMode, lighting.colorMode);
            setIfChanged(*v->localViewer, lighting.localViewer);
            // The default program only where the application has none of its own above; its
            // own program must call the deformation functions (addDeformationShaders()).
            const bool useDefault = !lighting.program;
            if (useDefault != v->defaultProgram || !v->programChecked)
            {
                if (useDefault)
                    v->stateSet->setAttributeAndModes(getDefaultProgram(entry->mode));
                else
                    v->stateSet->removeAttribute(osg::StateAttribute::PROGRAM);
                v->defaultProgram = useDefault;
                v->programChecked = true;
            }
            bool separate = false;
            v->separateSpecular->get(separate);
            if (separate != lighting.separateSpecular)
            {
                v->separateSpecular->set(lighting.separateSpecular);
                v->stateSet->setMode(GL_COLOR_SUM, lighting.separateSpecular
                                                       ? osg::StateAttribute::ON
                                                       : osg::StateAttribute::OFF);
            }
            bool twoSided = false;
            v->twoSided->get(twoSided);
            if (twoSided != lighting.twoSided)
            {
                v->twoSided->set(lighting.twoSided);
                v->stateSet->setMode(GL_VERTEX_PROGRAM_TWO_SIDE, lighting.twoSided
                                                                     ? osg::StateAttribute::ON
                                                                     : osg::StateAttribute::OFF);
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
    LightingUniformVisitor visitor;
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        node.getChild(i)->accept(visitor);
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
