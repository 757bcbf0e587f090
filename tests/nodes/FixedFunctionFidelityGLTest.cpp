// Fixed-function fidelity (DESIGN.md section 6, issue 4 point 2): under a deformation that is
// the identity on the drawn content but not linear (so it takes the vertex-shader path with the
// default program), a scene renders like the same scene without the deformation.
//
// Each case renders three images on llvmpipe: the plain scene with the feature (reference), the
// same scene with an identity DeformationGrid inserted above the content (must match the
// reference within the case's per-pixel tolerance), and the plain scene without the feature
// (must differ from the reference in many pixels by more than that tolerance, so the case fails
// when the emulation ignores the feature). Measured differences are printed and recorded as
// test properties ("max", "over", "mean", "featureOver").
//
// Covered: osg::Material ambient, diffuse, specular, emission, shininess with FRONT and BACK
// different (back faces through two-sided lighting); the headlight; osg::LightSource nodes above
// the deformation (positional with attenuation, directional, spot with cutoff and exponent,
// several at once, GL_LIGHTi enabled above or only below the deformation); osg::LightModel
// ambient, local viewer and two-sided (set above the deformation); ColorMaterial with vertex
// colours (AMBIENT_AND_DIFFUSE, DIFFUSE, AMBIENT, EMISSION, SPECULAR; set above or below the
// deformation, and OFF below overriding a mode above); GL_LIGHTING off above or only below;
// texture unit 0 (a checker osg::Texture2D, MODULATE) with an osg::TexMat above or below; osg::Fog
// LINEAR, EXP and EXP2 (fragment depth); diffuse alpha with blending; rotations, translations and
// a uniform scale (GL_NORMALIZE on) above and below the deformation.
//
// Tolerance: no channel may differ by more than 2 (of 255) outside 0.2% of the pixels (the
// silhouette, where float rounding through the grid may move an edge). Measured on llvmpipe
// (Mesa 22.3): every case differs by at most 1 in any channel, with no pixel past 2.
//
// Also (FixedFunctionFidelityMoreGLTest): a two-sided LightModel set only below the deformation,
// a one-sided one below a two-sided one above, LightModel SEPARATE_SPECULAR_COLOR, and modes or
// materials changed below the deformation after the first frames when the application calls
// DeformationNode::dirtySubgraphState().
//
// Known gap, as DISABLED_ tests in FixedFunctionFidelityKnownGapsGLTest (run with
// --gtest_also_run_disabled_tests): modes or materials below the deformation changed after the
// subgraph was first drawn WITHOUT dirtySubgraphState() (the state below is mirrored into
// uniforms when the children change or when asked; OSG tells nobody when a StateSet changes).
//
// Not covered: lights whose osg::LightSource lies below the deformation (their positions are
// taken with the model-view matrix that the deformation pushes); texture units other than 0,
// TexGen, point sizes and sprites, glFogCoord fog coordinates, user clip planes beyond
// gl_ClipVertex; GL_NORMALIZE off with non-unit normals or scaled model-view matrices (the shader
// always normalises; non-uniform scales follow DESIGN.md section 5's normal methods, not the
// normal matrix); per-pixel lighting (the emulation is per vertex, like the fixed pipeline, and
// per-pixel programs are the application's own, see UserShaderGLTest); flat shading; the HARDWARE
// evaluation mode; real GPUs (every number here is llvmpipe's); deformations that are not the
// identity (shading then follows the deformed normals by design, see NormalMethodGLTest).
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Headless>
#include <osgTrilinear/Statistics>

#include <support/ImageCompare.h>

#include <osg/BlendFunc>
#include <osg/ComputeBoundsVisitor>
#include <osg/Fog>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/TexMat>
#include <osg/Texture2D>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

using namespace osgTrilinear;
using testsupport::compareImages;
using testsupport::ImageDifference;

