// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Shared helpers of the plugin tests: this build's plugins first on osgDB's library path, a
// capture of osg::notify, writing and reading through osgDB, comparison of every property of
// the deformation nodes, and running OSG's command-line tools.
#pragma once

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Notify>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <osgDB/WriteFile>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace plugintest
{

/** The build's lib/ folder (its osgPlugins-x.y.z/ holds the plugins under test). */
inline std::string pluginLibDir()
{
    return OSGTRILINEAR_PLUGIN_LIB_DIR;
}

/** The committed samples (tests/data/plugins). */
inline std::string dataDir()
{
    return std::string(OSGTRILINEAR_TEST_DATA_DIR) + "/plugins";
}

/** Puts this build's lib/ first on osgDB's library path (once), so that the plugins under test
 *  win over installed ones, whatever OSG_LIBRARY_PATH says. */
inline void usePluginsOfThisBuild()
{
    static bool done = false;
    if (done)
        return;
    done = true;
    osgDB::FilePathList& paths = osgDB::Registry::instance()->getLibraryFilePathList();
    paths.push_front(pluginLibDir());
}

/** Every osg::notify message at WARN or more severe, while alive; restores the standard
 *  handler afterwards. */
class NotifyCapture
{
public:
    NotifyCapture() : _handler(new Handler)
    {
        osg::setNotifyLevel(osg::NOTICE);
        osg::setNotifyHandler(_handler.get());
    }
    ~NotifyCapture() { osg::setNotifyHandler(new osg::StandardNotifyHandler); }

    const std::string& text() const { return _handler->text; }
    bool contains(const std::string& s) const { return text().find(s) != std::string::npos; }

private:
    struct Handler : public osg::NotifyHandler
    {
        std::string text;
        void notify(osg::NotifySeverity severity, const char* message) override
        {
            if (severity <= osg::WARN)
                text += message;
        }
    };
    osg::ref_ptr<Handler> _handler;
};

inline std::string readText(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline void writeText(const std::string& path, const std::string& text)
{
    std::ofstream out(path, std::ios::binary);
    out << text;
}

/** A small lit, coloured box (12 triangles, normals, colours) of the given size at the origin. */
inline osg::ref_ptr<osg::Geode> makeBoxGeode(const osg::Vec3& size, int subdivisions = 8)
{
    osg::ref_ptr<osg::Geometry> geom = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array;
    // Each face subdivided so that a deformation bends it visibly.
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
        {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            osg::Vec3 normal;
            normal[axis] = side ? 1.0f : -1.0f;
            const osg::Vec4 colour(axis == 0 ? 0.9f : 0.3f, axis == 1 ? 0.9f : 0.3f,
                                   axis == 2 ? 0.9f : 0.3f, 1.0f);
            for (int i = 0; i < subdivisions; ++i)
                for (int j = 0; j < subdivisions; ++j)
                {
                    auto corner = [&](int di, int dj)
                    {
                        osg::Vec3 p;
                        p[axis] = side ? size[axis] : 0.0f;
                        p[a] = size[a] * float(i + di) / float(subdivisions);
                        p[b] = size[b] * float(j + dj) / float(subdivisions);
                        return p;
                    };
                    const osg::Vec3 q[6] = {corner(0, 0), corner(1, 0), corner(1, 1),
                                            corner(0, 0), corner(1, 1), corner(0, 1)};
                    for (int t = 0; t < 6; ++t)
                    {
                        v->push_back(side ? q[t] : q[5 - t]);
                        n->push_back(normal);
                        c->push_back(colour);
                    }
                }
        }
    geom->setVertexArray(v.get());
    geom->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    geom->setColorArray(c.get(), osg::Array::BIND_PER_VERTEX);
    geom->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, GLsizei(v->size())));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(geom.get());
    return geode;
}

