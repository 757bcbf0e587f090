// Drop-in fidelity (issue 10): a corpus of scenes built the way OpenSceneGraph's plugins and
// exporters build them, one fixed-function feature each, checked with the identity oracle
// (support/DropInOracle.h): the scene drawn by plain OSG against the same scene with its model
// below a barely non-linear DeformationGrid (the GPU path with the default program). Thresholds
// of the issue: silhouette mismatch <= 1%, mean colour difference <= 2%.
//
// Each case is checked to be able to fail: the scene with the feature off, drawn by plain OSG,
// must be outside the thresholds against the scene with it on (a nodekit that ignored the
// feature would draw about the former). The same case then gets its StateSets only after the
// first frames were drawn without them, and must still match (the state below a deformation is
// followed without DeformationNode::dirtySubgraphState()). Cases marked for the bake are also
// rendered under a real deformation (a bend and a twist) and compared with
// osgTrilinear::bakeDeformations drawn by plain OSG, where the deformation itself must be visible
// (the undeformed scene outside the thresholds against the bake).
//
// Measured numbers are printed ("[ oracle ]") and recorded as test properties.
#include <support/DropInOracle.h>
#include <support/ImageCompare.h>
#include <support/TestScenes.h>

#include <osg/ClipNode>
#include <osg/ClipPlane>
#include <osg/Fog>
#include <osg/Geode>
#include <osg/LightModel>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/NodeVisitor>
#include <osg/Point>
#include <osg/PointSprite>
#include <osg/TexEnv>
#include <osg/TexEnvCombine>
#include <osg/TexGen>
#include <osg/TexGenNode>
#include <osg/TexMat>
#include <osg/Texture1D>
#include <osg/Texture3D>
#include <osg/TextureCubeMap>
#include <osg/TextureRectangle>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

using namespace testsupport;

namespace
{

// ---- Textures as image loaders produce them -------------------------------------------------

osg::ref_ptr<osg::Image> gradientImage(int s, int t, int r, const osg::Vec3& tint)
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(s, t, r, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int k = 0; k < r; ++k)
        for (int j = 0; j < t; ++j)
            for (int i = 0; i < s; ++i)
            {
                unsigned char* p = image->data(i, j, k);
                const bool band = ((i / 4) + (j / 4) + (k / 4)) % 2 != 0;
                p[0] = (unsigned char)(255 * tint.x() * (band ? 1.0f : 0.35f));
                p[1] = (unsigned char)(255 * tint.y() * float(j + 1) / t);
                p[2] = (unsigned char)(255 * tint.z() * float(i + 1) / s);
                p[3] = 255;
            }
    return image;
}

osg::ref_ptr<osg::TextureCubeMap> cubeMap()
{
    osg::ref_ptr<osg::TextureCubeMap> cube = new osg::TextureCubeMap;
    const osg::Vec3 tints[6] = {{1, 0.2f, 0.2f}, {0.2f, 1, 0.2f}, {0.2f, 0.2f, 1},
                                {1, 1, 0.2f},    {0.2f, 1, 1},    {1, 0.2f, 1}};
    for (unsigned int f = 0; f < 6; ++f)
        cube->setImage(f, gradientImage(16, 16, 1, tints[f]).get());
    cube->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    cube->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    cube->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    cube->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    cube->setWrap(osg::Texture::WRAP_R, osg::Texture::CLAMP_TO_EDGE);
    return cube;
}

template <class T> osg::ref_ptr<T> filtered(T* texture)
{
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::REPEAT);
    texture->setWrap(osg::Texture::WRAP_R, osg::Texture::REPEAT);
    return texture;
}

// A normal map of bumps (RGB = 0.5 + 0.5 n), as a DOT3 exporter writes it.
osg::ref_ptr<osg::Texture2D> normalMap()
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(32, 32, 1, GL_RGB, GL_UNSIGNED_BYTE);
    for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i)
        {
            osg::Vec3 n(std::sin(i * 0.8f), std::cos(j * 0.8f), 1.2f);
            n.normalize();
            unsigned char* p = image->data(i, j);
            for (int c = 0; c < 3; ++c)
                p[c] = (unsigned char)(255 * (0.5f + 0.5f * n[c]));
        }
    return filtered(new osg::Texture2D(image.get()));
}

// ---- Scenes -----------------------------------------------------------------------------------

osg::ref_ptr<osg::Material> material(float shininess = 20.0f)
{
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(0.25f, 0.25f, 0.25f, 1));
    m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.8f, 0.75f, 0.7f, 1));
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1));
    m->setShininess(osg::Material::FRONT_AND_BACK, shininess);
    return m;
}