namespace
{

const osg::Vec4 Background(0.2f, 0.2f, 0.4f, 1.0f);
const osg::Vec4ub BackgroundUB(51, 51, 102, 255);

// A lat-long sphere cap from polar angle phi0 to phi1 with unit normals, (u, v) texture
// coordinates and per-vertex colours that vary over the surface.
osg::ref_ptr<osg::Geometry> makeSphere(float radius, int slices, int stacks, double phi0 = 0.0,
                                       double phi1 = osg::PI)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> t = new osg::Vec2Array;
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    for (int j = 0; j <= stacks; ++j)
        for (int i = 0; i <= slices; ++i)
        {
            const double phi = phi0 + (phi1 - phi0) * j / stacks;
            const double theta = 2.0 * osg::PI * i / slices;
            const osg::Vec3 d(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                              std::cos(phi));
            v->push_back(d * radius);
            n->push_back(d);
            t->push_back(osg::Vec2(float(i) / slices, float(j) / stacks));
            c->push_back(
                osg::Vec4(0.5f + 0.5f * d.x(), 0.5f + 0.5f * d.y(), 0.5f - 0.4f * d.z(), 1));
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i)
        {
            const unsigned a = j * (slices + 1) + i, b = a + 1, cc = a + slices + 1, d = cc + 1;
            for (unsigned idx : {a, cc, b, b, cc, d})
                e->push_back(idx);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->setTexCoordArray(0, t.get(), osg::Array::BIND_PER_VERTEX);
    g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    return g;
}

// A finely tessellated square at height z facing +z (per-vertex lighting needs the vertices).
osg::ref_ptr<osg::Geometry> makeFloor(float half, float z, int cells)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> t = new osg::Vec2Array;
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i)
        {
            const float x = -half + 2.0f * half * i / cells, y = -half + 2.0f * half * j / cells;
            v->push_back(osg::Vec3(x, y, z));
            n->push_back(osg::Vec3(0, 0, 1));
            t->push_back(osg::Vec2(float(i) / cells, float(j) / cells));
            c->push_back(osg::Vec4(0.9f, 0.5f + 0.4f * x / half, 0.5f + 0.4f * y / half, 1));
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i)
        {
            const unsigned a = j * (cells + 1) + i, b = a + 1, cc = a + cells + 1, d = cc + 1;
            for (unsigned idx : {a, b, cc, b, d, cc})
                e->push_back(idx);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->setTexCoordArray(0, t.get(), osg::Array::BIND_PER_VERTEX);
    g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    return g;
}

// Front and back deliberately different, so a shader that mixes them up fails every case.
osg::ref_ptr<osg::Material> baseMaterial()
{
    const osg::Material::Face F = osg::Material::FRONT, B = osg::Material::BACK;
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setAmbient(F, osg::Vec4(0.3f, 0.3f, 0.3f, 1));
    m->setDiffuse(F, osg::Vec4(0.6f, 0.6f, 0.6f, 1));
    m->setSpecular(F, osg::Vec4(0, 0, 0, 1));
    m->setEmission(F, osg::Vec4(0, 0, 0, 1));
    m->setShininess(F, 0.0f);
    m->setAmbient(B, osg::Vec4(0.0f, 0.4f, 0.1f, 1));
    m->setDiffuse(B, osg::Vec4(0.1f, 0.9f, 0.2f, 1));
    m->setSpecular(B, osg::Vec4(0.7f, 0.7f, 0.7f, 1));
    m->setEmission(B, osg::Vec4(0.0f, 0.0f, 0.3f, 1));
    m->setShininess(B, 10.0f);
    return m;
}

