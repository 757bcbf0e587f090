// SPDX-License-Identifier: MIT
// Deformed content through every shadow technique of osgShadow (issue 30): a bar over a floor,
// deformed far beyond its undeformed box, drawn by the nodekit and, as the oracle, its CPU bake
// drawn by plain OSG through the same technique, light and settings. Two measures per case: the
// floor's shadowed share of the picture (GPU against bake) and the share of pixels that differ.
//
// The floor is grey (no colour array, a grey material under white lights) and everything else is
// coloured, so that a floor pixel is one whose channels agree; it is in shadow when it is darker
// than any lit floor pixel can be (the lit floor takes diffuse light at no more than 40 degrees
// from its normal).
#include <support/DropInOracle.h>
#include <support/FarDeformations.h>
#include <support/TestScenes.h>

#include <osgTrilinear/Bake>
#include <osgTrilinear/Capabilities>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/math/Grid>

#include <osg/Geode>
#include <osg/LightSource>
#include <osg/Material>
#include <osgShadow/LightSpacePerspectiveShadowMap>
#include <osgShadow/MinimalCullBoundsShadowMap>
#include <osgShadow/MinimalDrawBoundsShadowMap>
#include <osgShadow/MinimalShadowMap>
#include <osgShadow/ParallelSplitShadowMap>
#include <osgShadow/ShadowMap>
#include <osgShadow/ShadowTexture>
#include <osgShadow/ShadowedScene>
#include <osgShadow/SoftShadowMap>
#include <osgShadow/StandardShadowMap>
#include <osgShadow/ViewDependentShadowMap>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace testsupport;
namespace m = osgTrilinear::math;

