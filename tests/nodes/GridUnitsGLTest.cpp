// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The grid texture units are the application's to move (issue 15): content that textures unit 7
// (the grid's default unit) draws as plain OSG draws it, on the GPU path, once the grids use
// other units. The oracle is plain OSG's picture of the same scene (tests/support/DropInOracle).

#include <osgTrilinear/Shaders>

#include "support/DropInOracle.h"
#include "support/TestScenes.h"

#include <osg/Geode>
#include <osg/Material>
#include <osg/Notify>

#include <gtest/gtest.h>

using namespace testsupport;

namespace
{

// Collects the warnings of a scope.
class Warnings : public osg::NotifyHandler
{
public:
    Warnings() : _previous(osg::getNotifyHandler()) { osg::setNotifyHandler(this); }
    ~Warnings() override = default;
    void stop() { osg::setNotifyHandler(_previous.get()); }
    void notify(osg::NotifySeverity severity, const char* message) override
    {
        if (severity <= osg::WARN)
            text += message;
    }
    std::string text;

private:
    osg::ref_ptr<osg::NotifyHandler> _previous;
};

// A lit sphere whose checker texture and texture coordinates are on unit 7 only.
OracleScene unitSevenScene()
{
    OracleScene s;
    s.root = new osg::Group;
    s.parent = s.root;
    osg::ref_ptr<osg::Geometry> sphere = makeLatLongSphere(1.0f, 48, 24, 0.0, osg::PI, false);
    sphere->setTexCoordArray(7, sphere->getTexCoordArray(0), osg::Array::BIND_PER_VERTEX);
    sphere->setTexCoordArray(0, nullptr);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(sphere.get());
    osg::StateSet* ss = geode->getOrCreateStateSet();
    ss->setTextureAttributeAndModes(7, makeCheckerTexture().get());
    osg::ref_ptr<osg::Material> m = new osg::Material;
    m->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.9f, 0.9f, 0.9f, 1.0f));
    ss->setAttributeAndModes(m.get());
    s.model = geode;
    s.root->addChild(geode.get());
    return s;
}

} // namespace

TEST(GridUnitsGLTest, ContentOnUnitSevenDrawsLikePlainOsgOnceTheGridsMove)
{
    EXPECT_EQ(osgTrilinear::getGridTextureUnit(), 7u);
    EXPECT_EQ(osgTrilinear::getInnerGridTextureUnit(), 15u);
    // Bad pairs are refused and change nothing.
    EXPECT_FALSE(osgTrilinear::setGridTextureUnits(16, 3));
    EXPECT_FALSE(osgTrilinear::setGridTextureUnits(4, 4));
    EXPECT_EQ(osgTrilinear::getGridTextureUnit(), 7u);

    // With the default units the content's unit 7 clashes with the grid: the CPU path, warned.
    osg::ref_ptr<Warnings> clash = new Warnings;
    runIdentityOracle(unitSevenScene);
    clash->stop();
    EXPECT_NE(clash->text.find("deformed on the CPU"), std::string::npos);

    ASSERT_TRUE(osgTrilinear::setGridTextureUnits(12, 13));
    osg::ref_ptr<Warnings> moves = new Warnings;
    const OracleOutcome moved = runIdentityOracle(unitSevenScene);
    moves->stop();
    osgTrilinear::setGridTextureUnits(7, 15); // process-wide: put back for the next test
    EXPECT_EQ(moves->text.find("deformed on the CPU"), std::string::npos) << moves->text;
    ASSERT_TRUE(moved.difference.comparable);
    EXPECT_TRUE(moved.gpuPathTaken);
    EXPECT_LT(moved.difference.silhouette, 0.01);
    EXPECT_LT(moved.difference.meanColour, 0.02) << "unit 7 content with the grids on 12, 13";
    if (HasFailure())
        writeOracleImages(moved, "grid_units_moved");

    // The scene does show its texture: without it the picture differs.
    const OracleOutcome plainPair = runPlainPair(
        unitSevenScene,
        []
        {
            OracleScene s = unitSevenScene();
            s.model->getOrCreateStateSet()->removeTextureAttribute(7, osg::StateAttribute::TEXTURE);
            return s;
        });
    ASSERT_TRUE(plainPair.difference.comparable);
    EXPECT_GT(plainPair.difference.meanColour, 0.02);
}