// root (lighting on, LightModel) -> [LightSources] -> attach (a MatrixTransform) -> content
// (the Material) -> inner (a MatrixTransform) -> geode; the deformed variant puts the deformation
// between attach and content.
struct Scene
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::MatrixTransform> attach = new osg::MatrixTransform;
    osg::ref_ptr<osg::Group> content = new osg::Group;
    osg::ref_ptr<osg::MatrixTransform> inner = new osg::MatrixTransform;
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    osg::ref_ptr<osg::Material> material = baseMaterial();
    osg::ref_ptr<osg::LightModel> lightModel = new osg::LightModel;
    osg::ref_ptr<DeformationGrid> deformation; // set by insertIdentityDeformation()
    bool headlight = true;
    osg::Vec3d eye = osg::Vec3d(1.5, -5.5, 2.5);

    enum Content
    {
        SPHERE,
        STAGE, // a sphere on a floor
        BOWL   // the lower half of a sphere, open at the top: back faces visible inside
    };

    explicit Scene(Content what = SPHERE)
    {
        root->addChild(attach.get());
        attach->addChild(content.get());
        content->addChild(inner.get());
        inner->addChild(geode.get());
        osg::StateSet* ss = root->getOrCreateStateSet();
        ss->setMode(GL_LIGHTING, osg::StateAttribute::ON);
        lightModel->setAmbientIntensity(osg::Vec4(0.4f, 0.4f, 0.4f, 1));
        ss->setAttributeAndModes(lightModel.get());
        content->getOrCreateStateSet()->setAttributeAndModes(material.get());
        if (what == BOWL)
        {
            geode->addDrawable(makeSphere(1.0f, 64, 16, osg::PI / 2, osg::PI).get());
            eye = osg::Vec3d(1.0, -4.0, 4.5);
        }
        else
            geode->addDrawable(makeSphere(1.0f, 64, 32).get());
        if (what == STAGE)
            geode->addDrawable(makeFloor(3.0f, -1.0f, 60).get());
    }

    osg::StateSet* above() { return root->getOrCreateStateSet(); }
    osg::StateSet* below() { return content->getOrCreateStateSet(); }

    // A LightSource that becomes the new parent of everything under root (so it is above the
    // content and the deformation); modesAbove false leaves GL_LIGHTi to the caller.
    osg::Light* addLight(int num, const osg::Vec4& position, bool modesAbove = true)
    {
        osg::ref_ptr<osg::LightSource> ls = new osg::LightSource;
        ls->getLight()->setLightNum(num);
        ls->getLight()->setPosition(position);
        ls->getLight()->setAmbient(osg::Vec4(0.05f, 0.05f, 0.05f, 1));
        for (unsigned int i = 0; i < root->getNumChildren(); ++i)
            ls->addChild(root->getChild(i));
        root->removeChildren(0, root->getNumChildren());
        root->addChild(ls.get());
        if (modesAbove)
            ls->setStateSetModes(*above(), osg::StateAttribute::ON);
        return ls->getLight();
    }
};

struct Tolerance
{
    int maxChannelDifference; // per channel, 0..255
    double maxFractionOver;   // of all pixels, allowed past maxChannelDifference (silhouettes)
};

struct FeatureCase
{
    std::string name;
    std::function<void(Scene&, bool feature)> build;
    Tolerance tolerance{2, 0.002};
    Scene::Content content = Scene::SPHERE;
};

// GoogleTest prints a failing case's parameter by its name.
void PrintTo(const FeatureCase& c, std::ostream* os)
{
    *os << c.name;
}

// The identity on the content's box, not linear: a 4x4x4 grid whose middle 2x2x2 cells hold the
// content, with one corner of the domain moved (that changes the polynomial of the corner cell
// only, which holds no geometry).
osg::ref_ptr<DeformationGrid> identityGridAround(const osg::Node& content)
{
    osg::ComputeBoundsVisitor cbv;
    const_cast<osg::Node&>(content).accept(cbv);
    const osg::BoundingBox& b = cbv.getBoundingBox();
    osg::Vec3d h;
    for (int a = 0; a < 3; ++a)
        h[a] = std::max(0.5 * (b._max[a] - b._min[a]), 0.5);
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setDomain(osg::BoundingBoxd(osg::Vec3d(b._min) - h, osg::Vec3d(b._max) + h));
    grid->setResolution(4, 4, 4);
    grid->setControlPoint(0, 0, 0, grid->getControlPoint(0, 0, 0) + osg::Vec3d(h * 0.3));
    return grid;
}

