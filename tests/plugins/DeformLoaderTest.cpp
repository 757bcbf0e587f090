// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The .deform pseudo-loader: each kind makes the grid of its analytic function over the model's
// bounding box (checked against formulas written here from the documentation), and bad
// specifications are failed reads with a message that says what was expected.

#include "PluginTestUtil.h"

#include <algorithm>

#include <osg/ComputeBoundsVisitor>
#include <osg/MatrixTransform>

#include <cmath>
#include <cstdio>
#include <functional>

using namespace plugintest;
using osgTrilinear::DeformationGrid;

namespace
{

constexpr double Pi = 3.14159265358979323846;
constexpr double Deg = Pi / 180.0;

// The model: a 4 x 1 x 0.5 box whose minimum corner is at (1, 2, 3).
const osg::Vec3d Min(1.0, 2.0, 3.0), Size(4.0, 1.0, 0.5);

class DeformLoader : public ::testing::Test
{
protected:
    void SetUp() override
    {
        usePluginsOfThisBuild();
        osg::ref_ptr<osg::MatrixTransform> at = new osg::MatrixTransform;
        at->setMatrix(osg::Matrix::translate(Min));
        at->addChild(makeBoxGeode(osg::Vec3(Size), 1).get());
        ASSERT_TRUE(osgDB::writeNodeFile(*at, perTest("deform_model.osgt")));
    }

    // Loads the spec and checks every control point against f (of the lattice point).
    void expectGrid(const std::string& spec, const std::function<osg::Vec3d(osg::Vec3d)>& f,
                    const osgDB::Options* options = nullptr)
    {
        NotifyCapture notes;
        osg::ref_ptr<osg::Node> node =
            osgDB::readRefNodeFile(perTest("deform_model.osgt") + "." + spec, options);
        auto* grid = dynamic_cast<DeformationGrid*>(node.get());
        ASSERT_NE(grid, nullptr) << spec << ": " << notes.text();
        EXPECT_EQ(grid->getNumChildren(), 1u);
        const osg::BoundingBoxd d = grid->getDomain();
        EXPECT_NEAR((d._min - Min).length(), 0.0, 1e-6) << spec;
        EXPECT_NEAR((d._max - (Min + Size)).length(), 0.0, 1e-6) << spec;
        const osg::Vec3i n = grid->getResolution();
        EXPECT_GT(n.x() * n.y() * n.z(), 1) << spec;
        double worst = 0.0;
        for (int k = 0; k <= n.z(); ++k)
            for (int j = 0; j <= n.y(); ++j)
                for (int i = 0; i <= n.x(); ++i)
                {
                    const osg::Vec3d q(d.xMin() + (d.xMax() - d.xMin()) * i / n.x(),
                                       d.yMin() + (d.yMax() - d.yMin()) * j / n.y(),
                                       d.zMin() + (d.zMax() - d.zMin()) * k / n.z());
                    worst = std::max(worst, (grid->getControlPoint(i, j, k) - f(q)).length());
                }
        EXPECT_LT(worst, 1e-5) << spec; // the domain is the model's float bounding box
        last = grid;
    }

    osg::ref_ptr<DeformationGrid> last;
};

double along(const osg::Vec3d& q, int a)
{
    return (q[a] - Min[a]) / Size[a];
}

osg::Vec3d centre()
{
    return Min + Size * 0.5;
}

} // namespace

TEST_F(DeformLoader, TwistRotatesAboutTheAxisThroughTheCentre)
{
    for (int a = 0; a < 3; ++a)
    {
        const double angle = 180.0;
        const std::string axis = a == 0 ? "x" : a == 1 ? "y" : "z";
        auto f = [&](osg::Vec3d q)
        {
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            const double phi = angle * Deg * along(q, a);
            const double u = q[b] - centre()[b], v = q[c] - centre()[c];
            q[b] = centre()[b] + std::cos(phi) * u - std::sin(phi) * v;
            q[c] = centre()[c] + std::sin(phi) * u + std::cos(phi) * v;
            return q;
        };
        expectGrid("twist(180," + axis + ").deform", f);
        if (a == 2)
            expectGrid("twist(180).deform", f); // z by default
    }
}

