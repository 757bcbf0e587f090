// SPDX-License-Identifier: MIT
// Deformed content below osgShadow::ShadowedScene (issue 10, point 6): with ShadowMap and with
// ViewDependentShadowMap, a deformed model casts the shadow of its deformed shape (onto an
// undeformed floor) and receives shadows, as the CPU bake of the same deformation drawn by plain
// OSG under the same ShadowedScene (support/DropInOracle.h: runBakeOracle).
#include <support/DropInOracle.h>
#include <support/TestScenes.h>

#include <osgTrilinear/Bake>

#include <osg/Geode>
#include <osg/LightSource>
#include <osg/Material>
#include <osgShadow/ShadowMap>
#include <osgShadow/ShadowedScene>
#include <osgShadow/ViewDependentShadowMap>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

using namespace testsupport;

namespace
{

const unsigned int ReceivesShadow = 0x1;
const unsigned int CastsShadow = 0x2;

// An elongated ellipsoid over a floor, lit by a positional light from above and the side.
enum class Technique
{
    None, ///< a ShadowedScene without a technique: no shadows
    ShadowMap,
    ViewDependent
};

OracleScene shadowScene(Technique technique)
{
    OracleScene s;
    s.root = new osg::Group;
    osg::ref_ptr<osg::LightSource> light = new osg::LightSource;
    light->getLight()->setLightNum(0);
    light->getLight()->setPosition(osg::Vec4(4.0f, -1.0f, 3.5f, 1.0f));
    light->getLight()->setAmbient(osg::Vec4(0.2f, 0.2f, 0.2f, 1.0f));
    light->getLight()->setDiffuse(osg::Vec4(0.9f, 0.9f, 0.9f, 1.0f));
    s.root->addChild(light.get());
    light->setStateSetModes(*s.root->getOrCreateStateSet(), osg::StateAttribute::ON);

    osg::ref_ptr<osgShadow::ShadowedScene> shadowed = new osgShadow::ShadowedScene;
    shadowed->setReceivesShadowTraversalMask(ReceivesShadow);
    shadowed->setCastsShadowTraversalMask(CastsShadow);
    // Small shadow textures: the test's cost is mostly theirs.
    shadowed->getShadowSettings()->setTextureSize(osg::Vec2s(512, 512));
    if (technique == Technique::ViewDependent)
        shadowed->setShadowTechnique(new osgShadow::ViewDependentShadowMap);
    else if (technique == Technique::ShadowMap)
    {
        osg::ref_ptr<osgShadow::ShadowMap> map = new osgShadow::ShadowMap;
        map->setTextureSize(osg::Vec2s(512, 512));
        shadowed->setShadowTechnique(map.get());
    }
    s.root->addChild(shadowed.get());
    s.parent = shadowed;

    osg::ref_ptr<osg::Geode> floor = new osg::Geode;
    floor->addDrawable(makeFloor(3.0f, -1.6f, 24).get());
    floor->setNodeMask(ReceivesShadow);
    shadowed->addChild(floor.get());

    osg::ref_ptr<osg::Geometry> body = makeLatLongSphere(1.0f, 32, 24, 0.0, osg::PI, false);
    for (osg::Vec3& v : *static_cast<osg::Vec3Array*>(body->getVertexArray()))
        v = osg::Vec3(v.x() * 0.3f, v.y() * 0.3f, v.z() * 1.4f);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(body.get());
    osg::ref_ptr<osg::Group> model = new osg::Group;
    model->addChild(geode.get());
    model->setNodeMask(ReceivesShadow | CastsShadow);
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.9f, 0.7f, 0.3f, 1.0f));
    model->getOrCreateStateSet()->setAttributeAndModes(m.get());
    s.model = model;
    shadowed->addChild(model.get());
    s.view.headlight = false;
    s.view.eye = osg::Vec3d(0.5, -4.5, 6.0);
    s.view.center = osg::Vec3d(-0.8, 0.0, -1.2);
    return s;
}

void report(const char* what, const std::string& name, const OracleOutcome& o)
{
    std::printf("[ oracle ] %-8s %-24s silhouette %.4f  mean colour %.4f  (covered %u/%u)\n", what,
                name.c_str(), o.difference.silhouette, o.difference.meanColour,
                o.difference.coveredExpected, o.difference.coveredActual);
}

OracleOutcome plainPair(OracleRender expected, OracleRender actual)
{
    OracleOutcome o;
    o.expected = expected;
    o.actual = actual;
    o.difference = compareOracleRenders(o.expected, o.actual);
    return o;
}

// The bake of the scene (the oracle's expected picture), by plain OSG.
OracleRender renderBake(Technique technique)
{
    OracleScene s = shadowScene(technique);
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = makeRealDeformation(modelBox(s));
    insertDeformation(s, grid.get());
    s.parent->replaceChild(grid.get(), osgTrilinear::bakeDeformations(*grid).get());
    return renderOracleView(s.root.get(), s.view);
}

// The bar laid down and lifted by a rigid motion carried by a barely non-linear grid, against
// plain OSG with a MatrixTransform of the same motion: a shadow pass that drew the bar where it
// stands undeformed (or at the inner model-view matrix) casts a very different shadow.
osg::Matrixd layDown()
{
    return osg::Matrixd::rotate(osg::DegreesToRadians(70.0), osg::X_AXIS) *
           osg::Matrixd::rotate(osg::DegreesToRadians(-30.0), osg::Z_AXIS) *
           osg::Matrixd::translate(0.0, 0.0, 0.2);
}

TEST(ShadowGLTest, DeformedShapeCastsItsShadow)
{
    for (const Technique t : {Technique::ShadowMap, Technique::ViewDependent})
    {
        const std::string name =
            t == Technique::ViewDependent ? "ViewDependentShadowMap" : "ShadowMap";
        const OracleSceneBuilder build = [t]() { return shadowScene(t); };
        // The shadows show, or matching proves little.
        const OracleOutcome noShadow = plainPair(renderBake(t), renderBake(Technique::None));
        report("noshadow", name, noShadow);
        EXPECT_FALSE(noShadow.difference.within()) << "the shadows hardly show";

        const OracleOutcome moved = runMotionOracle(build, layDown());
        report("motion", name, moved);
        EXPECT_TRUE(moved.gpuPathTaken);
        EXPECT_TRUE(moved.difference.within())
            << name << ": silhouette " << moved.difference.silhouette << ", mean colour "
            << moved.difference.meanColour;
        if (!moved.difference.within())
            writeOracleImages(moved, name + "_motion");

        const OracleOutcome o = runBakeOracle(build);
        report("bake", name, o);
        EXPECT_TRUE(o.gpuPathTaken);
        EXPECT_TRUE(o.difference.within()) << name << ": silhouette " << o.difference.silhouette
                                           << ", mean colour " << o.difference.meanColour;
        if (!o.difference.within())
            writeOracleImages(o, name + "_bake");
    }
}

} // namespace