namespace
{

const unsigned int ReceivesShadow = 0x1;
const unsigned int CastsShadow = 0x2;
const int ShadowMapSize = 1024;

// ---------------------------------------------------------------------------------------------
// Techniques, lights and deformations of the matrix.

struct Technique
{
    std::string name;
    std::function<osgShadow::ShadowTechnique*(osgShadow::ShadowSettings&, osg::Light*)> make;
};

template <class T> T* sized(T* t)
{
    t->setTextureSize(osg::Vec2s(ShadowMapSize, ShadowMapSize));
    return t;
}

std::vector<Technique> techniques()
{
    using namespace osgShadow;
    return {
        {"ShadowMap", [](ShadowSettings&, osg::Light*) { return sized(new ShadowMap); }},
        {"SoftShadowMap", [](ShadowSettings&, osg::Light*) { return sized(new SoftShadowMap); }},
        {"StandardShadowMap",
         [](ShadowSettings&, osg::Light*) { return sized(new StandardShadowMap); }},
        {"MinimalShadowMap",
         [](ShadowSettings&, osg::Light*) { return sized(new MinimalShadowMap); }},
        {"MinimalCullBoundsShadowMap",
         [](ShadowSettings&, osg::Light*) { return sized(new MinimalCullBoundsShadowMap); }},
        {"MinimalDrawBoundsShadowMap",
         [](ShadowSettings&, osg::Light*) { return sized(new MinimalDrawBoundsShadowMap); }},
        {"LightSpacePerspectiveShadowMapVB",
         [](ShadowSettings&, osg::Light*) { return sized(new LightSpacePerspectiveShadowMapVB); }},
        {"LightSpacePerspectiveShadowMapCB",
         [](ShadowSettings&, osg::Light*) { return sized(new LightSpacePerspectiveShadowMapCB); }},
        {"LightSpacePerspectiveShadowMapDB",
         [](ShadowSettings&, osg::Light*) { return sized(new LightSpacePerspectiveShadowMapDB); }},
        {"ViewDependentShadowMap",
         [](ShadowSettings&, osg::Light*) { return new ViewDependentShadowMap; }},
        {"ViewDependentShadowMap_orthographic",
         [](ShadowSettings& s, osg::Light*)
         {
             s.setShadowMapProjectionHint(ShadowSettings::ORTHOGRAPHIC_SHADOW_MAP);
             return new ViewDependentShadowMap;
         }},
        {"ViewDependentShadowMap_two_maps",
         [](ShadowSettings& s, osg::Light*)
         {
             s.setNumShadowMapsPerLight(2);
             return new ViewDependentShadowMap;
         }},
        {"ParallelSplitShadowMap",
         [](ShadowSettings&, osg::Light* light)
         {
             ParallelSplitShadowMap* p = new ParallelSplitShadowMap(nullptr, 2);
             p->setTextureResolution(ShadowMapSize);
             p->setUserLight(light);
             // Its shader scales a shadowed fragment by 1 - y and a lit one by 1 + x (default
             // 0.1, 0.3: a shadow at 0.7 of the light, too faint for the classifier's threshold).
             p->setAmbientBias(osg::Vec2(0.0f, 0.75f));
             return p;
         }},
        {"ShadowTexture", [](ShadowSettings&, osg::Light*) { return new ShadowTexture; }},
    };
}

enum class Light
{
    Directional,
    Positional,
    Spot
};

const char* lightName(Light l)
{
    return l == Light::Directional ? "directional" : l == Light::Positional ? "positional" : "spot";
}

struct Deformation
{
    std::string name;
    /** The deformation above the model (the model added below its innermost node). */
    std::function<osg::ref_ptr<osgTrilinear::DeformationGrid>(osg::ref_ptr<osg::Group>& inner)>
        make;
    bool cpu = false;              ///< drawn on the CPU path
    bool animated = false;         ///< the grid changes every frame (the oracle bakes the last)
    bool barCastsNoShadow = false; ///< the bar's node mask leaves out the casting bit
};

std::vector<Deformation> deformations()
{
    auto single = [](const m::IVec3& cells, const m::Function& f, m::Interpolation kind)
    {
        return [=](osg::ref_ptr<osg::Group>& inner)
        {
            osg::ref_ptr<osgTrilinear::DeformationGrid> g = sampledGrid(cells, f, kind);
            inner = g;
            return g;
        };
    };
    const m::Interpolation linear = m::Interpolation::Trilinear;
    std::vector<Deformation> d = {
        {"bend120", single(m::IVec3(32, 2, 1), bendUp(osg::DegreesToRadians(120.0)), linear)},
        {"helix", single(m::IVec3(32, 2, 2), helix, linear)},
        {"lift", single(m::IVec3(8, 1, 1), lift, linear)},
        {"cubic_bend120", single(m::IVec3(8, 2, 1), bendUp(osg::DegreesToRadians(120.0)),
                                 m::Interpolation::CatmullRom)},
        {"nested_bend_twist",
         [](osg::ref_ptr<osg::Group>& inner)
         {
             osg::ref_ptr<osgTrilinear::DeformationGrid> outer =
                 sampledGrid(m::IVec3(16, 2, 1), bendUp(osg::DegreesToRadians(90.0)));
             osg::ref_ptr<osgTrilinear::DeformationGrid> nested =
                 sampledGrid(m::IVec3(8, 1, 1), twist);
             outer->addChild(nested.get());
             inner = nested;
             return outer;
         }},
    };
    Deformation cpu = d[0];
    cpu.name = "bend120_cpu";
    cpu.cpu = true;
    d.push_back(cpu);
    Deformation animated = d[0];
    animated.name = "bend_animated";
    animated.animated = true;
    d.push_back(animated);
    // Nothing casts: the bar below the deformation only receives (the deformation's own mask
    // casts, so the shadow cameras' traversals enter it and meet no drawable). (ShadowMap,
    // SoftShadowMap and ShadowTexture with nothing to cast shade 83% of the picture, the bake's
    // as well: OSG's own behaviour.)
    Deformation receiver = d[0];
    receiver.name = "bend120_receives_only";
    receiver.barCastsNoShadow = true;
    d.push_back(receiver);
    return d;
}

// ---------------------------------------------------------------------------------------------
// The scene.

osg::ref_ptr<osg::Material> material(const osg::Vec4& ambient, const osg::Vec4& diffuse)
{
    osg::ref_ptr<osg::Material> mat = new osg::Material;
    mat->setAmbient(osg::Material::FRONT_AND_BACK, ambient);
    mat->setDiffuse(osg::Material::FRONT_AND_BACK, diffuse);
    mat->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0, 0, 0, 1));
    return mat;
}

