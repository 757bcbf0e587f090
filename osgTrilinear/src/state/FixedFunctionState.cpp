// SPDX-License-Identifier: MIT
#include "state/FixedFunctionState.h"

#include "Fnv1a.h"

#include <osg/Billboard>
#include <osg/Fog>
#include <osg/Geometry>
#include <osg/Group>
#include <osg/LOD>
#include <osg/LightModel>
#include <osg/Material>
#include <osg/NodeVisitor>
#include <osg/Point>
#include <osg/TexGen>
#include <osg/Transform>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#ifndef GL_RESCALE_NORMAL
#define GL_RESCALE_NORMAL 0x803A
#endif
#ifndef GL_TEXTURE_RECTANGLE
#define GL_TEXTURE_RECTANGLE 0x84F5
#endif
#ifndef GL_TEXTURE_CUBE_MAP
#define GL_TEXTURE_CUBE_MAP 0x8513
#endif
#ifndef GL_VERTEX_PROGRAM_POINT_SIZE
#define GL_VERTEX_PROGRAM_POINT_SIZE 0x8642
#endif

namespace osgTrilinear
{

namespace
{

const unsigned int OverrideBits = osg::StateAttribute::OVERRIDE | osg::StateAttribute::PROTECTED;

// The GL modes that writeFixedFunctionDefines() sets on a StateSet, remembered in a define no
// shader imports, so that they can be taken back when the state they follow changes.
const char* const OwnedModesDefine = "OSGTRILINEAR_MIRRORED_MODES";
const GLenum OwnedModes[3] = {GL_VERTEX_PROGRAM_TWO_SIDE, GL_COLOR_SUM,
                              GL_VERTEX_PROGRAM_POINT_SIZE};

const GLenum TextureTargets[5] = {GL_TEXTURE_1D, GL_TEXTURE_2D, GL_TEXTURE_3D, GL_TEXTURE_CUBE_MAP,
                                  GL_TEXTURE_RECTANGLE};
const GLenum TexGenModes[4] = {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T, GL_TEXTURE_GEN_R,
                               GL_TEXTURE_GEN_Q};

struct DefineNames
{
    std::string names[FIXED_FUNCTION_DEFINE_COUNT];

