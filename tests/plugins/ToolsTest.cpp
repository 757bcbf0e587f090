// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// OpenSceneGraph's own osgconv converts scenes with the nodes between .osgt, .osgb and .osgx
// with nothing lost, finding the plugin through OSG_LIBRARY_PATH=<build>/lib alone.

#include "PluginTestUtil.h"

#include <osg/MatrixTransform>

#include <cmath>
#include <functional>

using namespace plugintest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::TrilinearTransform;

namespace
{

osg::ref_ptr<osg::Node> makeScene()
{
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 2.0, 1.0, 0.5));
    grid->setResolution(6, 3, 2);
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 3; ++j)
            for (int i = 0; i <= 6; ++i)
                grid->setControlPoint(i, j, k,
                                      osg::Vec3d(i / 3.0, j / 3.0 + 0.1 * std::sin(1.0 * i),
                                                 k * 0.25 + 0.05 * std::cos(2.0 * j)));
    grid->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    t->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 1.0, 1.0, 1.0 / 3.0));
    t->resetToIdentity();
    t->setCorner(5, osg::Vec3d(1.25, 0.1, 0.3));
    t->addChild(makeBoxGeode(osg::Vec3(1.0f, 1.0f, 1.0f / 3.0f), 2).get());
    grid->addChild(t.get());
    return grid;
}

class Osgconv : public ::testing::Test
{
protected:
    void SetUp() override
    {
        usePluginsOfThisBuild();
        ASSERT_TRUE(onPath("osgconv")) << "osgconv (package openscenegraph) is not installed";
        original = makeScene();
        ASSERT_TRUE(osgDB::writeNodeFile(*original, perTest("tools_scene.osgt")));
    }

    void convert(const std::string& from, const std::string& to)
    {
        std::string output;
        const int rc = run(toolEnvironment() + "osgconv " + from + " " + to, output);
        ASSERT_EQ(rc, 0) << output;
        EXPECT_EQ(output.find("Unsupported wrapper class"), std::string::npos) << output;
    }

    osg::ref_ptr<osg::Node> original;
};

} // namespace

TEST_F(Osgconv, OsgtToOsgbToOsgtKeepsEveryProperty)
{
    convert(perTest("tools_scene.osgt"), perTest("tools_scene.osgb"));
    convert(perTest("tools_scene.osgb"), perTest("tools_back.osgt"));
    osg::ref_ptr<osg::Node> viaBinary = osgDB::readRefNodeFile(perTest("tools_scene.osgb"));
    EXPECT_TRUE(sameScene(original.get(), viaBinary.get()));
    osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(perTest("tools_back.osgt"));
    EXPECT_TRUE(sameScene(original.get(), back.get()));
}

TEST_F(Osgconv, OsgtToOsgxToOsgbKeepsEveryProperty)
{
    convert(perTest("tools_scene.osgt"), perTest("tools_scene.osgx"));
    convert(perTest("tools_scene.osgx"), perTest("tools_fromx.osgb"));
    osg::ref_ptr<osg::Node> viaXml = osgDB::readRefNodeFile(perTest("tools_scene.osgx"));
    EXPECT_TRUE(sameScene(original.get(), viaXml.get()));
    osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(perTest("tools_fromx.osgb"));
    EXPECT_TRUE(sameScene(original.get(), back.get()));
}

// osgconv reads through the pseudo-loader too: the converted file holds the fitted grid.
TEST_F(Osgconv, ConvertsADeformPseudoFile)
{
    ASSERT_TRUE(osgDB::writeNodeFile(*makeBoxGeode(osg::Vec3(2.0f, 1.0f, 1.0f)),
                                     perTest("tools_box.osgt")));
    convert("'" + perTest("tools_box.osgt") + ".twist(90).deform'", perTest("tools_twisted.osgb"));
    osg::ref_ptr<osg::Node> direct =
        osgDB::readRefNodeFile(perTest("tools_box.osgt") + ".twist(90).deform");
    osg::ref_ptr<osg::Node> converted = osgDB::readRefNodeFile(perTest("tools_twisted.osgb"));
    ASSERT_TRUE(dynamic_cast<DeformationGrid*>(converted.get()));
    EXPECT_TRUE(sameScene(direct.get(), converted.get()));
}