TEST_F(DeformLoader, TaperScalesTheCrossSection)
{
    auto f = [](osg::Vec3d q)
    {
        const double s = 1.0 + (0.25 - 1.0) * along(q, 2);
        q.x() = centre().x() + s * (q.x() - centre().x());
        q.y() = centre().y() + s * (q.y() - centre().y());
        return q;
    };
    expectGrid("taper(0.25).deform", f);
    expectGrid("taper(0.25,z).deform", f);
}

TEST_F(DeformLoader, BendKeepsTheCentreLineLength)
{
    // Along x (default), curving towards y: the centre line becomes an arc of radius L / angle.
    const double angle = 90.0 * Deg, radius = Size.x() / angle, mid = centre().y();
    auto f = [&](osg::Vec3d q)
    {
        const double theta = angle * along(q, 0);
        const double rho = radius - (q.y() - mid);
        return osg::Vec3d(Min.x() + rho * std::sin(theta), mid + radius - rho * std::cos(theta),
                          q.z());
    };
    expectGrid("bend(90).deform", f);
    // The centre line's end lies on the arc a quarter turn on.
    const osg::Vec3d end = last->getControlPoint(last->getResolution().x(), 0, 0);
    EXPECT_NEAR(end.x(), Min.x() + (radius - (Min.y() - mid)), 1e-5);
}

TEST_F(DeformLoader, CylinderWrapsXAroundY)
{
    const double angle = 270.0 * Deg;
    auto wrap = [&](double radius)
    {
        return [=](osg::Vec3d q)
        {
            const double phi = angle * along(q, 0), r = radius + (q.z() - Min.z());
            return osg::Vec3d(r * std::sin(phi), q.y(), r * std::cos(phi));
        };
    };
    expectGrid("cylinder(270).deform", wrap(Size.x() / angle)); // length kept on the inside
    expectGrid("cylinder(270,3.5).deform", wrap(3.5));
}

TEST_F(DeformLoader, TorusWrapsXAndY)
{
    auto wrap = [](double major, double minor, double bigR, double smallR)
    {
        return [=](osg::Vec3d q)
        {
            const double a = major * along(q, 0), b = minor * along(q, 1);
            const double r = smallR + (q.z() - Min.z()), ring = bigR + r * std::cos(b);
            return osg::Vec3d(ring * std::cos(a), ring * std::sin(a), r * std::sin(b));
        };
    };
    expectGrid("torus(360,360).deform",
               wrap(2 * Pi, 2 * Pi, Size.x() / (2 * Pi), Size.y() / (2 * Pi)));
    expectGrid("torus(180,90,3,0.5).deform", wrap(Pi, Pi / 2, 3.0, 0.5));
}

TEST_F(DeformLoader, OptionsSetResolutionAndMode)
{
    osg::ref_ptr<osgDB::Options> options =
        new osgDB::Options("DeformResolution=5,6,7 DeformMode=HARDWARE");
    auto identity = [](osg::Vec3d q) { return q; };
    expectGrid("taper(1).deform", identity, options.get());
    ASSERT_TRUE(last.valid());
    EXPECT_EQ(last->getResolution(), osg::Vec3i(5, 6, 7));
    EXPECT_EQ(last->getEvaluationMode(), osgTrilinear::DeformationNode::HARDWARE);
}