    DefineNames()
    {
        const char* fixed[] = {"LIGHTING",
                               "LIGHT0",
                               "LIGHT1",
                               "LIGHT2",
                               "LIGHT3",
                               "LIGHT4",
                               "LIGHT5",
                               "LIGHT6",
                               "LIGHT7",
                               "COLOR_MODE",
                               "LOCAL_VIEWER",
                               "TWO_SIDED",
                               "SEPARATE_SPECULAR",
                               "NORMALIZE",
                               "RESCALE_NORMAL",
                               "FOG_COORDINATE",
                               "POINT_ATTENUATION"};
        for (int i = 0; i < DEFINE_TEXUNIT0; ++i)
            names[i] = std::string("OSGTRILINEAR_") + fixed[i];
        for (int u = 0; u < FixedFunctionTextureUnits; ++u)
        {
            names[DEFINE_TEXUNIT0 + u] = "OSGTRILINEAR_TEXUNIT" + std::to_string(u);
            names[DEFINE_TEXGEN_MODE0 + u] = "OSGTRILINEAR_TEXGEN_MODE" + std::to_string(u);
            names[DEFINE_TEXGEN_COORDS0 + u] = "OSGTRILINEAR_TEXGEN_COORDS" + std::to_string(u);
        }
    }
};

const DefineNames& defineNames()
{
    static const DefineNames names;
    return names;
}

int colorModeIndex(const osg::Material& material)
{
    switch (material.getColorMode())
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

bool hasPointAttenuation(const osg::Point& point)
{
    return point.getDistanceAttenuation() != osg::Vec3(1.0f, 0.0f, 0.0f);
}

void setFrom(DefineValue& d, int value, unsigned int flags)
{
    d.set = true;
    d.value = value;
    d.flags = flags & OverrideBits;
}

// A GL mode as a flag define, if the StateSet sets it.
void modeDefine(const osg::StateSet& ss, GLenum mode, DefineValue& d)
{
    const unsigned int v = ss.getMode(mode);
    if (!(v & osg::StateAttribute::INHERIT))
        setFrom(d, (v & osg::StateAttribute::ON) ? 1 : 0, v);
}

// Several texture modes of a unit as one bit mask, if the StateSet sets any of them (the others
// count as off then: OSG's StateSets set them together).
void textureModesDefine(const osg::StateSet& ss, unsigned int unit, const GLenum* modes, int count,
                        bool anyAsOne, DefineValue& d)
{
    int mask = 0;
    unsigned int flags = 0;
    bool set = false;
    for (int i = 0; i < count; ++i)
    {
        const unsigned int v = ss.getTextureMode(unit, modes[i]);
        if (v & osg::StateAttribute::INHERIT)
            continue;
        set = true;
        flags |= v;
        if (v & osg::StateAttribute::ON)
            mask |= 1 << i;
    }
    if (set)
        setFrom(d, anyAsOne ? (mask ? 1 : 0) : mask, flags);
}

bool overrides(unsigned int current, unsigned int incoming)
{
    return !((current & osg::StateAttribute::OVERRIDE) &&
             !(incoming & osg::StateAttribute::PROTECTED));
}

} // namespace

const char* fixedFunctionDefineName(int index)
{
    return defineNames().names[index].c_str();
}

FixedFunctionDefines collectFixedFunctionDefines(const osg::StateSet& ss)
{
    FixedFunctionDefines d;
    modeDefine(ss, GL_LIGHTING, d[DEFINE_LIGHTING]);
    for (int i = 0; i < 8; ++i)
        modeDefine(ss, GL_LIGHT0 + i, d[DEFINE_LIGHT0 + i]);
    modeDefine(ss, GL_NORMALIZE, d[DEFINE_NORMALIZE]);
    modeDefine(ss, GL_RESCALE_NORMAL, d[DEFINE_RESCALE_NORMAL]);
    if (const osg::StateSet::RefAttributePair* p =
            ss.getAttributePair(osg::StateAttribute::MATERIAL))
        setFrom(d[DEFINE_COLOR_MODE], colorModeIndex(static_cast<const osg::Material&>(*p->first)),
                p->second);
    if (const osg::StateSet::RefAttributePair* p =
            ss.getAttributePair(osg::StateAttribute::LIGHTMODEL))
    {
        const osg::LightModel& model = static_cast<const osg::LightModel&>(*p->first);
        setFrom(d[DEFINE_LOCAL_VIEWER], model.getLocalViewer(), p->second);
        setFrom(d[DEFINE_TWO_SIDED], model.getTwoSided(), p->second);
        setFrom(d[DEFINE_SEPARATE_SPECULAR],
                model.getColorControl() == osg::LightModel::SEPARATE_SPECULAR_COLOR, p->second);
    }
    if (const osg::StateSet::RefAttributePair* p = ss.getAttributePair(osg::StateAttribute::FOG))
        setFrom(d[DEFINE_FOG_COORDINATE],
                static_cast<const osg::Fog&>(*p->first).getFogCoordinateSource() ==
                    osg::Fog::FOG_COORDINATE,
                p->second);
    if (const osg::StateSet::RefAttributePair* p = ss.getAttributePair(osg::StateAttribute::POINT))
        setFrom(d[DEFINE_POINT_ATTENUATION],
                hasPointAttenuation(static_cast<const osg::Point&>(*p->first)), p->second);
    const unsigned int units = std::min<unsigned int>(
        FixedFunctionTextureUnits,
        std::max(ss.getTextureModeList().size(), ss.getTextureAttributeList().size()));
    for (unsigned int u = 0; u < units; ++u)
    {
        textureModesDefine(ss, u, TextureTargets, 5, true, d[DEFINE_TEXUNIT0 + u]);
        textureModesDefine(ss, u, TexGenModes, 4, false, d[DEFINE_TEXGEN_COORDS0 + u]);
        if (const osg::StateSet::RefAttributePair* p =
                ss.getTextureAttributePair(u, osg::StateAttribute::TEXGEN))
            setFrom(d[DEFINE_TEXGEN_MODE0 + u],
                    texGenModeIndex(static_cast<const osg::TexGen&>(*p->first)), p->second);
    }
    return d;
}

void inheritFixedFunctionDefines(FixedFunctionDefines& resolved, const FixedFunctionDefines& below)
{
    for (int i = 0; i < FIXED_FUNCTION_DEFINE_COUNT; ++i)
        if (below[i].set && (!resolved[i].set || overrides(resolved[i].flags, below[i].flags)))
            resolved[i] = below[i];
}

void writeFixedFunctionDefines(osg::StateSet& ss, const FixedFunctionDefines& d)
{
    // Take back the modes set last time, then decide again.
    if (const osg::StateSet::DefinePair* owned = ss.getDefinePair(OwnedModesDefine))
    {
        const int bits = std::atoi(owned->first.c_str());
        for (int i = 0; i < 3; ++i)
            if (bits & (1 << i))
                ss.removeMode(OwnedModes[i]);
    }
    for (int i = 0; i < FIXED_FUNCTION_DEFINE_COUNT; ++i)
    {
        // (the names are kept as strings: StateSet's define calls take std::string)
        const std::string& name = defineNames().names[i];
        if (!d[i].set)
        {
            const osg::StateSet::DefineList& defines = ss.getDefineList();
            if (!defines.empty() && defines.find(name) != defines.end())
                ss.removeDefine(name);
        }
        else if (d[i].value)
            ss.setDefine(name, std::to_string(d[i].value), osg::StateAttribute::ON | d[i].flags);
        else
            ss.setDefine(name, osg::StateAttribute::OFF | d[i].flags);
    }
    // The GL modes the default program needs with some of the defines, where the StateSet does
    // not set them itself.
    const DefineValue* modeSources[3] = {&d[DEFINE_TWO_SIDED], &d[DEFINE_SEPARATE_SPECULAR],
                                         &d[DEFINE_POINT_ATTENUATION]};
    int bits = 0;
    for (int i = 0; i < 3; ++i)
    {
        const DefineValue& source = *modeSources[i];
        // A separate specular colour needs the colour sum; a single one leaves it to the scene.
        if (!source.set || (i == 1 && !source.value) ||
            !(ss.getMode(OwnedModes[i]) & osg::StateAttribute::INHERIT))
            continue;
        ss.setMode(OwnedModes[i],
                   (source.value ? osg::StateAttribute::ON : osg::StateAttribute::OFF) |
                       source.flags);
        bits |= 1 << i;
    }
    if (bits)
        ss.setDefine(OwnedModesDefine, std::to_string(bits), osg::StateAttribute::ON);
    else
        ss.removeDefine(OwnedModesDefine);
}

namespace
{

// Whether a drawable's colour is GL's current colour rather than a per-vertex array.
bool hasConstantColor(const osg::Geometry& g)
{
    const osg::Array* colors = g.getColorArray();
    return !colors || colors->getBinding() != osg::Array::BIND_PER_VERTEX;
}

const char* const ConstantColorDefine = "OSGTRILINEAR_CONSTANT_COLOR";

class FixedFunctionSignatureVisitor : public osg::NodeVisitor
{
public:
    FixedFunctionSignatureVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    Fnv1a hash;

