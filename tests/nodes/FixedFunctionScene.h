// SPDX-License-Identifier: MIT
// The scene, the renders and the check of the fixed-function fidelity tests
// (FixedFunctionFidelityGLTest.cpp, FixedFunctionFidelityMoreGLTest.cpp): see the first.
#pragma once

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>

#include <support/ImageCompare.h>
#include <support/TestScenes.h>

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

namespace fixedfunction
{

using namespace osgTrilinear;
using testsupport::compareImages;
using testsupport::ImageDifference;

const osg::Vec4 Background(0.2f, 0.2f, 0.4f, 1.0f);
const osg::Vec4ub BackgroundUB(51, 51, 102, 255);

inline osg::ref_ptr<osg::Geometry> makeSphere(float radius, int slices, int stacks,
                                              double phi0 = 0.0, double phi1 = osg::PI)
{
    return testsupport::makeLatLongSphere(radius, slices, stacks, phi0, phi1);
}

using testsupport::makeFloor;

// Front and back deliberately different, so a shader that mixes them up fails every case.
inline osg::ref_ptr<osg::Material> baseMaterial()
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
inline void PrintTo(const FeatureCase& c, std::ostream* os)
{
    *os << c.name;
}

// The parameterised cases of FixedFunctionFidelityGLTest (FixedFunctionFidelityCases.cpp).
std::vector<FeatureCase> fidelityCases();

// The identity on the content's box, not linear: a 4x4x4 grid whose middle 2x2x2 cells hold the
// content, with one corner of the domain moved (that changes the polynomial of the corner cell
// only, which holds no geometry).
inline osg::ref_ptr<DeformationGrid> identityGridAround(const osg::Node& content)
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
inline osg::ref_ptr<osg::Image>
render(const Scene& scene, const std::function<void(unsigned int)>& beforeFrame = nullptr,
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
inline void insertIdentityDeformation(Scene& scene)
{
    osg::ref_ptr<DeformationGrid> grid = identityGridAround(*scene.content);
    EXPECT_FALSE(grid->isLinear());
    scene.attach->removeChild(scene.content.get());
    grid->addChild(scene.content.get());
    scene.attach->addChild(grid.get());
    scene.deformation = grid;
}

inline osg::ref_ptr<osg::Image> renderCase(const FeatureCase& c, bool feature, bool deformed)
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

// The three renders of a case and its two assertions.
inline void checkCase(const FeatureCase& c)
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

const osg::Material::Face Front = osg::Material::FRONT;
const osg::Material::Face Back = osg::Material::BACK;

// Light 1: positional, with attenuation; light 2: directional; light 3: a spot onto the centre.
inline void positionalLight(Scene& s, bool attenuate)
{
    osg::Light* l = s.addLight(1, osg::Vec4(1.5f, -2.5f, 1.5f, 1.0f));
    l->setDiffuse(osg::Vec4(1.0f, 0.9f, 0.8f, 1));
    l->setSpecular(osg::Vec4(1, 1, 1, 1));
    l->setConstantAttenuation(attenuate ? 0.3f : 1.0f);
    l->setLinearAttenuation(attenuate ? 0.15f : 0.0f);
    l->setQuadraticAttenuation(attenuate ? 0.08f : 0.0f);
}

inline void directionalLight(Scene& s, bool modesAbove = true)
{
    osg::Light* l = s.addLight(2, osg::Vec4(-1.0f, -0.5f, 1.0f, 0.0f), modesAbove);
    l->setDiffuse(osg::Vec4(0.5f, 0.6f, 1.0f, 1));
    l->setSpecular(osg::Vec4(1, 1, 1, 1));
}

inline void spotLight(Scene& s, bool spot)
{
    osg::Light* l = s.addLight(3, osg::Vec4(0.5f, -1.5f, 3.0f, 1.0f));
    l->setDiffuse(osg::Vec4(1.0f, 1.0f, 0.7f, 1));
    l->setDirection(osg::Vec3(-0.5f, 1.2f, -4.0f));
    l->setSpotCutoff(spot ? 25.0f : 180.0f);
    l->setSpotExponent(spot ? 12.0f : 0.0f);
}

inline void specularMaterial(Scene& s, float shininess)
{
    s.material->setSpecular(Front, osg::Vec4(0.8f, 0.8f, 0.7f, 1));
    s.material->setShininess(Front, shininess);
}

inline void colorMaterial(Scene& s, osg::Material::ColorMode mode, bool aboveTheDeformation)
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

inline osg::ref_ptr<osg::Texture2D> checkerTexture()
{
    return testsupport::makeCheckerTexture();
}

inline void fog(Scene& s, osg::Fog::Mode mode, bool on)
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

} // namespace fixedfunction
