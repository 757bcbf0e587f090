// SPDX-License-Identifier: MIT
// The case table of the drop-in fidelity corpus (DropInCorpusGLTest.cpp is its harness): each
// case builds a scene the way OpenSceneGraph's plugins and exporters build it, with one
// fixed-function feature on or off. The table is in DropInCorpusTextureCases.cpp and
// DropInCorpusStateCases.cpp, the scene helpers in DropInCorpusScenes.cpp.
#pragma once

#include <support/DropInOracle.h>

#include <osg/Geometry>
#include <osg/Material>
#include <osg/TexGen>
#include <osg/Texture2D>
#include <osg/TextureCubeMap>

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace dropincorpus
{

using testsupport::OracleScene;

struct CorpusCase
{
    std::string name;
    std::function<OracleScene(bool feature)> build;
    bool bake = true; ///< also compared with the CPU bake under a real deformation
};

inline void PrintTo(const CorpusCase& c, std::ostream* os)
{
    *os << c.name;
}

using Corpus = std::vector<CorpusCase>;

/** Every case, in the table's order. */
Corpus corpus();

/** Appends a case. */
void add(Corpus& c, const std::string& name, std::function<OracleScene(bool)> build,
         bool bake = true);

// The case groups of the table.
void addTexGenCases(Corpus& c);
void addTexGenNodeCases(Corpus& c);
void addTextureUnitCases(Corpus& c);
void addTextureTargetCases(Corpus& c);
void addNormalCases(Corpus& c);
void addArrayCases(Corpus& c);
void addPointAndClipCases(Corpus& c);
void addLightCases(Corpus& c);
void addPositionalLightCases(Corpus& c);
void addMaterialCases(Corpus& c);

// ---- Textures as image loaders produce them

osg::ref_ptr<osg::Image> gradientImage(int s, int t, int r, const osg::Vec3& tint);
osg::ref_ptr<osg::TextureCubeMap> cubeMap();

template <class T> osg::ref_ptr<T> filtered(T* texture)
{
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::REPEAT);
    texture->setWrap(osg::Texture::WRAP_R, osg::Texture::REPEAT);
    return texture;
}

/** A normal map of bumps (RGB = 0.5 + 0.5 n), as a DOT3 exporter writes it. */
osg::ref_ptr<osg::Texture2D> normalMap();

// ---- Scenes

osg::ref_ptr<osg::Material> material(float shininess = 20.0f);
/** root -> model (a Group with a Material, as loaders make a model's root) -> geode ->
 *  drawable. */
OracleScene scene(osg::ref_ptr<osg::Drawable> drawable, bool withMaterial = true);
OracleScene sphereScene(bool colors = false);
osg::StateSet* modelState(OracleScene& s);
osg::Geometry* firstGeometry(OracleScene& s);
/** Texture coordinates on another unit, different from unit 0's. */
void copyTexCoords(osg::Geometry& g, unsigned int unit, float scale, float offset);
osg::ref_ptr<osg::TexGen> texGen(osg::TexGen::Mode mode);
/** The sphere with texture on unit 0 and, when on, a TexGen of that mode on the unit. */
OracleScene texGenSphere(osg::Texture* texture, osg::TexGen::Mode mode, bool on);
/** The sphere with its geode below a MatrixTransform of matrix inside the model. */
OracleScene scaledSphere(const osg::Matrixd& matrix);

} // namespace dropincorpus
