// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Every property of every node class, written and read back in .osgt, .osgb and .osgx and
// compared value by value (a missing wrapper still "writes" an empty node: only the read-back
// proves anything). The files written here are also the fuzzer's seed corpus.

#include "PluginTestUtil.h"

#include <osgTrilinear/Version>

#include <osg/MatrixTransform>
#include <osgDB/FileUtils>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>

using namespace plugintest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::DeformationNode;
using osgTrilinear::TrilinearTransform;

namespace
{

// Values that need all 17 digits to survive a text round trip.
const osg::Vec3d Odd(0.1234567890123456789, -1.0 / 3.0, 1e-17 + 2.0 / 7.0);

// Non-default composition settings, the tolerance one that needs all 17 digits, and the
// evaluation mode.
void setCompositionSettings(DeformationNode& node)
{
    node.setCompositionTolerance(1.0 / 3.0 * 1e-2);
    node.setMaxCompositionResolution(12);
    node.setEvaluationMode(DeformationNode::HARDWARE);
}

osg::ref_ptr<osg::Node> transformWith(const std::string& property)
{
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    if (property == "Domain")
        t->setDomain(osg::BoundingBoxd(-1.5, -2.25, 0.125, 3.0, 1.0 / 3.0, 7.0));
    else if (property == "Corners")
        for (unsigned int i = 0; i < 8; ++i)
            t->setCorner(i, t->getCorner(i) + Odd * double(i + 1));
    else if (property == "EvaluationMode")
        t->setEvaluationMode(DeformationNode::HARDWARE);
    else if (property == "NormalMethod")
        t->setNormalMethod(DeformationNode::TANGENT_SPACE);
    else if (property == "CompositionSettings")
        setCompositionSettings(*t);
    else if (property == "Strength")
    {
        t->setCorner(5, t->getCorner(5) + Odd);
        t->setStrength(1.0 / 3.0);
    }
    else if (property == "All")
    {
        t->setDomain(osg::BoundingBoxd(-1.0, -1.0, -1.0, 2.0, 3.0, 4.0));
        t->resetToIdentity();
        t->setCorner(7, osg::Vec3d(4.5, 5.25, 6.125) + Odd);
        t->setEvaluationMode(DeformationNode::HARDWARE);
        t->setName("cuboid");
        t->addChild(makeBoxGeode(osg::Vec3(3.0f, 4.0f, 5.0f), 1).get());
    }
    return t;
}

osg::ref_ptr<osg::Node> gridWith(const std::string& property)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    if (property == "Domain")
        g->setDomain(osg::BoundingBoxd(-1.5, -2.25, 0.125, 3.0, 1.0 / 3.0, 7.0));
    else if (property == "Resolution")
        g->setResolution(3, 1, 2);
    else if (property == "ControlPoints")
    {
        g->setResolution(2, 3, 4);
        std::vector<osg::Vec3d> pts = g->getControlPoints();
        for (std::size_t n = 0; n < pts.size(); ++n)
            pts[n] += Odd * std::sin(double(n));
        g->setControlPoints(pts);
    }
    else if (property == "EvaluationMode")
        g->setEvaluationMode(DeformationNode::HARDWARE);
    else if (property == "NormalMethod")
        g->setNormalMethod(DeformationNode::DIRECT);
    else if (property == "CompositionSettings")
    {
        // With every other setting of the node's base: the committed samples
        // v0/*-settings.* (written before these two were serialized) hold it.
        g->setResolution(3, 2, 2);
        g->setControlPoint(1, 1, 1, Odd);
        g->setInterpolation(DeformationGrid::CATMULL_ROM);
        g->setNormalMethod(DeformationNode::TANGENT_SPACE);
        setCompositionSettings(*g);
    }
    else if (property == "CatmullRom")
    {
        g->setResolution(3, 2, 2);
        g->setControlPoint(1, 1, 1, Odd);
        g->setInterpolation(DeformationGrid::CATMULL_ROM);
    }
    else if (property == "BorderRule" || property == "Strength")
    {
        g->setResolution(3, 2, 2);
        g->setControlPoint(1, 1, 1, Odd);
        g->setControlPoint(0, 2, 0, Odd * 2.0);
        g->setInterpolation(DeformationGrid::CUBIC_BSPLINE);
        if (property == "BorderRule")
            g->setBorderRule(DeformationGrid::CLAMPED);
        else
        {
            g->setBorderRule(DeformationGrid::ZERO);
            g->setStrength(0.1 + 1.0 / 7.0);
        }
    }
    else if (property == "BSplineOneCell") // written although the resolution is the default
        g->setInterpolation(DeformationGrid::CUBIC_BSPLINE);
    else if (property == "All")
    {
        // A wavy sheet, from explicit formulas: the committed version-0 samples hold it.
        g->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 4.0, 1.0, 0.25));
        g->setResolution(16, 8, 1);
        for (int k = 0; k <= 1; ++k)
            for (int j = 0; j <= 8; ++j)
                for (int i = 0; i <= 16; ++i)
                    g->setControlPoint(i, j, k,
                                       osg::Vec3d(0.25 * i, 0.125 * j + 0.1 * std::sin(0.5 * i),
                                                  0.25 * k + 0.2 * std::cos(0.75 * j) + Odd.x()));
        g->setEvaluationMode(DeformationNode::HARDWARE);
        g->setName("torus");
        // Nested: a linear transform and a cuboid below the grid.
        osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform;
        mt->setMatrix(osg::Matrix::translate(0.5, 0.25, 0.0));
        osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
        t->setCorner(6, osg::Vec3d(0.25, 1.5, 1.25));
        t->addChild(makeBoxGeode(osg::Vec3(1.0f, 1.0f, 1.0f), 1).get());
        mt->addChild(t.get());
        g->addChild(mt.get());
    }
    return g;
}