/** Expects every property of the deformation nodes a and b to be equal (exactly). */
inline ::testing::AssertionResult sameDeformation(const osgTrilinear::DeformationNode* a,
                                                  const osgTrilinear::DeformationNode* b)
{
    if (!a || !b)
        return ::testing::AssertionFailure() << "missing node";
    if (std::string(a->className()) != b->className())
        return ::testing::AssertionFailure()
               << "class " << a->className() << " vs " << b->className();
    if (a->getDomain()._min != b->getDomain()._min || a->getDomain()._max != b->getDomain()._max)
        return ::testing::AssertionFailure() << "domain differs";
    if (a->getEvaluationMode() != b->getEvaluationMode())
        return ::testing::AssertionFailure() << "evaluation mode differs";
    if (a->getNormalMethod() != b->getNormalMethod())
        return ::testing::AssertionFailure() << "normal method differs";
    if (a->getCompositionTolerance() != b->getCompositionTolerance())
        return ::testing::AssertionFailure()
               << "composition tolerance differs: " << a->getCompositionTolerance() << " vs "
               << b->getCompositionTolerance();
    if (a->getMaxCompositionResolution() != b->getMaxCompositionResolution())
        return ::testing::AssertionFailure()
               << "composition cap differs: " << a->getMaxCompositionResolution() << " vs "
               << b->getMaxCompositionResolution();
    if (a->getStrength() != b->getStrength())
        return ::testing::AssertionFailure()
               << "strength differs: " << a->getStrength() << " vs " << b->getStrength();
    // The authored control points (the files hold them, not the strength's blend).
    const osgTrilinear::math::Grid& ga = a->getControlGrid();
    const osgTrilinear::math::Grid& gb = b->getControlGrid();
    if (ga.borderRule() != gb.borderRule())
        return ::testing::AssertionFailure()
               << "border rule differs: " << osgTrilinear::math::borderRuleName(ga.borderRule())
               << " vs " << osgTrilinear::math::borderRuleName(gb.borderRule());
    if (ga.resolution() != gb.resolution())
        return ::testing::AssertionFailure() << "resolution differs";
    if (ga.interpolation() != gb.interpolation())
        return ::testing::AssertionFailure() << "interpolation differs";
    if (ga.pointCount() != gb.pointCount())
        return ::testing::AssertionFailure() << "point count differs";
    for (std::size_t i = 0; i < ga.pointCount(); ++i)
        if (ga.points()[i] != gb.points()[i])
            return ::testing::AssertionFailure()
                   << "control point " << i << " differs: (" << ga.points()[i].x << ", "
                   << ga.points()[i].y << ", " << ga.points()[i].z << ") vs (" << gb.points()[i].x
                   << ", " << gb.points()[i].y << ", " << gb.points()[i].z << ")";
    if (a->getName() != b->getName())
        return ::testing::AssertionFailure() << "name differs";
    if (a->getNumChildren() != b->getNumChildren())
        return ::testing::AssertionFailure() << "child count differs";
    return ::testing::AssertionSuccess();
}

/** Compares two scenes node by node (deformation nodes in full, other nodes by class). */
inline ::testing::AssertionResult sameScene(const osg::Node* a, const osg::Node* b)
{
    if (!a || !b)
        return ::testing::AssertionFailure() << "missing node";
    if (std::string(a->className()) != b->className())
        return ::testing::AssertionFailure()
               << "class " << a->className() << " vs " << b->className();
    auto* da = dynamic_cast<const osgTrilinear::DeformationNode*>(a);
    auto* db = dynamic_cast<const osgTrilinear::DeformationNode*>(b);
    if (da || db)
    {
        ::testing::AssertionResult r = sameDeformation(da, db);
        if (!r)
            return r;
    }
    const osg::Group* ga = a->asGroup();
    const osg::Group* gb = b->asGroup();
    if (ga && gb)
    {
        if (ga->getNumChildren() != gb->getNumChildren())
            return ::testing::AssertionFailure() << "child count differs";
        for (unsigned int i = 0; i < ga->getNumChildren(); ++i)
        {
            ::testing::AssertionResult r = sameScene(ga->getChild(i), gb->getChild(i));
            if (!r)
                return r;
        }
    }
    return ::testing::AssertionSuccess();
}

/** What an instrumented (sanitizer) build must put before OSG's own tools so that they can
 *  load this build's plugins; empty in an ordinary build. */
inline std::string toolEnvironment()
{
    std::string env = "OSG_LIBRARY_PATH='" + pluginLibDir() + "' ";
    const std::string preload = OSGTRILINEAR_TOOL_PRELOAD;
    if (!preload.empty())
        env += "LD_PRELOAD='" + preload + "' ASAN_OPTIONS=detect_leaks=0 ";
    return env;
}

/** Runs a shell command; returns its exit status and appends its output to output. */
inline int run(const std::string& command, std::string& output)
{
    // A log of this process's own: ctest runs the tests (processes) in parallel in one folder.
    static int count = 0;
    const std::string log =
        "plugintest_command_" + std::to_string(getpid()) + "_" + std::to_string(++count) + ".log";
    const int rc = std::system((command + " > " + log + " 2>&1").c_str());
    output += readText(log);
    std::remove(log.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
}

/** True when the program is on the PATH. */
inline bool onPath(const std::string& program)
{
    return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

/** A file name of the running test's own ("<Suite>_<Test>_name"): ctest runs tests in parallel
 *  in one folder, so tests must not share file names. */
inline std::string perTest(const std::string& name)
{
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string prefix =
        info ? std::string(info->test_suite_name()) + "_" + info->name() + "_" : "";
    for (char& c : prefix)
        if (c == '/')
            c = '_';
    return prefix + name;
}

} // namespace plugintest