// The light: from above, 25 degrees off the vertical (directional), or a point 14 above the
// floor (positional; spot: a cone of 60 degrees pointing down).
osg::ref_ptr<osg::LightSource> makeLight(Light kind)
{
    osg::ref_ptr<osg::LightSource> source = new osg::LightSource;
    osg::Light* l = source->getLight();
    l->setLightNum(0);
    l->setAmbient(osg::Vec4(0.25f, 0.25f, 0.25f, 1.0f));
    l->setDiffuse(osg::Vec4(1.0f, 1.0f, 1.0f, 1.0f));
    l->setSpecular(osg::Vec4(0.0f, 0.0f, 0.0f, 1.0f));
    if (kind == Light::Directional)
    {
        osg::Vec3 towards(0.30f, -0.30f, 1.0f);
        towards.normalize();
        l->setPosition(osg::Vec4(towards, 0.0f));
        // (Ignored by the fixed pipeline for a directional light; ParallelSplitShadowMap casts
        // along the light's direction.)
        l->setDirection(-towards);
    }
    else
    {
        l->setPosition(osg::Vec4(2.5f, -2.5f, 14.0f, 1.0f));
        if (kind == Light::Spot)
        {
            l->setDirection(osg::Vec3(-0.1f, 0.1f, -1.0f));
            l->setSpotCutoff(60.0f);
            l->setSpotExponent(0.0f);
        }
    }
    return source;
}

struct Case
{
    const Technique* technique;
    Light light;
    const Deformation* deformation;
};

struct BuiltScene
{
    osg::ref_ptr<osg::Group> root;
    osg::ref_ptr<osgShadow::ShadowedScene> shadowed;
    osg::ref_ptr<osgTrilinear::DeformationGrid> deformation;
};

BuiltScene buildScene(const Case& c, bool withTechnique)
{
    BuiltScene s;
    s.root = new osg::Group;
    osg::ref_ptr<osg::LightSource> light = makeLight(c.light);
    s.root->addChild(light.get());
    light->setStateSetModes(*s.root->getOrCreateStateSet(), osg::StateAttribute::ON);

    s.shadowed = new osgShadow::ShadowedScene;
    s.shadowed->setReceivesShadowTraversalMask(ReceivesShadow);
    s.shadowed->setCastsShadowTraversalMask(CastsShadow);
    osgShadow::ShadowSettings* settings = s.shadowed->getShadowSettings();
    settings->setTextureSize(osg::Vec2s(ShadowMapSize, ShadowMapSize));
    if (withTechnique)
        s.shadowed->setShadowTechnique(c.technique->make(*settings, light->getLight()));
    s.root->addChild(s.shadowed.get());

    osg::ref_ptr<osg::Geometry> floorGeometry = makeFloor(14.0f, 0.0f, 56);
    floorGeometry->setColorArray(nullptr);
    osg::ref_ptr<osg::Geode> floor = new osg::Geode;
    floor->addDrawable(floorGeometry.get());
    floor->setNodeMask(ReceivesShadow);
    floor->getOrCreateStateSet()->setAttributeAndModes(
        material(osg::Vec4(0.6f, 0.6f, 0.6f, 1), osg::Vec4(0.8f, 0.8f, 0.8f, 1)).get());
    s.shadowed->addChild(floor.get());

    osg::ref_ptr<osg::Geode> bar = new osg::Geode;
    bar->addDrawable(makeBar().get());
    if (c.deformation->barCastsNoShadow)
        bar->setNodeMask(ReceivesShadow);
    bar->getOrCreateStateSet()->setAttributeAndModes(
        material(osg::Vec4(0.9f, 0.3f, 0.1f, 1), osg::Vec4(0.9f, 0.3f, 0.1f, 1)).get());
    osg::ref_ptr<osg::Group> inner;
    s.deformation = c.deformation->make(inner);
    inner->addChild(bar.get());
    s.deformation->setNodeMask(ReceivesShadow | CastsShadow);
    s.shadowed->addChild(s.deformation.get());
    return s;
}

OracleView caseView()
{
    OracleView v;
    v.width = 256;
    v.height = 256;
    v.eye = osg::Vec3d(3.0, -21.0, 19.0);
    v.center = osg::Vec3d(0.0, 0.5, 2.0);
    v.zNear = 1.0;
    v.zFar = 80.0;
    v.headlight = false;
    v.computeNearFar = true; // as osgViewer does: the shadow cameras follow the fitted frustum
    v.background = osg::Vec4(0.1f, 0.15f, 0.6f, 1.0f);
    return v;
}

// ---------------------------------------------------------------------------------------------
// The measures.

bool grey(const unsigned char* px)
{
    return std::max({px[0], px[1], px[2]}) - std::min({px[0], px[1], px[2]}) <= 10;
}