// Renders frames (3 by default: the first may draw on the CPU, as the GL extensions are not
// known yet at its cull), calling beforeFrame(i) before frame i; returns the last frame's image.
osg::ref_ptr<osg::Image> render(const Scene& scene,
                                const std::function<void(unsigned int)>& beforeFrame = nullptr,
                                unsigned int frames = 3)
{
    RenderOptions o;
    o.width = 192;
    o.height = 144;
    o.clearColor = Background;
    o.computeNearFar = false;
    o.zNear = 0.5;
    o.zFar = 50.0;
    o.headlight = scene.headlight;
    o.viewMatrix = osg::Matrixd::lookAt(scene.eye, osg::Vec3d(0, 0, -0.2), osg::Vec3d(0, 0, 1));
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(o);
    EXPECT_TRUE(viewer->valid());
    viewer->setSceneData(scene.root.get());
    const std::vector<FrameCapture> captures =
        viewer->renderFrames(frames,
                             [&beforeFrame](unsigned int i, HeadlessViewer&)
                             {
                                 if (beforeFrame)
                                     beforeFrame(i);
                             });
    EXPECT_EQ(captures.size(), frames);
    if (captures.size() != frames || !captures.back().drawn)
        return nullptr;
    return captures.back().color;
}

// Puts an identity (non-linear) deformation between scene.attach and scene.content.
void insertIdentityDeformation(Scene& scene)
{
    osg::ref_ptr<DeformationGrid> grid = identityGridAround(*scene.content);
    EXPECT_FALSE(grid->isLinear());
    scene.attach->removeChild(scene.content.get());
    grid->addChild(scene.content.get());
    scene.attach->addChild(grid.get());
    scene.deformation = grid;
}

osg::ref_ptr<osg::Image> renderCase(const FeatureCase& c, bool feature, bool deformed)
{
    Scene scene(c.content);
    c.build(scene, feature);
    if (!deformed)
        return render(scene);
    insertIdentityDeformation(scene);
    const unsigned int uploads = getDeformationStatistics().uploads;
    osg::ref_ptr<osg::Image> image = render(scene);
    EXPECT_GT(getDeformationStatistics().uploads, uploads) << "the GPU path was not taken";
    return image;
}

// How much a feature must change the reference for its case to be meaningful.
const double MinFeatureFraction = 0.01;

class FixedFunctionFidelityGLTest : public ::testing::TestWithParam<FeatureCase>
{
};

// The three renders of a case and its two assertions.
void checkCase(const FeatureCase& c)
{
    osg::ref_ptr<osg::Image> reference = renderCase(c, true, false);
    osg::ref_ptr<osg::Image> deformed = renderCase(c, true, true);
    osg::ref_ptr<osg::Image> without = renderCase(c, false, false);
    ASSERT_TRUE(reference && deformed && without);
    ASSERT_GT(testsupport::countNonBackground(*reference, BackgroundUB, 2),
              unsigned(reference->s() * reference->t() / 20))
        << "the content covers too little of the image";

    const Tolerance& t = c.tolerance;
    const ImageDifference d = compareImages(*reference, *deformed, t.maxChannelDifference, false);
    const ImageDifference f = compareImages(*reference, *without, t.maxChannelDifference, false);
    std::printf("[ fidelity ] %-34s max %3d  over(>%d) %.5f  mean %.4f | feature changes %.4f\n",
                c.name.c_str(), d.maxChannelDifference, t.maxChannelDifference,
                d.fractionOverThreshold, d.meanAbsDifference, f.fractionOverThreshold);
    ::testing::Test::RecordProperty("max", d.maxChannelDifference);
    ::testing::Test::RecordProperty("over", std::to_string(d.fractionOverThreshold));
    ::testing::Test::RecordProperty("mean", std::to_string(d.meanAbsDifference));
    ::testing::Test::RecordProperty("featureOver", std::to_string(f.fractionOverThreshold));

    EXPECT_TRUE(testsupport::imagesMatch(*reference, *deformed, t.maxChannelDifference,
                                         t.maxFractionOver, "deformed"));
    EXPECT_GT(f.fractionOverThreshold, std::max(MinFeatureFraction, 5.0 * t.maxFractionOver))
        << "the feature hardly changes the image: the case could not fail";
}

TEST_P(FixedFunctionFidelityGLTest, DeformedByIdentityMatchesUndeformed)
{
    checkCase(GetParam());
}