    void mix(std::size_t v) { hash.mix(v); }
    void mix(float f) { hash.mixBits(f); }

    void apply(osg::Node& node) override
    {
        if (const osg::Geometry* g = node.asGeometry())
            mix(std::size_t(hasConstantColor(*g)));
        if (const osg::StateSet* ss = node.getStateSet())
        {
            // A shared StateSet comes again and again (one geometry below many transforms):
            // hashed once for as long as it comes in a row.
            if (ss != _lastStateSet)
            {
                _lastStateSet = ss;
                const Fnv1a outer = hash;
                hash = Fnv1a();
                mixStateSet(*ss);
                _lastStateSetHash = hash.value;
                hash = outer;
                if (concerns && !programs)
                    programs = concerns(*ss);
            }
            hash.mix(_lastStateSetHash);
        }
        if (concerns && !programs)
            programs = mayPushStateSets(node);
        traverse(node);
    }

    // A StateSet below passes concerns, or a node may push StateSets of its own (noted when
    // concerns is given).
    SubgraphStateWatch::StateSetTest concerns = nullptr;
    bool programs = false;

    // Nodes placed from the model-view matrix during cull (noted on the way, at no cost).
    bool placed = false;
    void apply(osg::LOD& node) override
    {
        placed = true;
        apply(static_cast<osg::Node&>(node));
    }
    void apply(osg::Billboard& node) override
    {
        placed = true;
        apply(static_cast<osg::Node&>(node));
    }
    void apply(osg::Transform& node) override
    {
        const bool autoTransform = node.asAutoTransform() != nullptr;
        placed = placed || autoTransform;
        turning = turning || autoTransform || classOf(node).mayFollowTheCamera;
        apply(static_cast<osg::Node&>(node));
    }