// root -> model (a Group with a Material, as loaders make a model's root) -> geode -> drawables.
OracleScene scene(osg::ref_ptr<osg::Drawable> drawable, bool withMaterial = true)
{
    OracleScene s;
    s.root = new osg::Group;
    s.parent = s.root;
    osg::ref_ptr<osg::Group> model = new osg::Group;
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(drawable.get());
    model->addChild(geode.get());
    if (withMaterial)
        model->getOrCreateStateSet()->setAttributeAndModes(material().get());
    s.model = model;
    s.root->addChild(model.get());
    return s;
}

OracleScene sphereScene(bool colors = false)
{
    return scene(makeLatLongSphere(1.0f, 48, 24, 0.0, osg::PI, colors).get());
}

osg::StateSet* modelState(OracleScene& s)
{
    return s.model->getOrCreateStateSet();
}

osg::Geometry* firstGeometry(OracleScene& s)
{
    return s.model->asGroup()->getChild(0)->asGeode()->getDrawable(0)->asGeometry();
}

// Texture coordinates on another unit, different from unit 0's.
void copyTexCoords(osg::Geometry& g, unsigned int unit, float scale, float offset)
{
    const osg::Vec2Array* t0 = static_cast<const osg::Vec2Array*>(g.getTexCoordArray(0));
    osg::ref_ptr<osg::Vec2Array> t = new osg::Vec2Array;
    for (const osg::Vec2& c : *t0)
        t->push_back(osg::Vec2(c.y() * scale + offset, c.x() * scale * 2.0f));
    g.setTexCoordArray(unit, t.get(), osg::Array::BIND_PER_VERTEX);
}

osg::ref_ptr<osg::TexGen> texGen(osg::TexGen::Mode mode)
{
    osg::ref_ptr<osg::TexGen> t = new osg::TexGen;
    t->setMode(mode);
    if (mode == osg::TexGen::OBJECT_LINEAR || mode == osg::TexGen::EYE_LINEAR)
    {
        t->setPlane(osg::TexGen::S, osg::Plane(1.3, 0.4, 0.0, 0.2));
        t->setPlane(osg::TexGen::T, osg::Plane(0.0, 0.5, 1.4, 0.1));
        t->setPlane(osg::TexGen::R, osg::Plane(0.3, 1.1, 0.2, 0.0));
    }
    return t;
}

struct CorpusCase
{
    std::string name;
    std::function<OracleScene(bool feature)> build;
    bool bake = true; ///< also compared with the CPU bake under a real deformation
};

void PrintTo(const CorpusCase& c, std::ostream* os)
{
    *os << c.name;
}