TEST_F(DeformLoader, SmoothSamplesTheKindsIntoCubicGrids)
{
    // The torus at a coarse 8x4x1: the B-spline grid passes through the analytic torus at the
    // lattice (its control points fitted) and stays much closer to it in between than the
    // trilinear one; Catmull-Rom's control points are the samples themselves.
    const std::string spec = perTest("deform_model.osgt") + ".torus(360,360).deform";
    const double bigR = Size.x() / (2 * Pi), smallR = Size.y() / (2 * Pi);
    auto torus = [&](const osg::Vec3d& q)
    {
        const double a = 2 * Pi * along(q, 0), b = 2 * Pi * along(q, 1);
        const double r = smallR + (q.z() - Min.z()), ring = bigR + r * std::cos(b);
        return osg::Vec3d(ring * std::cos(a), ring * std::sin(a), r * std::sin(b));
    };
    double deviation[3] = {0.0, 0.0, 0.0}, atLattice[3] = {0.0, 0.0, 0.0};
    const char* options[3] = {"DeformResolution=8,4,1", "DeformResolution=8,4,1 DeformSmooth",
                              "DeformResolution=8,4,1 DeformSmooth=CATMULL_ROM"};
    const DeformationGrid::Interpolation kinds[3] = {
        DeformationGrid::TRILINEAR, DeformationGrid::CUBIC_BSPLINE, DeformationGrid::CATMULL_ROM};
    for (int m = 0; m < 3; ++m)
    {
        osg::ref_ptr<osgDB::Options> o = new osgDB::Options(options[m]);
        osg::ref_ptr<osg::Node> node = osgDB::readRefNodeFile(spec, o.get());
        auto* grid = dynamic_cast<DeformationGrid*>(node.get());
        ASSERT_NE(grid, nullptr);
        EXPECT_EQ(grid->getInterpolation(), kinds[m]);
        const osg::BoundingBoxd d = grid->getDomain();
        for (int j = 0; j <= 16; ++j)
            for (int i = 0; i <= 32; ++i)
            {
                const osg::Vec3d q(d.xMin() + (d.xMax() - d.xMin()) * i / 32.0,
                                   d.yMin() + (d.yMax() - d.yMin()) * j / 16.0, d.zMin());
                const double e = (grid->deform(q) - torus(q)).length();
                deviation[m] = std::max(deviation[m], e);
                if (i % 4 == 0 && j % 4 == 0)
                    atLattice[m] = std::max(atLattice[m], e);
            }
    }
    std::printf("torus 8x4x1 by the loader, max deviation: trilinear %.3g, b-spline %.3g, "
                "catmull-rom %.3g\n",
                deviation[0], deviation[1], deviation[2]);
    for (int m = 0; m < 3; ++m)
        EXPECT_LT(atLattice[m], 1e-5); // the float bounding box of the model
    EXPECT_LT(deviation[1], 0.6 * deviation[0]);
    EXPECT_LT(deviation[2], 0.8 * deviation[0]);
}

TEST_F(DeformLoader, LoadedSceneRoundTripsThroughOsgt)
{
    NotifyCapture notes;
    osg::ref_ptr<osg::Node> node =
        osgDB::readRefNodeFile(perTest("deform_model.osgt") + ".twist(45).deform");
    ASSERT_TRUE(node.valid()) << notes.text();
    ASSERT_TRUE(osgDB::writeNodeFile(*node, perTest("deform_twisted.osgt")));
    osg::ref_ptr<osg::Node> back = osgDB::readRefNodeFile(perTest("deform_twisted.osgt"));
    EXPECT_TRUE(sameScene(node.get(), back.get()));
}

struct BadSpec
{
    std::string spec;     // appended to the model's file name
    std::string expected; // a part of the message
    std::string options;  // the osgDB option string
};

class DeformLoaderBadSpec : public DeformLoader, public ::testing::WithParamInterface<BadSpec>
{
};

TEST_P(DeformLoaderBadSpec, FailsWithAMessage)
{
    const BadSpec& bad = GetParam();
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options(bad.options);
    NotifyCapture notes;
    osg::ref_ptr<osg::Node> node =
        osgDB::readRefNodeFile(perTest("deform_model.osgt") + bad.spec, options.get());
    EXPECT_FALSE(node.valid()) << bad.spec;
    EXPECT_TRUE(notes.contains(bad.expected)) << bad.spec << ": " << notes.text();
    EXPECT_TRUE(notes.contains("osgdb_deform: cannot read")) << notes.text();
    // One line that names the mistake: no usage block, no second copy.
    EXPECT_EQ(std::count(notes.text().begin(), notes.text().end(), '\n'), 1) << notes.text();
}

