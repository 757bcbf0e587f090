// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The scene of examples/osgtrilinear_normals: both normal methods render the bent sheet, the
// images differ, and along scanlines crossing the projected cell borders the tangent-space
// shading jumps where the direct shading is smooth.
#include "NormalsScene.h"

#include "support/ImageCompare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{

const int Width = 320;
const int Height = 240;

using Method = osgTrilinear::DeformationNode::NormalMethod;

struct Render
{
    osg::ref_ptr<osg::Image> image;
    osg::Matrixd worldToWindow; ///< world point -> pixel (x, y from the bottom)
};

Render render(const normals::Scene& scene, const normals::Layout& layout, Method method)
{
    Render result;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(normals::renderOptions(layout, Width, Height));
    if (!viewer->valid())
        return result;
    scene.grid->setNormalMethod(method);
    viewer->setSceneData(scene.root.get());
    result.image = viewer->renderFrame().color;
    const osg::Camera* camera = viewer->getCamera();
    result.worldToWindow = camera->getViewMatrix() * camera->getProjectionMatrix() *
                           camera->getViewport()->computeWindowMatrix();
    return result;
}

double luminance(const osg::Image& image, int x, int y)
{
    const osg::Vec4ub p = testsupport::pixelAt(image, x, y);
    return 0.299 * p.r() + 0.587 * p.g() + 0.114 * p.b();
}

/** Where a scanline crosses a cell border: the jump of the intensity over the border, less the
 *  smooth change expected from the slopes on either side (values 0..255). */
double borderJump(const osg::Image& image, int x, int y)
{
    const int d = 3;
    const double left = luminance(image, x - d, y), right = luminance(image, x + d, y);
    const double slope = 0.5 * (std::abs(left - luminance(image, x - 3 * d, y)) +
                                std::abs(luminance(image, x + 3 * d, y) - right));
    return std::abs(right - left) - slope;
}

struct Jumps
{
    double direct = 0.0, tangent = 0.0; ///< mean border jump of each method
    int samples = 0;
};

} // namespace

TEST(NormalsGLTest, TangentSpaceShowsTheCellBordersDirectDoesNot)
{
    const normals::Layout layout;
    const normals::Scene scene = normals::createScene(layout);
    ASSERT_NE(scene.grid, nullptr);
    EXPECT_FALSE(scene.grid->isLinear());
    const Render direct = render(scene, layout, osgTrilinear::DeformationNode::DIRECT);
    const Render tangent = render(scene, layout, osgTrilinear::DeformationNode::TANGENT_SPACE);
    ASSERT_TRUE(direct.image.valid());
    ASSERT_TRUE(tangent.image.valid());

    // The sheet fills a good part of the frame in both.
    const osg::Vec4ub background = testsupport::toUByte(normals::Background);
    const unsigned int pixels = Width * Height;
    EXPECT_GT(testsupport::countNonBackground(*direct.image, background, 8), pixels / 5);
    EXPECT_GT(testsupport::countNonBackground(*tangent.image, background, 8), pixels / 5);
    // Same geometry, different shading.
    const testsupport::ImageDifference diff =
        testsupport::compareImages(*direct.image, *tangent.image, 16, false);
    ASSERT_TRUE(diff.comparable);
    EXPECT_GT(diff.fractionOverThreshold, 0.05) << "mean difference " << diff.meanAbsDifference;

    // Scanlines through the inner cell borders (those facing the camera), at heights along the
    // sheet: project the deformed border point, compare the jump of the shading there.
    Jumps jumps;
    for (int c = 2; c <= layout.cellsX - 2; ++c)
        for (double v = -0.4; v <= 0.4001; v += 0.1)
        {
            const double y = v * layout.height;
            const double k = 2.0 * osg::PI * layout.ridges / layout.height;
            const osg::Vec3d local(layout.cellBorder(c), y, layout.ripple * std::sin(k * y));
            const osg::Vec3d pixel = scene.grid->deform(local) * direct.worldToWindow;
            const int px = int(std::floor(pixel.x())), py = int(std::floor(pixel.y()));
            ASSERT_GT(px, 10);
            ASSERT_LT(px, Width - 10);
            ASSERT_GT(py, 0);
            ASSERT_LT(py, Height);
            jumps.direct += borderJump(*direct.image, px, py);
            jumps.tangent += borderJump(*tangent.image, px, py);
            ++jumps.samples;
        }
    jumps.direct /= jumps.samples;
    jumps.tangent /= jumps.samples;
    std::printf("mean intensity jump at the cell borders over %d scanlines: direct %.1f, "
                "tangent space %.1f\n",
                jumps.samples, jumps.direct, jumps.tangent);
    EXPECT_GT(jumps.tangent, 12.0);
    EXPECT_LT(jumps.direct, 4.0);
    EXPECT_GT(jumps.tangent, 4.0 * std::max(jumps.direct, 1.0));

    if (::testing::Test::HasFailure())
    {
        testsupport::writeTestImage(*direct.image, "direct");
        testsupport::writeTestImage(*tangent.image, "tangent");
    }
}

TEST(NormalsGLTest, TheBendChangesTheImage)
{
    const normals::Layout layout;
    const normals::Scene scene = normals::createScene(layout);
    const Render bent = render(scene, layout, osgTrilinear::DeformationNode::DIRECT);
    scene.grid->resetToIdentity();
    const Render flat = render(scene, layout, osgTrilinear::DeformationNode::DIRECT);
    ASSERT_TRUE(bent.image.valid());
    ASSERT_TRUE(flat.image.valid());
    EXPECT_GT(testsupport::compareImages(*flat.image, *bent.image, 32, false).fractionOverThreshold,
              0.05);
}
