// SPDX-License-Identifier: MIT
// The state cases of the drop-in corpus: normals, arrays, points, clip planes, lights, materials.
#include "DropInCorpus.h"

#include <support/TestScenes.h>

#include <osg/ClipNode>
#include <osg/ClipPlane>
#include <osg/Fog>
#include <osg/Geode>
#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Point>
#include <osg/PointSprite>
#include <osg/TexEnv>
#include <osg/TexGen>

#include <cmath>

namespace dropincorpus
{

using namespace testsupport;

// Normals as the fixed pipeline has them.
void addNormalCases(Corpus& c)
{
    add(
        c, "ScaledWithoutNormalize",
        [](bool on)
        {
            OracleScene s = scaledSphere(osg::Matrixd::scale(1.4, 1.4, 1.4));
            modelState(s)->setMode(GL_NORMALIZE,
                                   on ? osg::StateAttribute::OFF : osg::StateAttribute::ON);
            return s;
        },
        false); // the bake moves the scale into the vertices
    add(
        c, "RescaleNormal",
        [](bool on)
        {
            OracleScene s = scaledSphere(osg::Matrixd::scale(0.6, 0.6, 0.6));
            modelState(s)->setMode(GL_RESCALE_NORMAL,
                                   on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
            return s;
        },
        false);
    add(
        c, "NonUnitNormals",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::Vec3Array* n = static_cast<osg::Vec3Array*>(firstGeometry(s)->getNormalArray());
            if (on)
                for (osg::Vec3& v : *n)
                    v *= 0.55f;
            return s;
        },
        false); // the bake normalises
    add(c, "NonUnitNormalsNormalized",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::Vec3Array* n = static_cast<osg::Vec3Array*>(firstGeometry(s)->getNormalArray());
            for (osg::Vec3& v : *n)
                v *= 0.55f;
            if (on)
                modelState(s)->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
            return s;
        });
    add(
        c, "NonUniformScaleNormalized",
        [](bool on)
        {
            OracleScene s = scaledSphere(on ? osg::Matrixd::scale(1.6, 0.5, 0.9)
                                            : osg::Matrixd::scale(0.5, 1.6, 0.9));
            modelState(s)->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
            return s;
        },
        false);
}

// Secondary colour and fog coordinate arrays.
void addArrayCases(Corpus& c)
{
    add(c, "SecondaryColorArrayUnlit",
        [](bool on)
        {
            OracleScene s = sphereScene(true);
            modelState(s)->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
            modelState(s)->setMode(GL_COLOR_SUM, osg::StateAttribute::ON);
            if (on)
            {
                osg::Geometry* g = firstGeometry(s);
                osg::ref_ptr<osg::Vec3Array> sc = new osg::Vec3Array;
                const osg::Vec3Array* v = static_cast<const osg::Vec3Array*>(g->getVertexArray());
                for (const osg::Vec3& p : *v)
                    sc->push_back(osg::Vec3(0.3f + 0.3f * p.z(), 0.0f, 0.4f - 0.3f * p.x()));
                g->setSecondaryColorArray(sc.get(), osg::Array::BIND_PER_VERTEX);
            }
            return s;
        });
    add(c, "FogCoordinateArray",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::Geometry* g = firstGeometry(s);
            osg::ref_ptr<osg::FloatArray> f = new osg::FloatArray;
            const osg::Vec3Array* v = static_cast<const osg::Vec3Array*>(g->getVertexArray());
            for (const osg::Vec3& p : *v)
                f->push_back(8.0f * (0.5f + 0.5f * p.x()));
            g->setFogCoordArray(f.get(), osg::Array::BIND_PER_VERTEX);
            osg::ref_ptr<osg::Fog> fog = new osg::Fog;
            fog->setMode(osg::Fog::LINEAR);
            fog->setStart(1.0f);
            fog->setEnd(8.0f);
            fog->setColor(osg::Vec4(0.9f, 0.9f, 0.8f, 1));
            fog->setFogCoordinateSource(on ? GLint(osg::Fog::FOG_COORDINATE)
                                           : GLint(osg::Fog::FRAGMENT_DEPTH));
            modelState(s)->setAttributeAndModes(fog.get());
            return s;
        });
}