struct Case
{
    std::string node;     // TrilinearTransform or DeformationGrid
    std::string property; // the property set to a non-default value ("Default": none)
    std::string format;   // osgt, osgb or osgx
};

std::string caseName(const ::testing::TestParamInfo<Case>& info)
{
    return info.param.node + "_" + info.param.property + "_" + info.param.format;
}

std::vector<Case> allCases()
{
    std::vector<Case> cases;
    for (const char* format : {"osgt", "osgb", "osgx"})
    {
        for (const char* p : {"Default", "Domain", "Corners", "EvaluationMode", "NormalMethod",
                              "CompositionSettings", "Strength", "All"})
            cases.push_back({"TrilinearTransform", p, format});
        for (const char* p : {"Default", "Domain", "Resolution", "ControlPoints", "EvaluationMode",
                              "NormalMethod", "CompositionSettings", "CatmullRom", "BSplineOneCell",
                              "BorderRule", "Strength", "All"})
            cases.push_back({"DeformationGrid", p, format});
    }
    return cases;
}

// The fuzzer's seeds: every valid file of this test, by format.
void addToSeedCorpus(const std::string& file, const std::string& name)
{
    const std::string dir = OSGTRILINEAR_FUZZ_SEED_DIR;
    if (!osgDB::makeDirectory(dir))
        return;
    writeText(dir + "/" + name, readText(file));
}

class SerializerRoundTrip : public ::testing::TestWithParam<Case>
{
protected:
    void SetUp() override { usePluginsOfThisBuild(); }
};

} // namespace