const osg::Material::Face Front = osg::Material::FRONT;
const osg::Material::Face Back = osg::Material::BACK;

// Light 1: positional, with attenuation; light 2: directional; light 3: a spot onto the centre.
void positionalLight(Scene& s, bool attenuate)
{
    osg::Light* l = s.addLight(1, osg::Vec4(1.5f, -2.5f, 1.5f, 1.0f));
    l->setDiffuse(osg::Vec4(1.0f, 0.9f, 0.8f, 1));
    l->setSpecular(osg::Vec4(1, 1, 1, 1));
    l->setConstantAttenuation(attenuate ? 0.3f : 1.0f);
    l->setLinearAttenuation(attenuate ? 0.15f : 0.0f);
    l->setQuadraticAttenuation(attenuate ? 0.08f : 0.0f);
}

void directionalLight(Scene& s, bool modesAbove = true)
{
    osg::Light* l = s.addLight(2, osg::Vec4(-1.0f, -0.5f, 1.0f, 0.0f), modesAbove);
    l->setDiffuse(osg::Vec4(0.5f, 0.6f, 1.0f, 1));
    l->setSpecular(osg::Vec4(1, 1, 1, 1));
}

void spotLight(Scene& s, bool spot)
{
    osg::Light* l = s.addLight(3, osg::Vec4(0.5f, -1.5f, 3.0f, 1.0f));
    l->setDiffuse(osg::Vec4(1.0f, 1.0f, 0.7f, 1));
    l->setDirection(osg::Vec3(-0.5f, 1.2f, -4.0f));
    l->setSpotCutoff(spot ? 25.0f : 180.0f);
    l->setSpotExponent(spot ? 12.0f : 0.0f);
}

void specularMaterial(Scene& s, float shininess)
{
    s.material->setSpecular(Front, osg::Vec4(0.8f, 0.8f, 0.7f, 1));
    s.material->setShininess(Front, shininess);
}

void colorMaterial(Scene& s, osg::Material::ColorMode mode, bool aboveTheDeformation)
{
    s.material->setColorMode(mode);
    s.material->setSpecular(Front, osg::Vec4(0.3f, 0.3f, 0.3f, 1));
    s.material->setShininess(Front, 16.0f);
    if (aboveTheDeformation)
    {
        s.below()->removeAttribute(osg::StateAttribute::MATERIAL);
        s.above()->setAttributeAndModes(s.material.get());
    }
    directionalLight(s);
}

osg::ref_ptr<osg::Texture2D> checkerTexture()
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(64, 64, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
        {
            unsigned char* p = image->data(x, y);
            const bool dark = ((x / 8) + (y / 8)) % 2 != 0;
            p[0] = dark ? 200 : 255;
            p[1] = dark ? 40 : 255;
            p[2] = dark ? 30 : 220;
            p[3] = 255;
        }
    osg::ref_ptr<osg::Texture2D> t = new osg::Texture2D(image.get());
    t->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    t->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    t->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);
    t->setWrap(osg::Texture::WRAP_T, osg::Texture::REPEAT);
    return t;
}

void fog(Scene& s, osg::Fog::Mode mode, bool on)
{
    osg::ref_ptr<osg::Fog> f = new osg::Fog;
    f->setMode(mode);
    f->setColor(osg::Vec4(0.9f, 0.9f, 0.85f, 1));
    f->setStart(4.0f);
    f->setEnd(9.0f);
    f->setDensity(mode == osg::Fog::EXP ? 0.15f : 0.12f);
    if (on)
        s.above()->setAttributeAndModes(f.get());
    positionalLight(s, false);
}