// Points (distance attenuation, sprites) and clip planes.
void addPointAndClipCases(Corpus& c)
{
    // Points: distance attenuation and sprites.
    const auto points = []()
    {
        osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
        osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
        osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < 5; ++j)
                for (int i = 0; i < 5; ++i)
                {
                    v->push_back(osg::Vec3(-1.2f + 0.6f * i, -1.5f + 1.0f * k, -1.0f + 0.5f * j));
                    c->push_back(osg::Vec4(0.3f + 0.15f * i, 0.9f - 0.2f * k, 0.2f + 0.2f * j, 1));
                }
        g->setVertexArray(v.get());
        g->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
        g->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, v->size()));
        OracleScene s = scene(g.get(), false);
        modelState(s)->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        return s;
    };
    add(c, "PointSizeAttenuation",
        [points](bool on)
        {
            OracleScene s = points();
            osg::ref_ptr<osg::Point> p = new osg::Point(14.0f);
            p->setMinSize(1.0f);
            p->setMaxSize(40.0f);
            if (on)
                p->setDistanceAttenuation(osg::Vec3(0.0f, 0.08f, 0.02f));
            modelState(s)->setAttributeAndModes(p.get());
            return s;
        });
    add(c, "PointSprite",
        [points](bool on)
        {
            OracleScene s = points();
            modelState(s)->setAttributeAndModes(new osg::Point(16.0f));
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(0, new osg::PointSprite);
            return s;
        });

    // Clip planes (an osg::ClipNode above the model, as osgSim and loaders place them).
    add(c, "ClipPlaneAbove",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::ClipNode> clip = new osg::ClipNode;
            if (on)
                clip->addClipPlane(new osg::ClipPlane(0, 0.4, -0.3, 1.0, -0.2));
            clip->addChild(s.model.get());
            s.root->replaceChild(s.model.get(), clip.get());
            s.parent = clip;
            return s;
        });
}

// The lighting differences of the report: lights at the root and in the model.
void addLightCases(Corpus& c)
{
    // The lighting differences of the report.
    add(c, "ExporterRootLights",
        [](bool on)
        {
            // A modelling tool's export: the model's root StateSet enables GL_LIGHT0 and
            // GL_LIGHT1, a LightModel with a separate specular colour and zero ambient; light 1
            // is an osg::LightSource of the model.
            OracleScene s = sphereScene();
            osg::StateSet* ss = modelState(s);
            osg::ref_ptr<osg::Material> m = material(12.0f);
            m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(0.6f, 0.6f, 0.6f, 1));
            m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.9f, 0.9f, 0.9f, 1));
            ss->setAttributeAndModes(m.get());
            ss->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            osg::ref_ptr<osg::LightSource> second = new osg::LightSource;
            second->getLight()->setLightNum(1);
            second->getLight()->setPosition(osg::Vec4(-1.0f, -0.3f, 0.6f, 0.0f));
            second->getLight()->setDiffuse(osg::Vec4(0.3f, 0.3f, 0.6f, 1));
            second->getLight()->setSpecular(osg::Vec4(0.6f, 0.6f, 0.9f, 1));
            s.model->asGroup()->addChild(second.get());
            s.root->getOrCreateStateSet()->setMode(GL_LIGHT0, osg::StateAttribute::OFF);
            if (on)
            {
                ss->setMode(GL_LIGHT0, osg::StateAttribute::ON);
                ss->setMode(GL_LIGHT1, osg::StateAttribute::ON);
                osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
                lm->setColorControl(osg::LightModel::SEPARATE_SPECULAR_COLOR);
                lm->setAmbientIntensity(osg::Vec4(0, 0, 0, 1));
                ss->setAttributeAndModes(lm.get());
            }
            return s;
        });
    add(c, "LightSourceInsideModel",
        [](bool on)
        {
            // Exporters put the scene's lights into the model, below the deformation.
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::LightSource> second = new osg::LightSource;
            second->getLight()->setLightNum(1);
            second->getLight()->setPosition(osg::Vec4(-1.0f, -0.3f, 0.6f, 0.0f));
            second->getLight()->setDiffuse(osg::Vec4(0.3f, 0.3f, 0.6f, 1));
            second->getLight()->setSpecular(osg::Vec4(0.6f, 0.6f, 0.9f, 1));
            s.model->asGroup()->addChild(second.get());
            modelState(s)->setMode(GL_LIGHT1,
                                   on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
            return s;
        });
    add(c, "PointLightInsideModelBelowTransform",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::MatrixTransform> frame = new osg::MatrixTransform(
                osg::Matrixd::rotate(0.5, 0, 0, 1) * osg::Matrixd::translate(0.2, 0.0, 0.1));
            osg::ref_ptr<osg::LightSource> point = new osg::LightSource;
            point->getLight()->setLightNum(2);
            point->getLight()->setPosition(osg::Vec4(0.9f, -1.6f, 1.2f, 1.0f));
            point->getLight()->setDiffuse(osg::Vec4(1.0f, 0.7f, 0.4f, 1));
            point->getLight()->setSpecular(osg::Vec4(1, 1, 1, 1));
            point->getLight()->setQuadraticAttenuation(0.2f);
            point->getLight()->setDirection(osg::Vec3(-0.5f, 1.0f, -0.8f));
            point->getLight()->setSpotCutoff(35.0f);
            point->getLight()->setSpotExponent(4.0f);
            frame->addChild(point.get());
            s.model->asGroup()->addChild(frame.get());
            modelState(s)->setMode(GL_LIGHT2,
                                   on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
            return s;
        });
}

