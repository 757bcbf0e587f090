// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The headless pictures of osgtrilinear_edit (issue 22): --view puts the camera on the side it
// names (the cage's points where that camera projects the control points), and the model stays
// visible under its cage: a twist seen down its axis, whose lattice lines cover the whole model,
// shows the model's pixels as the picture without the cage has them.
#include "EditToolTestUtil.h"

#include <nodes/NodeTestUtil.h>

#include <osgTrilinear/headless/Headless>

using namespace plugintest;
using namespace osgTrilinear;

namespace
{

osg::ref_ptr<osg::Image> picture(const std::string& model, const std::string& options,
                                 const std::string& png)
{
    std::string output;
    const int rc =
        edittest::runTool("'" + model + "' " + options + " --headless '" + png + "'", output);
    EXPECT_EQ(rc, 0) << output;
    return osgDB::readRefImageFile(png);
}

bool samePixel(const osg::Image& a, const osg::Image& b, int x, int y)
{
    const unsigned char *p = a.data(x, y), *q = b.data(x, y);
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
}

// RenderOptions' clear colour, as the PNG stores it.
bool isBackground(const osg::Image& image, int x, int y)
{
    const osg::Vec4 c = RenderOptions().clearColor;
    const unsigned char* p = image.data(x, y);
    return std::abs(p[0] - c.r() * 255.0f) < 1.5f && std::abs(p[1] - c.g() * 255.0f) < 1.5f &&
           std::abs(p[2] - c.b() * 255.0f) < 1.5f;
}

} // namespace

TEST(EditView, TheModelStaysVisibleUnderItsCage)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Geode> bar = makeBoxGeode(osg::Vec3(1.0f, 4.0f, 1.0f), 4);
    ASSERT_TRUE(osgDB::writeNodeFile(*bar, perTest("bar.osgt")));
    const std::string common = "--twist 90,y --view y --size 320 240";
    osg::ref_ptr<osg::Image> on = picture(perTest("bar.osgt"), common, perTest("on.png"));
    osg::ref_ptr<osg::Image> off =
        picture(perTest("bar.osgt"), common + " --cage off", perTest("off.png"));
    osg::ref_ptr<osg::Image> only =
        picture(perTest("bar.osgt"), common + " --cage only", perTest("only.png"));
    ASSERT_TRUE(on && off && only);

    // The model's pixels: where the picture without cage is not the empty scene's. The bar seen
    // down its axis covers the centre of the picture.
    int model = 0, kept = 0, gone = 0, cageInOff = 0;
    for (int y = 0; y < off->t(); ++y)
        for (int x = 0; x < off->s(); ++x)
        {
            int n = 0;
            edittest::cagePointNear(*off, osg::Vec2d(x + 0.5, y + 0.5), n);
            cageInOff += n;
            if (isBackground(*off, x, y))
                continue;
            ++model;
            kept += samePixel(*on, *off, x, y);
            gone += !samePixel(*only, *off, x, y);
        }
    EXPECT_FALSE(isBackground(*off, 160, 120));
    EXPECT_GT(model, 320 * 240 / 20);
    EXPECT_EQ(cageInOff, 0);
    // With the cage: the model's pixels as without it but where the cage's near face (5 x 5
    // points and 10 lines of the 4 x 4 cells across the bar) lies on it; the 32 layers of cells
    // behind it are hidden.
    EXPECT_GT(kept, model / 2) << kept << " of " << model;
    // The cage alone: the model's pixels are gone.
    EXPECT_GT(gone, model * 9 / 10) << gone << " of " << model;
    int points = 0;
    edittest::cagePointNear(*only, osg::Vec2d(160.0, 120.0), points); // the twist axis' points
    EXPECT_GT(points, 0);
}

// The cage of a 1x1x1 lattice (its points are the box's corners, one moved inwards so that no
// mirrored view matches) seen from each side: the eye on that side at osgviewer's home distance,
// looking at the centre; z up, y up from z. The rest box frames the scene.
TEST(EditView, ViewsPutTheEyeOnTheNamedSide)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(osg::Vec3(2.0f, 1.5f, 1.0f), 2);
    ASSERT_TRUE(osgDB::writeNodeFile(*box, perTest("box.osgt")));
    const int w = 128, h = 96;
    const osg::Matrixd projection = osg::Matrixd::perspective(30.0, double(w) / h, 1.0, 100.0);
    osg::ref_ptr<osg::Group> scene = new osg::Group;
    scene->addChild(box.get());
    const osg::BoundingSphere bound = scene->getBound();
    const osg::Vec3d c = bound.center();
    // osgviewer's home distance: its eye lies on -y of the centre.
    const double d = (osg::Vec3d() * osg::Matrixd::inverse(
                                         HeadlessViewer::computeHomeViewMatrix(bound, projection)) -
                      c)
                         .length();
    ASSERT_GT(d, bound.radius());
    const osg::Vec3d z(0, 0, 1);
    const std::pair<std::string, osg::Matrixd> views[] = {
        {"x", osg::Matrixd::lookAt(c + osg::Vec3d(d, 0, 0), c, z)},
        {"-y", osg::Matrixd::lookAt(c - osg::Vec3d(0, d, 0), c, z)},
        {"-z", osg::Matrixd::lookAt(c - osg::Vec3d(0, 0, d), c, osg::Vec3d(0, 1, 0))},
        {"iso", osg::Matrixd::lookAt(c + osg::Vec3d(1, -1, 1) * (d / std::sqrt(3.0)), c, z)},
    };
    const osg::BoundingBoxd b = edittest::boundOf(box.get());
    for (const auto& v : views)
    {
        osg::ref_ptr<osg::Image> image = picture(
            perTest("box.osgt"),
            "--grid 1 1 1 --move 1,0,0,-0.5,0.3,0.2 --cage only --size 128 96 --view " + v.first,
            perTest(v.first + ".png"));
        ASSERT_TRUE(image);
        for (unsigned int corner = 0; corner < 8; ++corner)
        {
            const osg::Vec3d moved = corner == 1 ? osg::Vec3d(-0.5, 0.3, 0.2) : osg::Vec3d();
            const osg::Vec2d at = edittest::project(nodetest::domainCorner(b, corner) + moved,
                                                    v.second, projection, w, h);
            int count = 0;
            const osg::Vec2d centre = edittest::cagePointNear(*image, at, count);
            ASSERT_GT(count, 4) << v.first << ": no cage point near " << at.x() << "," << at.y()
                                << " (corner " << corner << ")";
            EXPECT_LT((centre - at).length(), 0.75) << v.first << ", corner " << corner;
        }
    }
    std::string output;
    EXPECT_NE(edittest::runTool("'" + perTest("box.osgt") + "' --view up --headless '" +
                                    perTest("up.png") + "'",
                                output),
              0);
    EXPECT_NE(output.find("--view up: expected home, x, -x"), std::string::npos) << output;
}