struct Picture
{
    unsigned int shadowed = 0; ///< floor pixels in shadow
    unsigned int floor = 0;    ///< floor pixels
};

Picture classify(const OracleRender& r)
{
    Picture p;
    const osg::Image& image = *r.color;
    for (int y = 0; y < image.t(); ++y)
        for (int x = 0; x < image.s(); ++x)
        {
            const unsigned char* px = image.data(x, y);
            if (!grey(px))
                continue; // the bar or the background
            const int hi = std::max({px[0], px[1], px[2]});
            ++p.floor;
            // Lit: at least the ambient terms and 0.8 * cos(40 degrees) * 0.8 of diffuse light.
            if (hi < 120)
                ++p.shadowed;
        }
    return p;
}

// The shares of pixels whose colours differ by more than 0.1 in a channel: of the whole picture,
// and of the pixels that are floor in both pictures (the shadows cast; the rest is mostly the
// bar's own shadow on itself).
struct Differing
{
    double all = 1.0;
    double floor = 1.0;
};

Differing differing(const OracleRender& a, const OracleRender& b)
{
    const osg::Image& ia = *a.color;
    const osg::Image& ib = *b.color;
    unsigned int all = 0, floor = 0;
    for (int y = 0; y < ia.t(); ++y)
        for (int x = 0; x < ia.s(); ++x)
        {
            const unsigned char* pa = ia.data(x, y);
            const unsigned char* pb = ib.data(x, y);
            for (int ch = 0; ch < 3; ++ch)
                if (std::abs(int(pa[ch]) - int(pb[ch])) > 25)
                {
                    ++all;
                    if (grey(pa) && grey(pb))
                        ++floor;
                    break;
                }
        }
    const double pixels = double(ia.s() * ia.t());
    return Differing{all / pixels, floor / pixels};
}

struct Outcome
{
    bool rendered = false;
    double gpuShadow = 0.0, bakeShadow = 0.0, noShadow = 0.0;
    Differing differ;
    bool gpuPathTaken = false;
    OracleRender gpu, bake;
};

// The grid of the animated case at frame i of n: the bend grows from 40 to 120 degrees.
osg::ref_ptr<osgTrilinear::DeformationGrid> animatedGrid(unsigned int i, unsigned int n)
{
    const double degrees = 40.0 + 80.0 * double(i + 1) / double(n);
    return sampledGrid(m::IVec3(32, 2, 1), bendUp(osg::DegreesToRadians(degrees)));
}

Outcome runCase(const Case& c)
{
    Outcome o;
    OracleView view = caseView();

    // The oracle: the bake through the same technique.
    BuiltScene baked = buildScene(c, true);
    if (c.deformation->animated)
        baked.deformation->setGrid(animatedGrid(view.frames - 1, view.frames)->getGrid());
    baked.shadowed->replaceChild(baked.deformation.get(),
                                 osgTrilinear::bakeDeformations(*baked.deformation).get());
    o.bake = renderOracleView(baked.root.get(), view);

    // Without shadows, to know that the technique shadows the bake at all.
    BuiltScene plain = buildScene(c, false);
    plain.shadowed->replaceChild(plain.deformation.get(),
                                 osgTrilinear::bakeDeformations(*plain.deformation).get());
    const OracleRender none = renderOracleView(plain.root.get(), view);

    BuiltScene deformed = buildScene(c, true);
    if (c.deformation->animated)
    {
        osgTrilinear::DeformationGrid* grid = deformed.deformation.get();
        view.beforeFrame = [grid, &view](unsigned int i)
        { grid->setGrid(animatedGrid(i, view.frames)->getGrid()); };
    }
    osgTrilinear::setCpuDeformationForced(c.deformation->cpu);
    const unsigned int uploads = osgTrilinear::getDeformationStatistics().uploads;
    o.gpu = renderOracleView(deformed.root.get(), view);
    o.gpuPathTaken = osgTrilinear::getDeformationStatistics().uploads > uploads;
    osgTrilinear::setCpuDeformationForced(false);
    if (!o.bake.valid() || !o.gpu.valid() || !none.valid())
        return o;
    o.rendered = true;
    const double pixels = double(view.width * view.height);
    o.gpuShadow = classify(o.gpu).shadowed / pixels;
    o.bakeShadow = classify(o.bake).shadowed / pixels;
    o.noShadow = classify(none).shadowed / pixels;
    o.differ = differing(o.gpu, o.bake);
    return o;
}

