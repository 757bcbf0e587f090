// SPDX-License-Identifier: MIT
// Fixed-function fidelity, the cases outside the parameterised list (see
// FixedFunctionFidelityGLTest.cpp): LightModels below the deformation, state changed below it
// after the first frames, separate specular colour.
#include "FixedFunctionScene.h"

using namespace fixedfunction;

namespace
{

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

// StateSets below the deformation that change after the subgraph was first drawn: picked up by
// the signature of the state below taken at every cull (dirtySubgraphState() is not needed).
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

TEST(FixedFunctionFidelityMoreGLTest, LightingSwitchedOffBelowAfterFirstFrames)
{
    changeBelowAfterFirstFrames([](Scene& s)
                                { s.below()->setMode(GL_LIGHTING, osg::StateAttribute::OFF); });
}

TEST(FixedFunctionFidelityMoreGLTest, ColorMaterialSetBelowAfterFirstFrames)
{
    changeBelowAfterFirstFrames([](Scene& s) { s.material->setColorMode(osg::Material::DIFFUSE); });
}

// DeformationNode::dirtySubgraphState() after changing state below still works (it forces the
// mirroring at the next cull).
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
// in a define (no built-in tells it) and enables GL_COLOR_SUM for the secondary colour.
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
