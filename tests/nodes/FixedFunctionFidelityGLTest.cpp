// Fixed-function fidelity (docs/DESIGN.md section 6, issue 4 point 2): under a deformation that is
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
// materials changed below the deformation after the first frames, with and without
// DeformationNode::dirtySubgraphState() (the nodekit takes a signature of the state below at
// every cull and mirrors it again when it changes).
//
// The rest of the fixed-function vertex stage (texture units 0-7, TexGen, GL_NORMALIZE and
// GL_RESCALE_NORMAL, scaled matrices, secondary colours, fog coordinates, points, clip planes,
// lights below the deformation) is in DropInCorpusGLTest, on the identity oracle of issue 10.
//
// Not covered: per-pixel lighting (the emulation is per vertex, like the fixed pipeline, and
// per-pixel programs are the application's own, see UserShaderGLTest); flat shading; the HARDWARE
// evaluation mode; real GPUs (every number here is llvmpipe's); deformations that are not the
// identity (shading then follows the deformed normals by design, see NormalMethodGLTest).
#include "FixedFunctionScene.h"

using namespace fixedfunction;

namespace
{

class FixedFunctionFidelityGLTest : public ::testing::TestWithParam<FeatureCase>
{
};

TEST_P(FixedFunctionFidelityGLTest, DeformedByIdentityMatchesUndeformed)
{
    checkCase(GetParam());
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

// A LightModel below the deformation that differs from the one above in its two-sidedness.
} // namespace