std::vector<FeatureCase> cases()
{
    using M = osg::Material;
    std::vector<FeatureCase> c;
    const auto add = [&c](const std::string& name, std::function<void(Scene&, bool)> build,
                          Scene::Content content = Scene::SPHERE)
    {
        FeatureCase f;
        f.name = name;
        f.build = std::move(build);
        f.content = content;
        c.push_back(f);
    };

    // Materials, lit by the headlight.
    add("MaterialAmbient",
        [](Scene& s, bool on) {
            s.material->setAmbient(Front,
                                   on ? osg::Vec4(0.8f, 0.3f, 0.1f, 1) : osg::Vec4(0, 0, 0, 1));
        });
    add("MaterialDiffuse",
        [](Scene& s, bool on) {
            s.material->setDiffuse(Front,
                                   on ? osg::Vec4(0.9f, 0.4f, 0.1f, 1) : osg::Vec4(0, 0, 0, 1));
        });
    add("MaterialSpecular",
        [](Scene& s, bool on)
        {
            if (on)
                specularMaterial(s, 20.0f);
        });
    add("MaterialShininess", [](Scene& s, bool on) { specularMaterial(s, on ? 60.0f : 8.0f); });
    add("MaterialShininessZero", [](Scene& s, bool on) { specularMaterial(s, on ? 0.0f : 20.0f); });
    add("MaterialEmission",
        [](Scene& s, bool on) {
            s.material->setEmission(Front,
                                    on ? osg::Vec4(0.3f, 0.0f, 0.3f, 1) : osg::Vec4(0, 0, 0, 1));
        });
    add("MaterialDiffuseAlpha",
        [](Scene& s, bool on)
        {
            s.material->setDiffuse(Front, osg::Vec4(0.6f, 0.6f, 0.6f, on ? 0.4f : 1.0f));
            s.below()->setAttributeAndModes(
                new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
        });
    add("LightModelAmbient",
        [](Scene& s, bool on)
        {
            s.lightModel->setAmbientIntensity(on ? osg::Vec4(0.6f, 0.5f, 0.2f, 1)
                                                 : osg::Vec4(0, 0, 0, 1));
        });
    add("Headlight",
        [](Scene& s, bool on)
        {
            s.headlight = on;
            specularMaterial(s, 30.0f);
        });

    // Scene lights above the deformation (no headlight).
    add("PositionalLightAttenuation",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            specularMaterial(s, 20.0f);
            positionalLight(s, on);
        });
    add("DirectionalLight",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            specularMaterial(s, 16.0f);
            s.addLight(1, osg::Vec4(0, -1, 0, 0))->setDiffuse(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
            if (on)
                directionalLight(s);
        });
    add("DirectionalLightEnabledBelow",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            directionalLight(s, false);
            s.below()->setMode(GL_LIGHT2, on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
        });
    add("HeadlightDisabledBelow",
        [](Scene& s, bool on)
        {
            directionalLight(s);
            if (on)
                s.below()->setMode(GL_LIGHT0, osg::StateAttribute::OFF);
        });
    add(
        "SpotLight",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            spotLight(s, on);
        },
        Scene::STAGE);
    add(
        "SeveralLights",
        [](Scene& s, bool on)
        {
            specularMaterial(s, 20.0f);
            if (!on)
                return;
            positionalLight(s, true);
            directionalLight(s);
            spotLight(s, true);
        },
        Scene::STAGE);
    add(
        "LocalViewer",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            specularMaterial(s, 12.0f);
            s.lightModel->setLocalViewer(on);
            directionalLight(s);
        },
        Scene::STAGE);

    // Linear transforms above and below the deformation (eye-space positions and normals).
    add(
        "TransformsAboveAndBelow",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            specularMaterial(s, 20.0f);
            s.lightModel->setLocalViewer(true);
            s.above()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
            positionalLight(s, true);
            spotLight(s, true);
            if (!on)
                return;
            s.attach->setMatrix(osg::Matrixd::rotate(0.3, 0, 0, 1) *
                                osg::Matrixd::translate(-0.2, 0.0, 0.1));
            s.inner->setMatrix(osg::Matrixd::scale(0.8, 0.8, 0.8) *
                               osg::Matrixd::rotate(0.7, osg::Vec3d(1, 1, 0)) *
                               osg::Matrixd::translate(0.2, 0.1, -0.1));
        },
        Scene::STAGE);

    // Two-sided lighting: the bowl's inside shows its back faces (back material, negated normal).
    add(
        "TwoSidedLighting",
        [](Scene& s, bool on)
        {
            s.lightModel->setTwoSided(on);
            directionalLight(s);
        },
        Scene::BOWL);
    add(
        "BackMaterial",
        [](Scene& s, bool on)
        {
            s.lightModel->setTwoSided(true);
            if (on)
                s.material->setDiffuse(Back, osg::Vec4(0.9f, 0.2f, 0.6f, 1));
            s.material->setShininess(Back, 40.0f);
            directionalLight(s);
        },
        Scene::BOWL);

    // Colour material: the per-vertex colours replace material colours.
    for (bool above : {true, false})
    {
        const std::string where = above ? "Above" : "Below";
        add("ColorMaterialAmbientAndDiffuse" + where, [above](Scene& s, bool on)
            { colorMaterial(s, on ? M::AMBIENT_AND_DIFFUSE : M::OFF, above); });
        add("ColorMaterialDiffuse" + where,
            [above](Scene& s, bool on) { colorMaterial(s, on ? M::DIFFUSE : M::OFF, above); });
    }
    add("ColorMaterialAmbient",
        [](Scene& s, bool on) { colorMaterial(s, on ? M::AMBIENT : M::OFF, true); });
    add("ColorMaterialEmission",
        [](Scene& s, bool on) { colorMaterial(s, on ? M::EMISSION : M::OFF, true); });
    add("ColorMaterialSpecular",
        [](Scene& s, bool on) { colorMaterial(s, on ? M::SPECULAR : M::OFF, true); });
    add("ColorMaterialOffBelowOverridesAbove",
        [](Scene& s, bool on)
        {
            colorMaterial(s, M::AMBIENT_AND_DIFFUSE, true);
            if (on)
                s.below()->setAttributeAndModes(baseMaterial().get());
        });

    // Lighting off: the vertex colours as they are.
    add("LightingOffBelow",
        [](Scene& s, bool on)
        {
            directionalLight(s);
            if (on)
                s.below()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        });
    add("LightingOffAbove",
        [](Scene& s, bool on)
        {
            directionalLight(s);
            if (on)
                s.above()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        });

    // Texture unit 0 and its texture matrix, modulated by the lit colour.
    add("Texture",
        [](Scene& s, bool on)
        {
            if (on)
                s.below()->setTextureAttributeAndModes(0, checkerTexture().get());
        });
    for (bool above : {true, false})
        add(std::string("TextureMatrix") + (above ? "Above" : "Below"),
            [above](Scene& s, bool on)
            {
                s.below()->setTextureAttributeAndModes(0, checkerTexture().get());
                if (on)
                    (above ? s.above() : s.below())
                        ->setTextureAttribute(
                            0, new osg::TexMat(osg::Matrixd::rotate(0.6, 0, 0, 1) *
                                               osg::Matrixd::scale(3.0, 2.0, 1.0) *
                                               osg::Matrixd::translate(0.3, 0.1, 0.0)));
            });

    // Fog from the fragment depth (the shader writes |eye z| to gl_FogFragCoord).
    add(
        "FogLinear", [](Scene& s, bool on) { fog(s, osg::Fog::LINEAR, on); }, Scene::STAGE);
    add(
        "FogExp", [](Scene& s, bool on) { fog(s, osg::Fog::EXP, on); }, Scene::STAGE);
    add(
        "FogExp2", [](Scene& s, bool on) { fog(s, osg::Fog::EXP2, on); }, Scene::STAGE);
    add(
        "TwoSidedColorMaterial",
        [](Scene& s, bool on)
        {
            s.lightModel->setTwoSided(true);
            colorMaterial(s, on ? osg::Material::AMBIENT_AND_DIFFUSE : osg::Material::OFF, false);
        },
        Scene::BOWL);
    return c;
}