TEST_P(SerializerRoundTrip, EveryValueReadsBack)
{
    const Case& c = GetParam();
    osg::ref_ptr<osg::Node> original =
        c.node == "TrilinearTransform" ? transformWith(c.property) : gridWith(c.property);
    const std::string file = "roundtrip_" + c.node + "_" + c.property + "." + c.format;

    NotifyCapture notes;
    ASSERT_TRUE(osgDB::writeNodeFile(*original, file));
    osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(file);
    ASSERT_TRUE(back.valid()) << notes.text();
    EXPECT_TRUE(sameScene(original.get(), back.get()));
    EXPECT_EQ(notes.text(), "") << "no warning expected";

    // The property is in the file by name (the text formats), so the check above compared a
    // value that was really written.
    // (The normal method is written inside EvaluationMode, by its name.)
    // (The interpolation is written inside Resolution, by its name.)
    // (The composition settings are two properties, checked below.)
    const std::string written = c.property == "CompositionSettings" ? "CompositionTolerance"
                                : c.property == "CatmullRom"        ? "CATMULL_ROM"
                                : c.property == "BSplineOneCell"    ? "1:CUBIC_BSPLINE"
                                : c.property != "NormalMethod"      ? c.property
                                : c.node == "TrilinearTransform"    ? "TANGENT_SPACE"
                                                                    : "DIRECT";
    if (c.format != "osgb" && c.property != "Default" && c.property != "All")
        EXPECT_NE(readText(file).find(written), std::string::npos);
    if (c.format != "osgb" && c.property == "CompositionSettings")
    {
        const std::string text = readText(file);
        for (const char* name : {"CompositionTolerance", "MaxCompositionResolution"})
            EXPECT_NE(text.find(name), std::string::npos) << name;
        // After every other property of the node, where a build from before them has read all
        // it knows (its text reader stops at the first property it does not know).
        const char* last = c.node == "TrilinearTransform" ? "Corners" : "ControlPoints";
        EXPECT_GT(text.find("CompositionTolerance"), text.find(last)) << text;
    }
    addToSeedCorpus(file, c.node + "_" + c.property + "." + c.format);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, SerializerRoundTrip, ::testing::ValuesIn(allCases()),
                         caseName);

// Defaults are left out of ASCII files (osgDB's convention): the serializer defaults must be the
// constructor's, or a default node would read back changed.
TEST(SerializerDefaults, DefaultPropertiesAreNotWrittenInAscii)
{
    usePluginsOfThisBuild();
    ASSERT_TRUE(osgDB::writeNodeFile(*gridWith("Default"), "defaults.osgt"));
    const std::string text = readText("defaults.osgt");
    EXPECT_NE(text.find("osgTrilinear::DeformationGrid"), std::string::npos);
    EXPECT_EQ(text.find("Domain"), std::string::npos) << text;
    EXPECT_EQ(text.find("Resolution"), std::string::npos) << text;
    EXPECT_EQ(text.find("EvaluationMode"), std::string::npos) << text;
    EXPECT_EQ(text.find("Composition"), std::string::npos) << text;
    EXPECT_NE(text.find("ControlPoints 8"), std::string::npos) << text;
}

// The version domain: a file that names "#CustomDomain osgTrilinear 0" reads like one without.
TEST(SerializerVersion, CustomDomainHeaderIsWrittenAndRead)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> original = gridWith("ControlPoints");
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options;
    options->setPluginStringData("CustomDomains", "osgTrilinear:0");
    for (const char* ext : {"osgt", "osgb"})
    {
        const std::string file = std::string("domain.") + ext;
        ASSERT_TRUE(osgDB::writeNodeFile(*original, file, options.get()));
        if (std::string(ext) == "osgt")
            EXPECT_NE(readText(file).find("#CustomDomain osgTrilinear 0"), std::string::npos);
        osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(file, options.get());
        EXPECT_TRUE(sameScene(original.get(), back.get())) << ext;
        back = osgDB::readRefNodeFile(file);
        EXPECT_TRUE(sameScene(original.get(), back.get())) << ext;
    }
}

// Files of version 0 of the osgTrilinear domain, committed when it was the current one: they
// must keep loading whatever the format becomes.
TEST(SerializerVersion, Version0SamplesStillLoad)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> expectedGrid = gridWith("All");
    osg::ref_ptr<osg::Node> expectedTransform = transformWith("All");
    for (const char* ext : {"osgt", "osgb", "osgx"})
    {
        NotifyCapture notes;
        osg::ref_ptr<osg::Node> grid =
            osgDB::readRefNodeFile(dataDir() + "/v0/grid." + std::string(ext));
        EXPECT_TRUE(sameScene(expectedGrid.get(), grid.get())) << ext << notes.text();
        osg::ref_ptr<osg::Node> transform =
            osgDB::readRefNodeFile(dataDir() + "/v0/transform." + std::string(ext));
        EXPECT_TRUE(sameScene(expectedTransform.get(), transform.get())) << ext << notes.text();
    }
}

