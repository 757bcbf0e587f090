// SPDX-License-Identifier: MIT
// The case table of the fixed-function fidelity test (FixedFunctionFidelityGLTest.cpp runs it
// with the harness of FixedFunctionScene.h): each case builds its scene with the feature on or
// off.
#include "FixedFunctionScene.h"

namespace fixedfunction
{

namespace
{

void addCase(std::vector<FeatureCase>& c, const std::string& name,
             std::function<void(Scene&, bool)> build, Scene::Content content = Scene::SPHERE)
{
    FeatureCase f;
    f.name = name;
    f.build = std::move(build);
    f.content = content;
    c.push_back(f);
}

// Materials, lit by the headlight.
void materialCases(std::vector<FeatureCase>& c)
{
    // Materials, lit by the headlight.
    addCase(c, "MaterialAmbient",
            [](Scene& s, bool on) {
                s.material->setAmbient(Front,
                                       on ? osg::Vec4(0.8f, 0.3f, 0.1f, 1) : osg::Vec4(0, 0, 0, 1));
            });
    addCase(c, "MaterialDiffuse",
            [](Scene& s, bool on) {
                s.material->setDiffuse(Front,
                                       on ? osg::Vec4(0.9f, 0.4f, 0.1f, 1) : osg::Vec4(0, 0, 0, 1));
            });
    addCase(c, "MaterialSpecular",
            [](Scene& s, bool on)
            {
                if (on)
                    specularMaterial(s, 20.0f);
            });
    addCase(c, "MaterialShininess",
            [](Scene& s, bool on) { specularMaterial(s, on ? 60.0f : 8.0f); });
    addCase(c, "MaterialShininessZero",
            [](Scene& s, bool on) { specularMaterial(s, on ? 0.0f : 20.0f); });
    addCase(c, "MaterialEmission",
            [](Scene& s, bool on) {
                s.material->setEmission(Front, on ? osg::Vec4(0.3f, 0.0f, 0.3f, 1)
                                                  : osg::Vec4(0, 0, 0, 1));
            });
    addCase(c, "MaterialDiffuseAlpha",
            [](Scene& s, bool on)
            {
                s.material->setDiffuse(Front, osg::Vec4(0.6f, 0.6f, 0.6f, on ? 0.4f : 1.0f));
                s.below()->setAttributeAndModes(
                    new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
            });
    addCase(c, "LightModelAmbient",
            [](Scene& s, bool on)
            {
                s.lightModel->setAmbientIntensity(on ? osg::Vec4(0.6f, 0.5f, 0.2f, 1)
                                                     : osg::Vec4(0, 0, 0, 1));
            });
    addCase(c, "Headlight",
            [](Scene& s, bool on)
            {
                s.headlight = on;
                specularMaterial(s, 30.0f);
            });
}

// Scene lights above the deformation (no headlight).
void sceneLightCases(std::vector<FeatureCase>& c)
{
    // Scene lights above the deformation (no headlight).
    addCase(c, "PositionalLightAttenuation",
            [](Scene& s, bool on)
            {
                s.headlight = false;
                specularMaterial(s, 20.0f);
                positionalLight(s, on);
            });
    addCase(c, "DirectionalLight",
            [](Scene& s, bool on)
            {
                s.headlight = false;
                specularMaterial(s, 16.0f);
                s.addLight(1, osg::Vec4(0, -1, 0, 0))->setDiffuse(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
                if (on)
                    directionalLight(s);
            });
    addCase(c, "DirectionalLightEnabledBelow",
            [](Scene& s, bool on)
            {
                s.headlight = false;
                directionalLight(s, false);
                s.below()->setMode(GL_LIGHT2,
                                   on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
            });
    addCase(c, "HeadlightDisabledBelow",
            [](Scene& s, bool on)
            {
                directionalLight(s);
                if (on)
                    s.below()->setMode(GL_LIGHT0, osg::StateAttribute::OFF);
            });
    addCase(
        c, "SpotLight",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            spotLight(s, on);
        },
        Scene::STAGE);
    addCase(
        c, "SeveralLights",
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
    addCase(
        c, "LocalViewer",
        [](Scene& s, bool on)
        {
            s.headlight = false;
            specularMaterial(s, 12.0f);
            s.lightModel->setLocalViewer(on);
            directionalLight(s);
        },
        Scene::STAGE);
}

// Linear transforms above and below the deformation (eye-space positions and normals).
void transformCases(std::vector<FeatureCase>& c)
{
    // Linear transforms above and below the deformation (eye-space positions and normals).
    addCase(
        c, "TransformsAboveAndBelow",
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
}

// Two-sided lighting: the bowl's inside shows its back faces (back material, negated normal).
void twoSidedCases(std::vector<FeatureCase>& c)
{
    // Two-sided lighting: the bowl's inside shows its back faces (back material, negated normal).
    addCase(
        c, "TwoSidedLighting",
        [](Scene& s, bool on)
        {
            s.lightModel->setTwoSided(on);
            directionalLight(s);
        },
        Scene::BOWL);
    addCase(
        c, "BackMaterial",
        [](Scene& s, bool on)
        {
            s.lightModel->setTwoSided(true);
            if (on)
                s.material->setDiffuse(Back, osg::Vec4(0.9f, 0.2f, 0.6f, 1));
            s.material->setShininess(Back, 40.0f);
            directionalLight(s);
        },
        Scene::BOWL);
}

// Colour material: the per-vertex colours replace material colours.
void colorMaterialCases(std::vector<FeatureCase>& c)
{
    using M = osg::Material;
    // Colour material: the per-vertex colours replace material colours.
    for (bool above : {true, false})
    {
        const std::string where = above ? "Above" : "Below";
        addCase(c, "ColorMaterialAmbientAndDiffuse" + where,
                [above](Scene& s, bool on)
                { colorMaterial(s, on ? M::AMBIENT_AND_DIFFUSE : M::OFF, above); });
        addCase(c, "ColorMaterialDiffuse" + where,
                [above](Scene& s, bool on) { colorMaterial(s, on ? M::DIFFUSE : M::OFF, above); });
    }
    addCase(c, "ColorMaterialAmbient",
            [](Scene& s, bool on) { colorMaterial(s, on ? M::AMBIENT : M::OFF, true); });
    addCase(c, "ColorMaterialEmission",
            [](Scene& s, bool on) { colorMaterial(s, on ? M::EMISSION : M::OFF, true); });
    addCase(c, "ColorMaterialSpecular",
            [](Scene& s, bool on) { colorMaterial(s, on ? M::SPECULAR : M::OFF, true); });
    addCase(c, "ColorMaterialOffBelowOverridesAbove",
            [](Scene& s, bool on)
            {
                colorMaterial(s, M::AMBIENT_AND_DIFFUSE, true);
                if (on)
                    s.below()->setAttributeAndModes(baseMaterial().get());
            });
}

// Lighting off, and texture unit 0 with its texture matrix.
void unlitAndTextureCases(std::vector<FeatureCase>& c)
{
    // Lighting off: the vertex colours as they are.
    addCase(c, "LightingOffBelow",
            [](Scene& s, bool on)
            {
                directionalLight(s);
                if (on)
                    s.below()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
            });
    addCase(c, "LightingOffAbove",
            [](Scene& s, bool on)
            {
                directionalLight(s);
                if (on)
                    s.above()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
            });

    // Texture unit 0 and its texture matrix, modulated by the lit colour.
    addCase(c, "Texture",
            [](Scene& s, bool on)
            {
                if (on)
                    s.below()->setTextureAttributeAndModes(0, checkerTexture().get());
            });
    for (bool above : {true, false})
        addCase(c, std::string("TextureMatrix") + (above ? "Above" : "Below"),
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
}

// Fog from the fragment depth (the shader writes |eye z| to gl_FogFragCoord).
void fogCases(std::vector<FeatureCase>& c)
{
    // Fog from the fragment depth (the shader writes |eye z| to gl_FogFragCoord).
    addCase(
        c, "FogLinear", [](Scene& s, bool on) { fog(s, osg::Fog::LINEAR, on); }, Scene::STAGE);
    addCase(
        c, "FogExp", [](Scene& s, bool on) { fog(s, osg::Fog::EXP, on); }, Scene::STAGE);
    addCase(
        c, "FogExp2", [](Scene& s, bool on) { fog(s, osg::Fog::EXP2, on); }, Scene::STAGE);
    addCase(
        c, "TwoSidedColorMaterial",
        [](Scene& s, bool on)
        {
            s.lightModel->setTwoSided(true);
            colorMaterial(s, on ? osg::Material::AMBIENT_AND_DIFFUSE : osg::Material::OFF, false);
        },
        Scene::BOWL);
}

} // namespace

std::vector<FeatureCase> fidelityCases()
{
    std::vector<FeatureCase> c;
    materialCases(c);
    sceneLightCases(c);
    transformCases(c);
    twoSidedCases(c);
    colorMaterialCases(c);
    unlitAndTextureCases(c);
    fogCases(c);
    return c;
}

} // namespace fixedfunction
