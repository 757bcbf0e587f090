// SPDX-License-Identifier: MIT
// The scene helpers of the drop-in corpus (DropInCorpus.h).
#include "DropInCorpus.h"

#include <support/TestScenes.h>

#include <osg/Geode>
#include <osg/MatrixTransform>

#include <cmath>

namespace dropincorpus
{

using testsupport::makeLatLongSphere;

void add(Corpus& c, const std::string& name, std::function<OracleScene(bool)> build, bool bake)
{
    c.push_back(CorpusCase{name, std::move(build), bake});
}

Corpus corpus()
{
    Corpus c;
    addTexGenCases(c);
    addTexGenNodeCases(c);
    addTextureUnitCases(c);
    addTextureTargetCases(c);
    addNormalCases(c);
    addArrayCases(c);
    addPointAndClipCases(c);
    addLightCases(c);
    addPositionalLightCases(c);
    addMaterialCases(c);
    return c;
}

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

osg::ref_ptr<osg::Material> material(float shininess)
{
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setAmbient(osg::Material::FRONT_AND_BACK, osg::Vec4(0.25f, 0.25f, 0.25f, 1));
    m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.8f, 0.75f, 0.7f, 1));
    m->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.4f, 0.4f, 0.4f, 1));
    m->setShininess(osg::Material::FRONT_AND_BACK, shininess);
    return m;
}

// root -> model (a Group with a Material, as loaders make a model's root) -> geode -> drawables.
OracleScene scene(osg::ref_ptr<osg::Drawable> drawable, bool withMaterial)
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

OracleScene sphereScene(bool colors)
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

OracleScene texGenSphere(osg::Texture* texture, osg::TexGen::Mode mode, bool on)
{
    OracleScene s = sphereScene();
    modelState(s)->setTextureAttributeAndModes(0, texture);
    if (on)
        modelState(s)->setTextureAttributeAndModes(0, texGen(mode).get());
    return s;
}

OracleScene scaledSphere(const osg::Matrixd& matrix)
{
    OracleScene s = sphereScene();
    osg::ref_ptr<osg::MatrixTransform> scale = new osg::MatrixTransform(matrix);
    scale->addChild(s.model->asGroup()->getChild(0));
    s.model->asGroup()->replaceChild(s.model->asGroup()->getChild(0), scale.get());
    return s;
}

} // namespace dropincorpus