// Positional lights off the model centre, light models.
void addPositionalLightCases(Corpus& c)
{
    add(c, "PointLightInsideOffCentreModel",
        [](bool on)
        {
            // The model far from the origin (the deformation's domain centre is not 0).
            OracleScene s = sphereScene();
            const osg::Vec3d offset(40.0, -25.0, 10.0);
            osg::ref_ptr<osg::Node> geode = s.model->asGroup()->getChild(0);
            osg::ref_ptr<osg::MatrixTransform> away =
                new osg::MatrixTransform(osg::Matrixd::translate(offset));
            away->addChild(geode.get());
            s.model->asGroup()->replaceChild(geode.get(), away.get());
            osg::ref_ptr<osg::LightSource> point = new osg::LightSource;
            point->getLight()->setLightNum(3);
            point->getLight()->setPosition(
                osg::Vec4(osg::Vec3(offset) + osg::Vec3(1.2f, -1.5f, 1.0f), 1.0f));
            point->getLight()->setDiffuse(osg::Vec4(0.9f, 0.8f, 0.3f, 1));
            point->getLight()->setSpecular(osg::Vec4(1, 1, 1, 1));
            point->getLight()->setLinearAttenuation(0.3f);
            s.model->asGroup()->addChild(point.get());
            modelState(s)->setMode(GL_LIGHT3,
                                   on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
            s.view.eye += offset;
            s.view.center += offset;
            return s;
        });
    add(
        c, "ClipNodeInsideModel",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::Node> geode = s.model->asGroup()->getChild(0);
            osg::ref_ptr<osg::ClipNode> clip = new osg::ClipNode;
            if (on)
                clip->addClipPlane(new osg::ClipPlane(0, 0.4, -0.3, 1.0, -0.2));
            clip->addChild(geode.get());
            s.model->asGroup()->replaceChild(geode.get(), clip.get());
            return s;
        },
        false); // the bake keeps the plane where it was; the GPU path takes it with the
                // deformation's local map at the clip node
    add(
        c, "ScaledPartsRobot",
        [](bool on)
        {
            // Animated parts made of one unit sphere under non-uniformly scaled transforms,
            // without GL_NORMALIZE. Off: the same with GL_NORMALIZE, as a nodekit that always
            // normalises would light it.
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::Node> part = s.model->asGroup()->getChild(0);
            s.model->asGroup()->removeChildren(0, 1);
            const osg::Matrixd parts[3] = {
                osg::Matrixd::scale(0.9, 0.5, 0.8) * osg::Matrixd::translate(0, 0, 0.2),
                osg::Matrixd::scale(0.3, 0.3, 0.6) * osg::Matrixd::rotate(0.4, 0, 1, 0) *
                    osg::Matrixd::translate(0.9, 0, 0.3),
                osg::Matrixd::scale(0.25, 0.25, 0.7) * osg::Matrixd::translate(-0.4, 0, -0.8)};
            std::vector<osg::ref_ptr<osg::MatrixTransform>> joints;
            for (const osg::Matrixd& m : parts)
            {
                joints.push_back(new osg::MatrixTransform(m));
                joints.back()->addChild(part.get());
                s.model->asGroup()->addChild(joints.back().get());
            }
            if (!on)
                modelState(s)->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
            // The joints turn every frame (the same frames in every render).
            s.view.beforeFrame = [joints, parts](unsigned int frame)
            {
                for (std::size_t j = 0; j < joints.size(); ++j)
                    joints[j]->setMatrix(parts[j] *
                                         osg::Matrixd::rotate(0.2 * frame * (j + 1), 0, 0, 1));
            };
            return s;
        },
        false); // the bake moves the scales into the vertices
}