INSTANTIATE_TEST_SUITE_P(Features, FixedFunctionFidelityGLTest, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<FeatureCase>& info)
                         { return info.param.name; });

// Known gaps, disabled so the suite stays green; run with --gtest_also_run_disabled_tests.
// Both two-sided cases fail because the cull resolves GL_VERTEX_PROGRAM_TWO_SIDE only from the
// StateSets above the deformation (DeformationCache::cull, resolveLighting), and
// LightingUniformVisitor does not mirror a LightModel's two-sidedness below it.
FeatureCase twoSidedCase(const std::string& name, bool twoSidedAbove)
{
    FeatureCase c;
    c.name = name;
    c.content = Scene::BOWL;
    c.build = [twoSidedAbove](Scene& s, bool on)
    {
        s.lightModel->setTwoSided(twoSidedAbove);
        if (on)
        {
            osg::ref_ptr<osg::LightModel> lm = new osg::LightModel(*s.lightModel);
            lm->setTwoSided(!twoSidedAbove);
            s.below()->setAttributeAndModes(lm.get());
        }
        directionalLight(s);
    };
    return c;
}

TEST(FixedFunctionFidelityMoreGLTest, TwoSidedLightModelBelowTheDeformation)
{
    checkCase(twoSidedCase("TwoSidedBelow", false));
}

