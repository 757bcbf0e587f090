// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// An application that links the nodekit saves and reads its nodes with OSG_LIBRARY_PATH and
// LD_LIBRARY_PATH unset (ctest unsets them): the nodekit puts its own folder on osgDB's library
// path. A write that would drop the nodes (no wrapper found) fails with a message instead of
// returning true with an empty node in the file.

#include "PluginTestUtil.h"

#include <osg/MatrixTransform>
#include <osgDB/FileNameUtils>
#include <osgDB/ObjectWrapper>

#include <cmath>
#include <cstdio>

using namespace plugintest;
using osgTrilinear::DeformationGrid;
using osgTrilinear::TrilinearTransform;

namespace
{

// A bent grid over a linear transform over a box: every property off its default.
osg::ref_ptr<osg::Node> scene()
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setDomain(osg::BoundingBoxd(-1.0, -0.5, 0.0, 2.0, 1.5, 0.75));
    g->setResolution(3, 2, 1);
    std::vector<osg::Vec3d> points = g->getControlPoints();
    for (std::size_t n = 0; n < points.size(); ++n)
        points[n] += osg::Vec3d(0.01 * std::sin(double(n)), 1.0 / 3.0 * 0.1, 0.02 * double(n));
    g->setControlPoints(points);
    g->setInterpolation(DeformationGrid::CATMULL_ROM);
    g->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
    g->setNormalMethod(osgTrilinear::DeformationNode::DIRECT);
    g->setName("grid");
    osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
    t->setCorner(6, osg::Vec3d(0.25, 1.5, 1.25));
    t->setName("cuboid");
    t->addChild(makeBoxGeode(osg::Vec3(1.0f, 1.0f, 1.0f), 1).get());
    osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform;
    mt->setMatrix(osg::Matrix::translate(0.5, 0.25, 0.0));
    mt->addChild(t.get());
    g->addChild(mt.get());
    return g;
}

bool unset(const char* variable)
{
    const char* value = std::getenv(variable);
    return !value || !*value;
}

} // namespace

TEST(SaveWithoutLibraryPath, EveryPropertyReadsBackInOsgtAndOsgb)
{
    ASSERT_TRUE(unset("OSG_LIBRARY_PATH")) << "the test must run without OSG_LIBRARY_PATH";
    ASSERT_TRUE(unset("LD_LIBRARY_PATH")) << "the test must run without LD_LIBRARY_PATH";
    const osg::ref_ptr<osg::Node> original = scene();
    for (const char* format : {"osgt", "osgb"})
    {
        const std::string file = perTest(std::string("scene.") + format);
        NotifyCapture notes;
        ASSERT_TRUE(osgDB::writeNodeFile(*original, file)) << format << ": " << notes.text();
        osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(file);
        ASSERT_TRUE(back.valid()) << format << ": " << notes.text();
        EXPECT_TRUE(sameScene(original.get(), back.get())) << format;
        auto* grid = dynamic_cast<DeformationGrid*>(back.get());
        ASSERT_NE(grid, nullptr);
        EXPECT_EQ(grid->getInterpolation(), DeformationGrid::CATMULL_ROM) << format;
        EXPECT_EQ(notes.text(), "") << format << ": no warning expected";
    }
}

// The wrappers out of reach (the nodekit's folder taken off osgDB's library path before the
// first write of a node of the nodekit): the write must fail, say why, and leave no file.
TEST(SaveWithoutLibraryPath, WriteThatWouldDropTheNodesFails)
{
    // A graph without the nodekit's objects saves (and loads OSG's own plugins meanwhile).
    {
        NotifyCapture notes;
        const std::string plain = perTest("plain.osgt");
        EXPECT_TRUE(osgDB::writeNodeFile(*makeBoxGeode(osg::Vec3(1.0f, 1.0f, 1.0f), 1), plain))
            << notes.text();
        EXPECT_NE(readText(plain).find("osg::Geode"), std::string::npos);
    }
    osgDB::FilePathList& paths = osgDB::Registry::instance()->getLibraryFilePathList();
    const std::string libDir = osgDB::getRealPath(pluginLibDir());
    for (auto it = paths.begin(); it != paths.end();)
        it = osgDB::getRealPath(*it).rfind(libDir, 0) == 0 ? paths.erase(it) : std::next(it);
    osgDB::ObjectWrapperManager* wrappers = osgDB::Registry::instance()->getObjectWrapperManager();
    ASSERT_EQ(wrappers->findWrapper("osgTrilinear::DeformationGrid"), nullptr)
        << "the plugin must be out of reach for this test";

    const osg::ref_ptr<osg::Node> original = scene();
    for (const char* format : {"osgt", "osgb", "osgx"})
    {
        const std::string file = perTest(std::string("dropped.") + format);
        std::remove(file.c_str());
        NotifyCapture notes;
        EXPECT_FALSE(osgDB::writeNodeFile(*original, file)) << format;
        EXPECT_TRUE(notes.contains("osgTrilinear::DeformationGrid")) << notes.text();
        EXPECT_TRUE(notes.contains("osgTrilinear::TrilinearTransform")) << notes.text();
        EXPECT_TRUE(notes.contains("osgdb_serializers_osgtrilinear")) << notes.text();
        EXPECT_EQ(readText(file), "") << format << ": no file expected";
    }
}