    // A transform whose matrix follows the camera (noted on the way).
    bool turning = false;

private:
    // A cull callback, or a class that may (known per class, classOf()); drawables draw with the
    // StateSet they carry.
    bool mayPushStateSets(const osg::Node& node)
    {
        if (node.getCullCallback())
            return true;
        if (node.asDrawable())
            return false;
        return classOf(node).mayPushStateSets;
    }

    // What a node's class may do, known once for as long as nodes of one class come in a row.
    struct ClassFacts
    {
        const char* name = nullptr;
        const char* library = nullptr;
        bool mayPushStateSets = false;
        bool mayFollowTheCamera = false; ///< (of transforms)
    };
    const ClassFacts& classOf(const osg::Node& node)
    {
        const char* name = node.className();
        const char* library = node.libraryName();
        if (name != _class.name || library != _class.library)
        {
            _class.name = name;
            _class.library = library;
            // osg's classes and the nodekit's are known. Another library's may push StateSets
            // of their own during cull (an osgFX effect's passes, osgShadow's scene, osgSim's
            // light points), and its transforms may compute their matrix from the cull
            // visitor's camera. Of osg's, a camera makes a render stage of its own and
            // osg::OcclusionQueryNode pushes its query's state.
            const bool osgClass = std::strcmp(library, "osg") == 0;
            const bool known = osgClass || std::strcmp(library, "osgTrilinear") == 0;
            _class.mayPushStateSets =
                !known ||
                (osgClass && (node.asCamera() || std::strcmp(name, "OcclusionQueryNode") == 0));
            _class.mayFollowTheCamera = !known && node.asTransform();
        }
        return _class;
    }

    const osg::StateSet* _lastStateSet = nullptr;
    std::uint64_t _lastStateSetHash = 0;
    ClassFacts _class;

    void mixModes(const osg::StateSet::ModeList& modes)
    {
        for (const auto& m : modes)
        {
            mix(std::size_t(m.first));
            mix(std::size_t(m.second));
        }
    }

    void mixAttributes(const osg::StateSet::AttributeList& attributes)
    {
        for (const auto& a : attributes)
        {
            const osg::StateAttribute* attribute = a.second.first.get();
            mix(std::size_t(a.first.first));
            mix(reinterpret_cast<std::size_t>(attribute));
            mix(std::size_t(a.second.second));
            // The fields the defines read, which change in place without a notification.
            switch (a.first.first)
            {
            case osg::StateAttribute::MATERIAL:
                mix(std::size_t(static_cast<const osg::Material*>(attribute)->getColorMode()));
                break;
            case osg::StateAttribute::LIGHTMODEL:
            {
                const osg::LightModel* l = static_cast<const osg::LightModel*>(attribute);
                mix(std::size_t(l->getLocalViewer() | (l->getTwoSided() << 1) |
                                (std::size_t(l->getColorControl()) << 2)));
                break;
            }
            case osg::StateAttribute::TEXGEN:
                mix(std::size_t(static_cast<const osg::TexGen*>(attribute)->getMode()));
                break;
            case osg::StateAttribute::FOG:
                mix(std::size_t(static_cast<const osg::Fog*>(attribute)->getFogCoordinateSource()));
                break;
            case osg::StateAttribute::POINT:
                mix(std::size_t(hasPointAttenuation(*static_cast<const osg::Point*>(attribute))));
                break;
            default:
                break;
            }
        }
    }

