// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The unit convention (issue 22, docs/GUIDE.md "Units"): degrees in the .deform pseudo-loader,
// radians in the math API, math::degreesToRadians() (<osgTrilinear/math/Deformations>) between
// them. The loader's grid for "kind(degrees,axis)" is the API's Grid::sample of the same kind at
// degreesToRadians(degrees) over the node's domain, bit for bit; the conversions against OSG's
// constants; the boxes of <osgTrilinear/Convert>.
#include "PluginTestUtil.h"

#include <osgTrilinear/Convert>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Grid>

using namespace plugintest;
using namespace osgTrilinear;
using math::degreesToRadians;
using math::parseAxis;
using math::radiansToDegrees;

TEST(Units, DegreesInTheLoaderAreRadiansInTheApi)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(osg::Vec3(2.0f, 3.0f, 1.0f), 2);
    ASSERT_TRUE(osgDB::writeNodeFile(*box, perTest("box.osgt")));
    struct Case
    {
        const char* spec;
        math::Function (*api)(const math::Box&);
    };
    const Case cases[] = {
        {"twist(75,y)",
         [](const math::Box& b) { return math::twist(b, math::Axis::Y, degreesToRadians(75.0)); }},
        {"bend(120,z)",
         [](const math::Box& b) { return math::bend(b, math::Axis::Z, degreesToRadians(120.0)); }},
    };
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options("DeformResolution=4,6,2");
    for (const Case& c : cases)
    {
        osg::ref_ptr<DeformationGrid> loaded = dynamic_cast<DeformationGrid*>(
            osgDB::readRefNodeFile(perTest("box.osgt") + "." + c.spec + ".deform", options.get())
                .get());
        ASSERT_TRUE(loaded) << c.spec;
        const math::Box domain = convert::toMath(loaded->getDomain());
        math::Grid api;
        ASSERT_TRUE(math::Grid::sample(math::IVec3(4, 6, 2), domain, c.api(domain), api));
        EXPECT_EQ(loaded->getGrid().points(), api.points()) << c.spec;
    }
}

TEST(Units, ConversionsAndBoxes)
{
    EXPECT_DOUBLE_EQ(degreesToRadians(180.0), osg::PI);
    EXPECT_DOUBLE_EQ(degreesToRadians(-90.0), -osg::PI_2);
    EXPECT_DOUBLE_EQ(radiansToDegrees(osg::PI_4), 45.0);
    EXPECT_DOUBLE_EQ(radiansToDegrees(degreesToRadians(37.5)), 37.5);
    math::Axis axis = math::Axis::X;
    EXPECT_TRUE(parseAxis("Z", axis));
    EXPECT_EQ(axis, math::Axis::Z);
    EXPECT_TRUE(parseAxis("y", axis));
    EXPECT_EQ(axis, math::Axis::Y);
    EXPECT_FALSE(parseAxis("w", axis));
    EXPECT_FALSE(parseAxis("", axis));

    const osg::BoundingBoxd b(-1.5, 0.25, 1e-9, 2.0, 7.125, 3e8);
    const math::Box m = convert::toMath(b);
    EXPECT_EQ(m.min, math::Vec3(-1.5, 0.25, 1e-9));
    EXPECT_EQ(m.max, math::Vec3(2.0, 7.125, 3e8));
    const osg::BoundingBoxd back = convert::toOsg(m);
    EXPECT_EQ(back._min, b._min);
    EXPECT_EQ(back._max, b._max);
}