TEST(FixedFunctionFidelityMoreGLTest, OneSidedLightModelBelowTwoSidedAbove)
{
    checkCase(twoSidedCase("OneSidedBelow", true));
}

// StateSets below the deformation that change after the subgraph was first drawn: the nodekit
// mirrors them into uniforms only when the deformation's children change
// (DeformationCache::prepareSubgraph), so later edits of modes or materials below are missed.
void changeBelowAfterFirstFrames(const std::function<void(Scene&)>& change,
                                 bool tellTheNode = false)
{
    Scene plain;
    directionalLight(plain);
    change(plain);
    osg::ref_ptr<osg::Image> reference = render(plain);

    Scene scene;
    directionalLight(scene);
    insertIdentityDeformation(scene);
    osg::ref_ptr<osg::Image> changed = render(
        scene,
        [&scene, &change, tellTheNode](unsigned int i)
        {
            if (i == 3)
            {
                change(scene);
                if (tellTheNode)
                    scene.deformation->dirtySubgraphState();
            }
        },
        5);
    ASSERT_TRUE(reference && changed);
    EXPECT_TRUE(testsupport::imagesMatch(*reference, *changed, 2, 0.002, "changed"));
}

TEST(FixedFunctionFidelityKnownGapsGLTest, DISABLED_LightingSwitchedOffBelowAfterFirstFrames)
{
    changeBelowAfterFirstFrames([](Scene& s)
                                { s.below()->setMode(GL_LIGHTING, osg::StateAttribute::OFF); });
}

TEST(FixedFunctionFidelityKnownGapsGLTest, DISABLED_ColorMaterialSetBelowAfterFirstFrames)
{
    changeBelowAfterFirstFrames([](Scene& s) { s.material->setColorMode(osg::Material::DIFFUSE); });
}

// The documented way: DeformationNode::dirtySubgraphState() after changing state below.
TEST(FixedFunctionFidelityMoreGLTest,
     LightingSwitchedOffBelowAfterFirstFramesWithDirtySubgraphState)
{
    changeBelowAfterFirstFrames(
        [](Scene& s) { s.below()->setMode(GL_LIGHTING, osg::StateAttribute::OFF); }, true);
}

TEST(FixedFunctionFidelityMoreGLTest, ColorMaterialSetBelowAfterFirstFramesWithDirtySubgraphState)
{
    changeBelowAfterFirstFrames([](Scene& s) { s.material->setColorMode(osg::Material::DIFFUSE); },
                                true);
}

// SEPARATE_SPECULAR_COLOR adds specular after texturing: the nodekit passes the colour control
// in a uniform (no built-in tells it) and enables GL_COLOR_SUM for the secondary colour.
TEST(FixedFunctionFidelityMoreGLTest, SeparateSpecularColor)
{
    FeatureCase c;
    c.name = "SeparateSpecular";
    c.build = [](Scene& s, bool on)
    {
        specularMaterial(s, 10.0f);
        s.below()->setTextureAttributeAndModes(0, checkerTexture().get());
        s.lightModel->setColorControl(on ? osg::LightModel::SEPARATE_SPECULAR_COLOR
                                         : osg::LightModel::SINGLE_COLOR);
    };
    checkCase(c);
}

} // namespace