// Files written before the composition settings were serialized (version 0, by the plugin of
// main 0342aaa, from the case CompositionSettings above) read with every other property and the
// settings' defaults.
TEST(SerializerVersion, Version0FilesReadTheCompositionDefaults)
{
    usePluginsOfThisBuild();
    for (const char* node : {"grid", "transform"})
    {
        osg::ref_ptr<osg::Node> expected = std::string(node) == "grid"
                                               ? gridWith("CompositionSettings")
                                               : transformWith("CompositionSettings");
        auto* deformation = dynamic_cast<DeformationNode*>(expected.get());
        deformation->setCompositionTolerance(DeformationNode::DefaultCompositionTolerance);
        deformation->setMaxCompositionResolution(DeformationNode::DefaultMaxCompositionResolution);
        for (const char* ext : {"osgt", "osgb", "osgx"})
        {
            NotifyCapture notes;
            const std::string file = dataDir() + "/v0/" + node + "-settings." + ext;
            osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(file);
            EXPECT_TRUE(sameScene(expected.get(), back.get())) << file << notes.text();
            EXPECT_EQ(notes.text(), "") << file;
        }
    }
}

// Files of version 1 (tests/data/plugins/v1/cubic-grid.*, a cubic B-spline grid with a
// composition tolerance, written by the plugin of main d7a7ad1 before the border rule and the
// strength existed) read with today's defaults: the linear ghost points and strength 1, and the
// same map as before (the linear ghost rule's evaluation, from the points in the file).
TEST(SerializerVersion, Version1FilesReadTheLinearBorderAndFullStrength)
{
    usePluginsOfThisBuild();
    for (const char* ext : {"osgt", "osgb", "osgx"})
    {
        NotifyCapture notes;
        const std::string file = dataDir() + "/v1/cubic-grid." + ext;
        osg::ref_ptr<osg::Node> node = osgDB::readRefNodeFile(file);
        auto* grid = dynamic_cast<DeformationGrid*>(node.get());
        ASSERT_TRUE(grid) << file << notes.text();
        EXPECT_EQ(notes.text(), "") << file;
        EXPECT_EQ(grid->getBorderRule(), DeformationGrid::LINEAR) << file;
        EXPECT_EQ(grid->getStrength(), 1.0) << file;
        EXPECT_EQ(grid->getInterpolation(), DeformationGrid::CUBIC_BSPLINE) << file;
        EXPECT_EQ(grid->getCompositionTolerance(), 0.002) << file;
        EXPECT_EQ(grid->getResolution(), osg::Vec3i(3, 2, 2)) << file;
        // At a corner of the domain the B-spline with linear ghosts is the corner control point
        // (the weights 1/6, 4/6, 1/6 on P[-1] = 2 P[0] - P[1], P[0], P[1] sum to P[0]).
        const osg::Vec3d corner = grid->getControlPoint(0, 0, 0);
        EXPECT_LE((grid->deform(osg::Vec3d(0, 0, 0)) - corner).length(), 1e-12) << file;
    }
}

// Binary files hold the settings where they name version 1 of the domain, which the nodekit asks
// for; a writer that names version 0 (for builds from before version 1) leaves them out, and
// one that names a domain of its own keeps it (OpenSceneGraph 3.6.5 writes one domain right), with
// a warning that the settings are not written.
TEST(SerializerVersion, BinaryFilesKeepTheWritersDomain)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> original = gridWith("CompositionSettings");
    const std::string file = perTest("settings.osgb");
    for (const char* domains : {"osgTrilinear:0", "someDomain:3"})
    {
        osg::ref_ptr<osgDB::Options> options =
            new osgDB::Options(std::string("CustomDomains=") + domains);
        NotifyCapture notes;
        ASSERT_TRUE(osgDB::writeNodeFile(*original, file, options.get()));
        const bool other = std::string(domains) == "someDomain:3";
        EXPECT_EQ(notes.contains("the composition settings of its deformation nodes are not in "
                                 "the file"),
                  other)
            << notes.text();
        EXPECT_NE(readText(file).find(other ? "someDomain" : "osgTrilinear"), std::string::npos);
        osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(file);
        auto* grid = dynamic_cast<DeformationNode*>(back.get());
        ASSERT_NE(grid, nullptr) << domains;
        EXPECT_EQ(grid->getCompositionTolerance(), DeformationNode::DefaultCompositionTolerance);
        EXPECT_EQ(grid->getMaxCompositionResolution(),
                  DeformationNode::DefaultMaxCompositionResolution);
        EXPECT_EQ(grid->getNormalMethod(), DeformationNode::TANGENT_SPACE) << domains;
    }
}

