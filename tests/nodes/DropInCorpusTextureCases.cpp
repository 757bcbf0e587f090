// SPDX-License-Identifier: MIT
// The texture cases of the drop-in corpus: TexGen (modes and nodes), texture units, targets.
#include "DropInCorpus.h"

#include <support/TestScenes.h>

#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osg/TexEnv>
#include <osg/TexEnvCombine>
#include <osg/TexGen>
#include <osg/TexGenNode>
#include <osg/TexMat>
#include <osg/Texture1D>
#include <osg/Texture3D>
#include <osg/TextureCubeMap>
#include <osg/TextureRectangle>

#include <cmath>

namespace dropincorpus
{

using namespace testsupport;

// TexGen, each of the five modes (osgDB's .osg environment maps, osgFX, ive files).
void addTexGenCases(Corpus& c)
{
    add(c, "TexGenSphereMap",
        [](bool on)
        { return texGenSphere(makeCheckerTexture().get(), osg::TexGen::SPHERE_MAP, on); });
    add(c, "TexGenReflectionMapCube",
        [](bool on) { return texGenSphere(cubeMap().get(), osg::TexGen::REFLECTION_MAP, on); });
    add(c, "TexGenNormalMapCube",
        [](bool on) { return texGenSphere(cubeMap().get(), osg::TexGen::NORMAL_MAP, on); });
    add(
        c, "TexGenObjectLinear",
        [](bool on)
        { return texGenSphere(makeCheckerTexture().get(), osg::TexGen::OBJECT_LINEAR, on); },
        false); // the bake generates from the deformed vertices, the GPU from the undeformed
    add(
        c, "TexGenEyeLinear",
        [](bool on)
        { return texGenSphere(makeCheckerTexture().get(), osg::TexGen::EYE_LINEAR, on); },
        false);
    add(c, "TexGenNodeEyeLinearAbove",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            osg::ref_ptr<osg::TexGenNode> node = new osg::TexGenNode;
            node->setTextureUnit(0);
            node->setTexGen(texGen(osg::TexGen::EYE_LINEAR).get());
            node->addChild(s.model.get());
            s.root->replaceChild(s.model.get(), node.get());
            s.parent = node;
            if (on)
                for (GLenum m :
                     {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T, GL_TEXTURE_GEN_R, GL_TEXTURE_GEN_Q})
                    s.root->getOrCreateStateSet()->setTextureMode(0, m, osg::StateAttribute::ON);
            return s;
        });
}

// TexGenNodes above and below the deformation.
void addTexGenNodeCases(Corpus& c)
{
    // TexGenNodes of the other modes: positional state, their mode reaches the default program
    // from the render stage (above the deformation: culled before it; below it: inside).
    add(c, "TexGenNodeSphereMapAbove",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            osg::ref_ptr<osg::TexGenNode> node = new osg::TexGenNode;
            node->setTextureUnit(0);
            node->setTexGen(texGen(on ? osg::TexGen::SPHERE_MAP : osg::TexGen::EYE_LINEAR).get());
            node->addChild(s.model.get());
            s.root->replaceChild(s.model.get(), node.get());
            s.parent = node;
            for (GLenum m : {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T})
                s.root->getOrCreateStateSet()->setTextureMode(0, m, osg::StateAttribute::ON);
            return s;
        });
    add(
        c, "TexGenNodeObjectLinearBelow",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            osg::ref_ptr<osg::TexGenNode> node = new osg::TexGenNode;
            node->setTextureUnit(0);
            node->setTexGen(
                texGen(on ? osg::TexGen::OBJECT_LINEAR : osg::TexGen::SPHERE_MAP).get());
            osg::Group* model = s.model->asGroup();
            osg::ref_ptr<osg::Node> geode = model->getChild(0);
            node->addChild(geode.get());
            model->replaceChild(geode.get(), node.get());
            for (GLenum m :
                 {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T, GL_TEXTURE_GEN_R, GL_TEXTURE_GEN_Q})
                modelState(s)->setTextureMode(0, m, osg::StateAttribute::ON);
            return s;
        },
        false);
    add(
        c, "TexGenOnlySAndT",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            modelState(s)->setTextureAttribute(0, texGen(osg::TexGen::OBJECT_LINEAR).get());
            modelState(s)->setTextureMode(0, GL_TEXTURE_GEN_S, osg::StateAttribute::ON);
            if (on)
                modelState(s)->setTextureMode(0, GL_TEXTURE_GEN_T, osg::StateAttribute::ON);
            return s;
        },
        false);
}