INSTANTIATE_TEST_SUITE_P(
    Specs, DeformLoaderBadSpec,
    ::testing::Values(
        BadSpec{".twist().deform", "twist takes twist(angle[,axis])", ""},
        BadSpec{".twist(abc).deform", "'abc' is not a finite number", ""},
        BadSpec{".twist(90,w).deform", "axis 'w' is not x, y or z", ""},
        BadSpec{".twist(90,x,1).deform", "twist takes", ""},
        BadSpec{".twist(nan).deform", "is not a finite number", ""},
        BadSpec{".twist(1e999).deform", "is not a finite number", ""},
        BadSpec{".twirl(90).deform", "unknown deformation 'twirl'", ""},
        BadSpec{".twist(90.deform", "does not end in", ""},
        BadSpec{".twist90).deform", "has no '('", ""},
        BadSpec{".(90).deform", "has no '<model file>.<kind>('", ""},
        BadSpec{".torus(360).deform", "torus takes", ""},
        BadSpec{".torus(0,360).deform", "angles must not be 0", ""},
        BadSpec{".cylinder(90,-1).deform", "radii must be positive", ""},
        BadSpec{".taper((2)).deform", "unbalanced parentheses", ""},
        BadSpec{"_missing.osgt.twist(90).deform", "could not load the model", ""},
        BadSpec{".twist(90).deform", "DeformResolution '0'", "DeformResolution=0"},
        BadSpec{".twist(90).deform", "DeformResolution '2,2'", "DeformResolution=2,2"},
        BadSpec{".twist(90).deform", "exceeds the cap", "DeformResolution=5000,1,1"},
        BadSpec{".twist(90).deform", "DeformMode 'FAST'", "DeformMode=FAST"},
        BadSpec{".twist(90).deform", "DeformSmooth 'QUINTIC'", "DeformSmooth=QUINTIC"},
        // A misspelt option (issue 33) is refused, not ignored; in any case, after good ones.
        BadSpec{".twist(90).deform", "unknown option 'DeformResolutoin=4,4,4'",
                "DeformResolutoin=4,4,4"},
        BadSpec{".twist(90).deform", "unknown option 'deformbake'",
                "DeformMode=PRECISE deformbake"},
        BadSpec{".twist(90).deform", "unknown option 'DeformBake=1'", "DeformBake=1"}),
    [](const ::testing::TestParamInfo<BadSpec>& info)
    { return "Case" + std::to_string(info.index); });

TEST_F(DeformLoader, BadSpecMessageListsTheKinds)
{
    NotifyCapture notes;
    EXPECT_FALSE(
        osgDB::readRefNodeFile(perTest("deform_model.osgt") + ".wobble(1).deform").valid());
    for (const char* kind : {"twist(", "bend(", "taper(", "cylinder(", "torus("})
        EXPECT_TRUE(notes.contains(kind)) << kind;
}

TEST_F(DeformLoader, UnknownOptionMessageListsTheOptions)
{
    osg::ref_ptr<osgDB::Options> options = new osgDB::Options("DeformResolutoin=4,4,4");
    NotifyCapture notes;
    EXPECT_FALSE(
        osgDB::readRefNodeFile(perTest("deform_model.osgt") + ".twist(90).deform", options.get())
            .valid());
    for (const char* option : {"DeformResolution=", "DeformMode=", "DeformBake", "DeformSmooth",
                               "DeformBorder=", "DeformStrength="})
        EXPECT_TRUE(notes.contains(option)) << option << ": " << notes.text();
    EXPECT_FALSE(notes.contains("twist(angle")) << "the kinds are not options: " << notes.text();
}