// A version of the domain this build does not write (a future one, a typo) is refused, not
// written into the file's header (issue 33): the write fails with the versions it writes.
TEST(SerializerVersion, UnknownDomainVersionIsRefused)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> original = gridWith("CompositionSettings");
    const std::string max = std::to_string(OSGTRILINEAR_SERIALIZER_VERSION);
    const std::string tooNew = std::to_string(OSGTRILINEAR_SERIALIZER_VERSION + 1);
    for (const std::string& version : {tooNew, std::string("x1"), std::string("")})
        for (const char* ext : {"osgt", "osgb"})
        {
            const std::string file = perTest(std::string("refused.") + ext);
            std::remove(file.c_str());
            osg::ref_ptr<osgDB::Options> options =
                new osgDB::Options("CustomDomains=osgTrilinear:" + version);
            NotifyCapture notes;
            EXPECT_FALSE(osgDB::writeNodeFile(*original, file, options.get())) << version;
            EXPECT_TRUE(notes.contains("asks for version '" + version +
                                       "' of the osgTrilinear domain; this build writes "
                                       "versions 0 to " +
                                       max))
                << notes.text();
            EXPECT_FALSE(osgDB::fileExists(file)) << file;
        }
    // The versions it writes still write.
    for (int v = 0; v <= OSGTRILINEAR_SERIALIZER_VERSION; ++v)
    {
        osg::ref_ptr<osgDB::Options> options =
            new osgDB::Options("CustomDomains=osgTrilinear:" + std::to_string(v));
        EXPECT_TRUE(osgDB::writeNodeFile(*original, perTest("kept.osgb"), options.get())) << v;
    }
}

// A file that cannot be opened gives the system's reason, not OSG's bare "write error", and
// leaves nothing behind (issue 33).
TEST(SerializerPlugin, WriteFailureGivesTheSystemsReason)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> original = gridWith("CompositionSettings");
    for (const char* ext : {"osgt", "osgb"})
    {
        const std::string file = perTest("no-such-folder") + "/scene." + ext;
        NotifyCapture notes;
        EXPECT_FALSE(osgDB::writeNodeFile(*original, file));
        EXPECT_TRUE(notes.contains(std::string("(") + std::strerror(ENOENT) + ")")) << notes.text();
    }
    // A file that can be written still is, and one that exists is written over.
    const std::string file = perTest("written.osgt");
    ASSERT_TRUE(osgDB::writeNodeFile(*original, file));
    ASSERT_TRUE(osgDB::writeNodeFile(*original, file));
    EXPECT_TRUE(sameScene(original.get(), osgDB::readRefNodeFile(file).get()));
}

// The plugin is found by name through OSG_LIBRARY_PATH=<build>/lib, as docs/PLATFORM.md says.
TEST(SerializerPlugin, IsInThePluginFolderOfTheBuild)
{
    const std::string plugin =
        pluginLibDir() + "/osgPlugins-" + osgGetVersion() + "/osgdb_serializers_osgtrilinear.so";
    EXPECT_TRUE(osgDB::fileExists(plugin)) << plugin;
    EXPECT_TRUE(
        osgDB::fileExists(pluginLibDir() + "/osgPlugins-" + osgGetVersion() + "/osgdb_deform.so"));
}