    void mixStateSet(const osg::StateSet& ss)
    {
        mix(reinterpret_cast<std::size_t>(&ss));
        mixModes(ss.getModeList());
        mixAttributes(ss.getAttributeList());
        for (const osg::StateSet::ModeList& modes : ss.getTextureModeList())
        {
            mix(std::size_t(0x9e3779b9u));
            mixModes(modes);
        }
        for (const osg::StateSet::AttributeList& attributes : ss.getTextureAttributeList())
        {
            mix(std::size_t(0x7f4a7c15u));
            mixAttributes(attributes);
        }
    }
};

class MirrorVisitor : public osg::NodeVisitor
{
public:
    MirrorVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    void apply(osg::Node& node) override
    {
        if (osg::Geometry* g = node.asGeometry())
        {
            if (hasConstantColor(*g))
                g->getOrCreateStateSet()->setDefine(ConstantColorDefine);
            else if (g->getStateSet())
                g->getStateSet()->removeDefine(ConstantColorDefine);
        }
        if (osg::StateSet* ss = node.getStateSet())
            writeFixedFunctionDefines(*ss, collectFixedFunctionDefines(*ss));
        traverse(node);
    }
};

} // namespace

int texGenModeIndex(const osg::TexGen& texGen)
{
    switch (texGen.getMode())
    {
    case osg::TexGen::OBJECT_LINEAR:
        return 1;
    case osg::TexGen::EYE_LINEAR:
        return 2;
    case osg::TexGen::SPHERE_MAP:
        return 3;
    case osg::TexGen::REFLECTION_MAP:
        return 4;
    case osg::TexGen::NORMAL_MAP:
        return 5;
    }
    return 2;
}

std::size_t fixedFunctionStateSignature(osg::Node& subgraph, bool& placed)
{
    FixedFunctionSignatureVisitor visitor;
    subgraph.accept(visitor);
    placed = placed || visitor.placed;
    return std::size_t(visitor.hash.value);
}

std::size_t fixedFunctionStateSignature(osg::Node& subgraph)
{
    bool placed = false;
    return fixedFunctionStateSignature(subgraph, placed);
}

namespace
{

// The signature of a group's children, each hashed on its own, by one visitor (this runs at
// every cull of an outermost deformation: no visitor made, no node path grown per child).
std::size_t childrenSignature(osg::Group& node, SubgraphStateWatch::StateSetTest concerns,
                              bool& placed, bool& turning, bool& programs)
{
    FixedFunctionSignatureVisitor visitor;
    visitor.concerns = concerns;
    std::size_t signature = node.getNumChildren();
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
    {
        visitor.hash = Fnv1a();
        node.getChild(i)->accept(visitor);
        signature = signature * 31 + std::size_t(visitor.hash.value);
    }
    placed = visitor.placed;
    turning = visitor.turning;
    programs = visitor.programs;
    return signature;
}

} // namespace

bool SubgraphStateWatch::update(osg::Group& node)
{
    std::size_t signature = childrenSignature(node, _concerns, _placed, _turning, _programs);
    if (_valid && signature == _signature)
        return false;
    MirrorVisitor mirror;
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        node.getChild(i)->accept(mirror);
    // Again after mirroring: the modes it may set are part of the signature.
    bool placed = false, turning = false, programs = false;
    signature = childrenSignature(node, _concerns, placed, turning, programs);
    _signature = signature;
    _valid = true;
    return true;
}

} // namespace osgTrilinear