// Materials and colours as the global defaults give them.
void addMaterialCases(Corpus& c)
{
    // Unit per-vertex normals, no Material and no colour array: lit with the Material of
    // osg::StateSet::setGlobalDefaults() (AMBIENT_AND_DIFFUSE colour material) and GL's current
    // colour. Off: the same colour (the global Material's diffuse) as a per-vertex array.
    const auto plainSphere = [](bool on)
    {
        OracleScene s = scene(makeLatLongSphere(1.0f, 48, 24, 0.0, osg::PI, false).get(), false);
        if (!on)
        {
            osg::Geometry* g = firstGeometry(s);
            g->setColorArray(new osg::Vec4Array(g->getVertexArray()->getNumElements()),
                             osg::Array::BIND_PER_VERTEX);
            for (osg::Vec4& c : *static_cast<osg::Vec4Array*>(g->getColorArray()))
                c.set(0.8f, 0.8f, 0.8f, 1.0f);
        }
        return s;
    };
    add(c, "PlainSphereNoMaterialNoColors", plainSphere);
    add(c, "GlobalMaterialAmbientNoColorArray",
        [plainSphere](bool on)
        {
            // As above, lit by the ambient light alone: the global Material's ambient shows.
            OracleScene s = plainSphere(on);
            osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
            lm->setAmbientIntensity(osg::Vec4(1, 1, 1, 1));
            s.root->getOrCreateStateSet()->setAttributeAndModes(lm.get());
            s.root->getOrCreateStateSet()->setMode(GL_LIGHT0, osg::StateAttribute::OFF);
            return s;
        });
    add(c, "ColorArrayOverall",
        [](bool on)
        {
            // One colour for the whole drawable (OSG calls glColor): GL's current colour.
            OracleScene s =
                scene(makeLatLongSphere(1.0f, 48, 24, 0.0, osg::PI, false).get(), false);
            osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
            c->push_back(osg::Vec4(0.8f, 0.8f, 0.8f, 1));
            c->resize(on ? 1 : firstGeometry(s)->getVertexArray()->getNumElements(), c->front());
            firstGeometry(s)->setColorArray(c.get(), on ? osg::Array::BIND_OVERALL
                                                        : osg::Array::BIND_PER_VERTEX);
            osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
            lm->setAmbientIntensity(osg::Vec4(0.6f, 0.6f, 0.6f, 1));
            s.root->getOrCreateStateSet()->setAttributeAndModes(lm.get());
            return s;
        });
    add(c, "PartsAlternateOverallAndPerVertexColor",
        [](bool on)
        {
            // A model of parts, a Geode each below its own MatrixTransform as loaders write
            // them. On: every other part has one colour for the whole drawable, so the state of
            // consecutive leaves of one draw differs by that drawable's own StateSet (the
            // nodekit's constant-colour define, pushed and popped between them). Off: every
            // part has its colour per vertex.
            OracleScene s;
            s.root = new osg::Group;
            s.parent = s.root;
            osg::ref_ptr<osg::Group> model = new osg::Group;
            for (int i = 0; i < 6; ++i)
            {
                osg::ref_ptr<osg::Geometry> g =
                    makeLatLongSphere(0.55f, 32, 16, 0.0, osg::PI, false);
                const bool overall = on && i % 2 == 0;
                osg::ref_ptr<osg::Vec4Array> colors = new osg::Vec4Array;
                colors->resize(overall ? 1 : g->getVertexArray()->getNumElements(),
                               osg::Vec4(0.8f, 0.8f, 0.8f, 1.0f));
                g->setColorArray(colors.get(),
                                 overall ? osg::Array::BIND_OVERALL : osg::Array::BIND_PER_VERTEX);
                osg::ref_ptr<osg::Geode> geode = new osg::Geode;
                geode->addDrawable(g.get());
                osg::ref_ptr<osg::MatrixTransform> part = new osg::MatrixTransform(
                    osg::Matrixd::translate((i % 3 - 1) * 1.2, 0.0, (i / 3) * 1.2 - 0.6));
                part->addChild(geode.get());
                model->addChild(part.get());
            }
            osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
            lm->setAmbientIntensity(osg::Vec4(0.6f, 0.6f, 0.6f, 1));
            s.root->getOrCreateStateSet()->setAttributeAndModes(lm.get());
            s.model = model;
            s.root->addChild(model.get());
            return s;
        });
}

} // namespace dropincorpus