std::string caseName(const Case& c)
{
    return c.technique->name + "_" + lightName(c.light) + "_" + c.deformation->name;
}

// Whether the technique shadows the bake with this light at all: the shadowed share grows by at
// least 0.3% of the picture over the scene without a technique.
bool bakeShadowed(const Outcome& o)
{
    return o.bakeShadow > o.noShadow + 0.003;
}

void checkCase(const Case& c)
{
    const Outcome o = runCase(c);
    const std::string name = caseName(c);
    ASSERT_TRUE(o.rendered) << name;
    EXPECT_EQ(o.gpuPathTaken, !c.deformation->cpu) << name;
    const bool shadowed = bakeShadowed(o);
    const double ratio = o.bakeShadow > 0.0 ? o.gpuShadow / o.bakeShadow : 0.0;
    std::printf("[ shadow ] %-36s %-12s %-18s shadowed GPU %.4f bake %.4f (none %.4f) ratio %.3f "
                "differ %.4f floor %.4f%s\n",
                c.technique->name.c_str(), lightName(c.light), c.deformation->name.c_str(),
                o.gpuShadow, o.bakeShadow, o.noShadow, ratio, o.differ.all, o.differ.floor,
                shadowed ? "" : "  (no shadow in the bake)");
    // The shadows on the floor: at most 0.5% of the pixels differ; the bar's shadow on itself
    // (acne that follows the shadow camera's depth range, framed from the deformed bounds, which
    // hold the content conservatively) at most 1% in all.
    const bool ok = o.differ.floor <= 0.005 && o.differ.all <= 0.01 &&
                    (!shadowed || std::abs(o.gpuShadow - o.bakeShadow) <= 0.05 * o.bakeShadow);
    EXPECT_TRUE(ok) << name << ": shadowed " << o.gpuShadow << " against " << o.bakeShadow
                    << ", pixels differing " << o.differ.all << " (floor " << o.differ.floor << ")";
    if (!ok || std::getenv("OSGTRILINEAR_SHADOW_IMAGES"))
    {
        OracleOutcome out;
        out.expected = o.bake;
        out.actual = o.gpu;
        writeOracleImages(out, "shadow_" + name);
    }
}

void checkTechnique(const std::string& techniqueName)
{
    static const std::vector<Technique> all = techniques();
    static const std::vector<Deformation> defs = deformations();
    const Technique* t = nullptr;
    for (const Technique& x : all)
        if (x.name == techniqueName)
            t = &x;
    ASSERT_NE(t, nullptr) << techniqueName;
    const char* only = std::getenv("OSGTRILINEAR_SHADOW_CASE");
    for (Light l : {Light::Directional, Light::Positional, Light::Spot})
        for (const Deformation& d : defs)
        {
            if (d.barCastsNoShadow && l != Light::Directional)
                continue; // (one light is enough to see what a receiver alone gives)
            const Case c{t, l, &d};
            if (only && caseName(c).find(only) == std::string::npos)
                continue;
            checkCase(c);
        }
}

} // namespace

#define SHADOW_TECHNIQUE_TEST(name)                                                                \
    TEST(ShadowTechniquesGLTest, name)                                                             \
    {                                                                                              \
        checkTechnique(#name);                                                                     \
    }

SHADOW_TECHNIQUE_TEST(ShadowMap)
SHADOW_TECHNIQUE_TEST(SoftShadowMap)
SHADOW_TECHNIQUE_TEST(StandardShadowMap)
SHADOW_TECHNIQUE_TEST(MinimalShadowMap)
SHADOW_TECHNIQUE_TEST(MinimalCullBoundsShadowMap)
SHADOW_TECHNIQUE_TEST(MinimalDrawBoundsShadowMap)
SHADOW_TECHNIQUE_TEST(LightSpacePerspectiveShadowMapVB)
SHADOW_TECHNIQUE_TEST(LightSpacePerspectiveShadowMapCB)
SHADOW_TECHNIQUE_TEST(LightSpacePerspectiveShadowMapDB)
SHADOW_TECHNIQUE_TEST(ViewDependentShadowMap)
SHADOW_TECHNIQUE_TEST(ViewDependentShadowMap_orthographic)
SHADOW_TECHNIQUE_TEST(ViewDependentShadowMap_two_maps)
SHADOW_TECHNIQUE_TEST(ParallelSplitShadowMap)
SHADOW_TECHNIQUE_TEST(ShadowTexture)