// Texture units other than 0: coordinates, matrices, TexGen, combiners.
void addTextureUnitCases(Corpus& c)
{
    add(c, "TextureUnit1OwnCoordinates",
        [](bool on)
        {
            OracleScene s = sphereScene();
            copyTexCoords(*firstGeometry(s), 1, 3.0f, 0.1f);
            if (on)
                modelState(s)->setTextureAttributeAndModes(1, makeCheckerTexture().get());
            return s;
        });
    add(c, "TextureMatrixUnit2",
        [](bool on)
        {
            OracleScene s = sphereScene();
            copyTexCoords(*firstGeometry(s), 2, 1.0f, 0.0f);
            modelState(s)->setTextureAttributeAndModes(2, makeCheckerTexture().get());
            if (on)
                modelState(s)->setTextureAttribute(
                    2, new osg::TexMat(osg::Matrixd::rotate(0.7, 0, 0, 1) *
                                       osg::Matrixd::scale(4.0, 2.5, 1.0)));
            return s;
        });
    add(c, "TwoUnitsTexGenOnUnit3",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            if (on)
            {
                modelState(s)->setTextureAttributeAndModes(3, cubeMap().get());
                modelState(s)->setTextureAttributeAndModes(
                    3, texGen(osg::TexGen::REFLECTION_MAP).get());
                modelState(s)->setTextureAttribute(3, new osg::TexEnv(osg::TexEnv::ADD));
            }
            return s;
        });
    add(c, "Dot3BumpOnUnit1",
        [](bool on)
        {
            // osgFX-style DOT3: the light vector in the vertex colour, the normal map on unit 1.
            OracleScene s = sphereScene(true);
            copyTexCoords(*firstGeometry(s), 1, 2.0f, 0.0f);
            modelState(s)->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            if (on)
            {
                osg::ref_ptr<osg::TexEnvCombine> dot3 = new osg::TexEnvCombine;
                dot3->setCombine_RGB(osg::TexEnvCombine::DOT3_RGB);
                dot3->setSource0_RGB(osg::TexEnvCombine::TEXTURE);
                dot3->setSource1_RGB(osg::TexEnvCombine::PRIMARY_COLOR);
                modelState(s)->setTextureAttributeAndModes(1, normalMap().get());
                modelState(s)->setTextureAttribute(1, dot3.get());
            }
            return s;
        });
}

// Texture targets other than 2D: 1D, 3D, rectangle.
void addTextureTargetCases(Corpus& c)
{
    add(
        c, "Texture1DContours",
        [](bool on)
        {
            osg::ref_ptr<osg::Texture1D> t = filtered(
                new osg::Texture1D(gradientImage(16, 1, 1, osg::Vec3(1.0f, 0.9f, 0.3f)).get()));
            return texGenSphere(t.get(), osg::TexGen::OBJECT_LINEAR, on);
        },
        false);
    add(
        c, "Texture3DObjectLinear",
        [](bool on)
        {
            osg::ref_ptr<osg::Texture3D> t =
                filtered(new osg::Texture3D(gradientImage(8, 8, 8, osg::Vec3(1, 1, 1)).get()));
            return texGenSphere(t.get(), osg::TexGen::OBJECT_LINEAR, on);
        },
        false);
    add(c, "TextureRectangle",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::TextureRectangle> t = new osg::TextureRectangle(
                gradientImage(32, 32, 1, osg::Vec3(1.0f, 0.6f, 0.9f)).get());
            t->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
            t->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
            modelState(s)->setTextureAttributeAndModes(0, t.get());
            // Rectangle textures take texel coordinates.
            if (on)
                modelState(s)->setTextureAttribute(
                    0, new osg::TexMat(osg::Matrixd::scale(32.0, 32.0, 1.0)));
            return s;
        });
}

} // namespace dropincorpus