// DeformBorder and DeformStrength: the grid's border rule (the B-spline fit follows it: the
// spline passes through the bend at the lattice under each rule) and the node's strength (the
// map (1 - s) id + s f, against the same spec read at full strength).
TEST_F(DeformLoader, BorderAndStrengthOptionsSetTheNode)
{
    const std::string spec = perTest("deform_model.osgt") + ".bend(120,x).deform";
    const char* rules[3] = {"LINEAR", "CLAMPED", "ZERO"};
    for (int r = 0; r < 3; ++r)
    {
        const std::string base =
            std::string("DeformResolution=6,2,2 DeformSmooth DeformBorder=") + rules[r];
        osg::ref_ptr<osgDB::Options> full = new osgDB::Options(base);
        osg::ref_ptr<osgDB::Options> half = new osgDB::Options(base + " DeformStrength=0.25");
        osg::ref_ptr<osg::Node> a = osgDB::readRefNodeFile(spec, full.get());
        osg::ref_ptr<osg::Node> b = osgDB::readRefNodeFile(spec, half.get());
        auto* ga = dynamic_cast<DeformationGrid*>(a.get());
        auto* gb = dynamic_cast<DeformationGrid*>(b.get());
        ASSERT_TRUE(ga && gb) << rules[r];
        EXPECT_EQ(int(ga->getBorderRule()), r);
        EXPECT_EQ(int(gb->getBorderRule()), r);
        EXPECT_EQ(ga->getStrength(), 1.0);
        EXPECT_EQ(gb->getStrength(), 0.25);
        EXPECT_FALSE(ga->isLinear());
        const osg::BoundingBoxd d = ga->getDomain();
        // The fit: at every lattice point the grid is the analytic bend (sampled by the loader
        // itself at the lattice of the same domain, so compare two rules' grids there: equal).
        osg::ref_ptr<osgDB::Options> linear =
            new osgDB::Options("DeformResolution=6,2,2 DeformSmooth=CATMULL_ROM");
        osg::ref_ptr<osg::Node> c = osgDB::readRefNodeFile(spec, linear.get());
        auto* samples = dynamic_cast<DeformationGrid*>(c.get()); // the samples themselves
        ASSERT_TRUE(samples);
        for (int k = 0; k <= 2; ++k)
            for (int j = 0; j <= 2; ++j)
                for (int i = 0; i <= 6; ++i)
                {
                    const osg::Vec3d q(d.xMin() + (d.xMax() - d.xMin()) * i / 6.0,
                                       d.yMin() + (d.yMax() - d.yMin()) * j / 2.0,
                                       d.zMin() + (d.zMax() - d.zMin()) * k / 2.0);
                    EXPECT_LE((ga->deform(q) - samples->getControlPoint(i, j, k)).length(), 1e-9)
                        << rules[r];
                }
        for (int n = 0; n <= 20; ++n)
        {
            const osg::Vec3d q(d.xMin() + (d.xMax() - d.xMin()) * (n / 10.0 - 0.5), d.center().y(),
                               d.yMax());
            const osg::Vec3d expected = q * 0.75 + ga->deform(q) * 0.25;
            EXPECT_LE((gb->deform(q) - expected).length(), 1e-9) << rules[r];
        }
    }
    for (const char* bad :
         {"DeformBorder=MIRROR", "DeformBorder=", "DeformStrength=1.5", "DeformStrength=-0.1",
          "DeformStrength=nan", "DeformStrength=0.5x", "DeformStrength="})
    {
        osg::ref_ptr<osgDB::Options> options = new osgDB::Options(bad);
        NotifyCapture notes;
        EXPECT_FALSE(osgDB::readRefNodeFile(spec, options.get()).valid()) << bad;
        const std::string word = std::string(bad).substr(0, std::string(bad).find('='));
        EXPECT_TRUE(notes.contains(word + " '")) << bad << ": " << notes.text();
    }
}

TEST_F(DeformLoader, OptionsOfOtherReadersPassThrough)
{
    // Not ours (no "Deform" prefix): for the model's reader, which ignores what it does not know.
    osg::ref_ptr<osgDB::Options> options =
        new osgDB::Options("noTriStripPolygons DeformResolution=3,3,3");
    osg::ref_ptr<osg::Node> node =
        osgDB::readRefNodeFile(perTest("deform_model.osgt") + ".twist(90).deform", options.get());
    ASSERT_TRUE(node.valid());
    auto* grid = dynamic_cast<osgTrilinear::DeformationGrid*>(node.get());
    ASSERT_NE(grid, nullptr);
    EXPECT_EQ(grid->getResolution(), osg::Vec3i(3, 3, 3));
}

TEST_F(DeformLoader, ModelWithoutGeometryFails)
{
    osg::ref_ptr<osg::Group> empty = new osg::Group;
    ASSERT_TRUE(osgDB::writeNodeFile(*empty, perTest("deform_empty.osgt")));
    NotifyCapture notes;
    EXPECT_FALSE(
        osgDB::readRefNodeFile(perTest("deform_empty.osgt") + ".twist(90).deform").valid());
    EXPECT_TRUE(notes.contains("has no geometry")) << notes.text();
}