std::vector<CorpusCase> corpus()
{
    std::vector<CorpusCase> c;
    const auto add = [&c](const std::string& name, std::function<OracleScene(bool)> build,
                          bool bake = true) {
        c.push_back(CorpusCase{name, std::move(build), bake});
    };

    // TexGen, each of the five modes (osgDB's .osg environment maps, osgFX, ive files).
    add("TexGenSphereMap",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(0,
                                                           texGen(osg::TexGen::SPHERE_MAP).get());
            return s;
        });
    add("TexGenReflectionMapCube",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, cubeMap().get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(
                    0, texGen(osg::TexGen::REFLECTION_MAP).get());
            return s;
        });
    add("TexGenNormalMapCube",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, cubeMap().get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(0,
                                                           texGen(osg::TexGen::NORMAL_MAP).get());
            return s;
        });
    add(
        "TexGenObjectLinear",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(
                    0, texGen(osg::TexGen::OBJECT_LINEAR).get());
            return s;
        },
        false); // the bake generates from the deformed vertices, the GPU from the undeformed
    add(
        "TexGenEyeLinear",
        [](bool on)
        {
            OracleScene s = sphereScene();
            modelState(s)->setTextureAttributeAndModes(0, makeCheckerTexture().get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(0,
                                                           texGen(osg::TexGen::EYE_LINEAR).get());
            return s;
        },
        false);
    add("TexGenNodeEyeLinearAbove",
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
    // TexGenNodes of the other modes: positional state, their mode reaches the default program
    // from the render stage (above the deformation: culled before it; below it: inside).
    add("TexGenNodeSphereMapAbove",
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
        "TexGenNodeObjectLinearBelow",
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
        "TexGenOnlySAndT",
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

    // Texture units other than 0: coordinates, matrices, TexGen, combiners.
    add("TextureUnit1OwnCoordinates",
        [](bool on)
        {
            OracleScene s = sphereScene();
            copyTexCoords(*firstGeometry(s), 1, 3.0f, 0.1f);
            if (on)
                modelState(s)->setTextureAttributeAndModes(1, makeCheckerTexture().get());
            return s;
        });
    add("TextureMatrixUnit2",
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
    add("TwoUnitsTexGenOnUnit3",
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
    add("Dot3BumpOnUnit1",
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
    add(
        "Texture1DContours",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::Texture1D> t = filtered(
                new osg::Texture1D(gradientImage(16, 1, 1, osg::Vec3(1.0f, 0.9f, 0.3f)).get()));
            modelState(s)->setTextureAttributeAndModes(0, t.get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(
                    0, texGen(osg::TexGen::OBJECT_LINEAR).get());
            return s;
        },
        false);
    add(
        "Texture3DObjectLinear",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::Texture3D> t =
                filtered(new osg::Texture3D(gradientImage(8, 8, 8, osg::Vec3(1, 1, 1)).get()));
            modelState(s)->setTextureAttributeAndModes(0, t.get());
            if (on)
                modelState(s)->setTextureAttributeAndModes(
                    0, texGen(osg::TexGen::OBJECT_LINEAR).get());
            return s;
        },
        false);
    add("TextureRectangle",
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

    // Normals as the fixed pipeline has them.
    add(
        "ScaledWithoutNormalize",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::MatrixTransform> scale =
                new osg::MatrixTransform(osg::Matrixd::scale(1.4, 1.4, 1.4));
            scale->addChild(s.model->asGroup()->getChild(0));
            s.model->asGroup()->replaceChild(s.model->asGroup()->getChild(0), scale.get());
            modelState(s)->setMode(GL_NORMALIZE,
                                   on ? osg::StateAttribute::OFF : osg::StateAttribute::ON);
            return s;
        },
        false); // the bake moves the scale into the vertices
    add(
        "RescaleNormal",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::MatrixTransform> scale =
                new osg::MatrixTransform(osg::Matrixd::scale(0.6, 0.6, 0.6));
            scale->addChild(s.model->asGroup()->getChild(0));
            s.model->asGroup()->replaceChild(s.model->asGroup()->getChild(0), scale.get());
            modelState(s)->setMode(GL_RESCALE_NORMAL,
                                   on ? osg::StateAttribute::ON : osg::StateAttribute::OFF);
            return s;
        },
        false);
    add(
        "NonUnitNormals",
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
    add("NonUnitNormalsNormalized",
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
        "NonUniformScaleNormalized",
        [](bool on)
        {
            OracleScene s = sphereScene();
            osg::ref_ptr<osg::MatrixTransform> scale = new osg::MatrixTransform(
                on ? osg::Matrixd::scale(1.6, 0.5, 0.9) : osg::Matrixd::scale(0.5, 1.6, 0.9));
            scale->addChild(s.model->asGroup()->getChild(0));
            s.model->asGroup()->replaceChild(s.model->asGroup()->getChild(0), scale.get());
            modelState(s)->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
            return s;
        },
        false);

    // Secondary colour and fog coordinate arrays.
    add("SecondaryColorArrayUnlit",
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
    add("FogCoordinateArray",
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
    add("PointSizeAttenuation",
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
    add("PointSprite",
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
    add("ClipPlaneAbove",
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

    // The lighting differences of the report.
    add("ExporterRootLights",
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
    add("LightSourceInsideModel",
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
    add("PointLightInsideModelBelowTransform",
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
    add("PointLightInsideOffCentreModel",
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
        "ClipNodeInsideModel",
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
        "ScaledPartsRobot",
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
    add("PlainSphereNoMaterialNoColors", plainSphere);
    add("GlobalMaterialAmbientNoColorArray",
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
    add("ColorArrayOverall",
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
    return c;
}

class DropInCorpusGLTest : public ::testing::TestWithParam<CorpusCase>
{
};

const OracleThresholds Thresholds;

void report(const char* what, const std::string& name, const OracleOutcome& o)
{
    std::printf("[ oracle ] %-8s %-30s silhouette %.4f  mean colour %.4f  (covered %u/%u)\n", what,
                name.c_str(), o.difference.silhouette, o.difference.meanColour,
                o.difference.coveredExpected, o.difference.coveredActual);
    ::testing::Test::RecordProperty(std::string(what) + "Silhouette",
                                    std::to_string(o.difference.silhouette));
    ::testing::Test::RecordProperty(std::string(what) + "MeanColour",
                                    std::to_string(o.difference.meanColour));
}

std::function<OracleScene()> with(const CorpusCase& c, bool feature)
{
    return [c, feature]() { return c.build(feature); };
}

// Takes every StateSet off the model's nodes and drawables; returns what puts them back.
std::function<void()> detachStateSets(osg::Node& model)
{
    struct Collect : osg::NodeVisitor
    {
        Collect() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
        std::vector<std::pair<osg::ref_ptr<osg::Node>, osg::ref_ptr<osg::StateSet>>> sets;
        void apply(osg::Node& node) override
        {
            if (node.getStateSet())
                sets.emplace_back(&node, node.getStateSet());
            traverse(node);
        }
    } collect;
    model.accept(collect);
    for (auto& p : collect.sets)
        p.first->setStateSet(nullptr);
    return [sets = collect.sets]()
    {
        for (const auto& p : sets)
            p.first->setStateSet(p.second.get());
    };
}

// The scene's state arrives after the first frames were drawn without it (a loader finishing,
// an application switching a feature on): picked up without DeformationNode::dirtySubgraphState().
void checkStateSetsAttachedLater(const CorpusCase& c)
{
    const OracleOutcome o = runIdentityOracle(
        [&c]()
        {
            OracleScene s = c.build(true);
            s.view.frames = 5;
            return s;
        },
        [](OracleScene& s)
        {
            const std::function<void()> attach = detachStateSets(*s.model);
            const std::function<void(unsigned int)> animate = s.view.beforeFrame;
            s.view.beforeFrame = [attach, animate](unsigned int i)
            {
                if (animate)
                    animate(i);
                if (i == 3)
                    attach();
            };
        });
    report("later", c.name, o);
    EXPECT_TRUE(o.difference.within(Thresholds))
        << "silhouette " << o.difference.silhouette << ", mean colour " << o.difference.meanColour;
    if (!o.difference.within(Thresholds))
        writeOracleImages(o, "later");
}

TEST_P(DropInCorpusGLTest, IdentityOracle)
{
    const CorpusCase& c = GetParam();
    const OracleOutcome canFail = runPlainPair(with(c, true), with(c, false));
    report("feature", c.name, canFail);
    ASSERT_TRUE(canFail.difference.comparable);
    EXPECT_GT(canFail.difference.coveredExpected, 128u * 128u / 20)
        << "the content covers too little of the image";
    EXPECT_FALSE(canFail.difference.within(Thresholds))
        << "switching the feature off stays within the thresholds: the case could not fail";

    const OracleOutcome o = runIdentityOracle(with(c, true));
    report("identity", c.name, o);
    EXPECT_TRUE(o.gpuPathTaken) << "the GPU path was not taken";
    EXPECT_TRUE(o.difference.within(Thresholds))
        << "silhouette " << o.difference.silhouette << ", mean colour " << o.difference.meanColour;
    if (!o.difference.within(Thresholds))
        writeOracleImages(o, "identity");

    checkStateSetsAttachedLater(c);
}

class DropInCorpusBakeGLTest : public ::testing::TestWithParam<CorpusCase>
{
};

TEST_P(DropInCorpusBakeGLTest, RealDeformationMatchesBake)
{
    const CorpusCase& c = GetParam();
    const OracleOutcome o = runBakeOracle(with(c, true));
    report("bake", c.name, o);
    EXPECT_TRUE(o.gpuPathTaken) << "the GPU path was not taken";
    EXPECT_TRUE(o.difference.within(Thresholds))
        << "silhouette " << o.difference.silhouette << ", mean colour " << o.difference.meanColour;
    if (!o.difference.within(Thresholds))
        writeOracleImages(o, "bake");

    // The deformation must show, or matching the bake proves nothing.
    OracleOutcome visible;
    {
        OracleScene plain = c.build(true);
        visible.expected = o.expected;
        visible.actual = renderOracleView(plain.root.get(), plain.view);
        visible.difference = compareOracleRenders(visible.expected, visible.actual);
    }
    report("deformed", c.name, visible);
    EXPECT_FALSE(visible.difference.within(Thresholds))
        << "the real deformation hardly changes the picture";
}

std::string caseName(const ::testing::TestParamInfo<CorpusCase>& info)
{
    return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, DropInCorpusGLTest, ::testing::ValuesIn(corpus()), caseName);

// The cases whose feature the bake reproduces (the others say why not).
std::vector<CorpusCase> bakeCorpus()
{
    std::vector<CorpusCase> c;
    for (const CorpusCase& k : corpus())
        if (k.bake)
            c.push_back(k);
    return c;
}

INSTANTIATE_TEST_SUITE_P(Corpus, DropInCorpusBakeGLTest, ::testing::ValuesIn(bakeCorpus()),
                         caseName);

} // namespace