namespace
{

// The vertices of every Vec3Array geometry below node, each mapped by map, in traversal order;
// counts the transforms met.
struct VertexList : public osg::NodeVisitor
{
    explicit VertexList(std::function<osg::Vec3d(const osg::Vec3d&)> f)
        : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), map(std::move(f))
    {
    }
    void apply(osg::Transform& t) override
    {
        ++transforms;
        traverse(t);
    }
    void apply(osg::Geometry& g) override
    {
        if (const osg::Vec3Array* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray()))
            for (const osg::Vec3& p : *v)
                points.push_back(map(p));
    }
    std::function<osg::Vec3d(const osg::Vec3d&)> map;
    std::vector<osg::Vec3d> points;
    unsigned int transforms = 0;
};

void expectSamePoints(const std::vector<osg::Vec3d>& a, const std::vector<osg::Vec3d>& b)
{
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 8u);
    for (std::size_t n = 0; n < a.size(); ++n)
        EXPECT_LT((a[n] - b[n]).length(), 1e-5) << n; // float vertices
}

} // namespace

// osgconv bakes through the pseudo-loader: "<file>.bake.deform" is the scene as plain geometry,
// each vertex the exact nested evaluation (the nodes' CPU deform(), inner first).
TEST_F(Osgconv, BakesThroughTheBakeKind)
{
    convert("'" + perTest("tools_scene.osgt") + ".bake.deform'", perTest("tools_baked.osgt"));
    osg::ref_ptr<osg::Node> baked = osgDB::readRefNodeFile(perTest("tools_baked.osgt"));
    ASSERT_TRUE(baked);
    EXPECT_EQ(readText(perTest("tools_baked.osgt")).find("osgTrilinear"), std::string::npos);
    DeformationGrid* grid = dynamic_cast<DeformationGrid*>(original.get());
    ASSERT_TRUE(grid);
    TrilinearTransform* t = dynamic_cast<TrilinearTransform*>(grid->getChild(0));
    ASSERT_TRUE(t);
    VertexList expected([&](const osg::Vec3d& p) { return grid->deform(t->deform(p)); });
    VertexList got([](const osg::Vec3d& p) { return p; });
    original->accept(expected);
    baked->accept(got);
    EXPECT_EQ(got.transforms, 0u);
    expectSamePoints(got.points, expected.points);
}

// ... and with -O DeformBake any kind comes out baked.
TEST_F(Osgconv, BakesAKindWithTheDeformBakeOption)
{
    ASSERT_TRUE(osgDB::writeNodeFile(*makeBoxGeode(osg::Vec3(2.0f, 1.0f, 1.0f), 3),
                                     perTest("tools_box.osgt")));
    const std::string pseudo = perTest("tools_box.osgt") + ".twist(90).deform";
    convert("'" + pseudo + "' -O DeformBake", perTest("tools_twist_baked.osgb"));
    osg::ref_ptr<osg::Node> baked = osgDB::readRefNodeFile(perTest("tools_twist_baked.osgb"));
    osg::ref_ptr<DeformationGrid> grid =
        dynamic_cast<DeformationGrid*>(osgDB::readRefNodeFile(pseudo).get());
    ASSERT_TRUE(baked);
    ASSERT_TRUE(grid);
    VertexList expected([&](const osg::Vec3d& p) { return grid->deform(p); });
    VertexList got([](const osg::Vec3d& p) { return p; });
    grid->accept(expected);
    baked->accept(got);
    EXPECT_EQ(got.transforms, 0u);
    expectSamePoints(got.points, expected.points);
}

// The pseudo-loader's usage is on request: osgconv --format deform lists its kinds and options
// (a bad name gets one line that names the mistake, DeformLoaderBadSpec).
TEST(OsgconvFormat, ListsTheKindsAndOptionsOfThePseudoLoader)
{
    ASSERT_TRUE(onPath("osgconv")) << "osgconv (package openscenegraph) is not installed";
    std::string output;
    ASSERT_EQ(run(toolEnvironment() + "osgconv --format deform", output), 0) << output;
    for (const char* entry :
         {"twist(angle[,axis])", "bend(angle[,axis])", "taper(scale[,axis])",
          "cylinder(angle[,radius])", "torus(majorAngle,minorAngle",
          "DeformResolution=", "DeformMode=", "DeformBake", "DeformSmooth", "angles in degrees"})
        EXPECT_NE(output.find(entry), std::string::npos) << entry << " in:\n" << output;
}
