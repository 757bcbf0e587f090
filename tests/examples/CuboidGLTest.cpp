// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The scenes of examples/osgtrilinear_cuboid: the cuboid (Figure 3) is non-linear, the
// parallelepiped (Figure 4) linear and drawn exactly like the same cube under a MatrixTransform;
// both render and differ from the undeformed cube.
#include "CuboidScene.h"

#include "support/ImageCompare.h"

#include <osg/MatrixTransform>

#include <gtest/gtest.h>

namespace
{

const int Width = 200;
const int Height = 150;

osg::ref_ptr<osg::Image> render(osg::Node* node, const osg::Vec3d corners[8])
{
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(cuboid::renderOptions(corners, Width, Height));
    if (!viewer->valid())
        return nullptr;
    viewer->setSceneData(node);
    return viewer->renderFrame().color;
}

} // namespace

TEST(CuboidGLTest, CornersAndLinearity)
{
    osg::Vec3d corners[8];
    cuboid::cuboidCorners(corners);
    const cuboid::Figure figure3 = cuboid::createFigure(corners);
    EXPECT_FALSE(figure3.transform->isLinear());
    for (int i = 0; i < 8; ++i)
    {
        const osg::Vec3d unit(i & 1, (i >> 1) & 1, (i >> 2) & 1);
        EXPECT_LT((figure3.transform->deform(unit) - corners[i]).length(), 1e-12) << i;
    }
    cuboid::parallelepipedCorners(corners);
    const cuboid::Figure figure4 = cuboid::createFigure(corners);
    EXPECT_TRUE(figure4.transform->isLinear());
    for (int i = 0; i < 8; ++i)
    {
        const osg::Vec3d unit(i & 1, (i >> 1) & 1, (i >> 2) & 1);
        EXPECT_LT((unit * figure4.transform->getLinearMatrix() - corners[i]).length(), 1e-12) << i;
    }
}

TEST(CuboidGLTest, BothFiguresRenderAndDifferFromTheCube)
{
    osg::Vec3d corners[8];
    const osg::Vec4ub background = testsupport::toUByte(cuboid::Background);
    for (int figure = 3; figure <= 4; ++figure)
    {
        SCOPED_TRACE(figure);
        if (figure == 3)
            cuboid::cuboidCorners(corners);
        else
            cuboid::parallelepipedCorners(corners);
        const cuboid::Figure scene = cuboid::createFigure(corners);
        const osg::ref_ptr<osg::Image> warped = render(scene.root.get(), corners);
        ASSERT_TRUE(warped.valid());
        // The figure fills a good part of the frame and lies within it.
        EXPECT_GT(testsupport::countNonBackground(*warped, background, 8), Width * Height / 6);
        const testsupport::PixelRect bounds =
            testsupport::nonBackgroundBounds(*warped, background, 8);
        EXPECT_GT(bounds.xMin, 0);
        EXPECT_GT(bounds.yMin, 0);
        EXPECT_LT(bounds.xMax, Width - 1);
        EXPECT_LT(bounds.yMax, Height - 1);

        // The same cube with the identity corners (the frame stays where the corners are).
        scene.transform->resetToIdentity();
        const osg::ref_ptr<osg::Image> cube = render(scene.root.get(), corners);
        ASSERT_TRUE(cube.valid());
        EXPECT_GT(testsupport::compareImages(*cube, *warped, 32, false).fractionOverThreshold, 0.1);
        if (::testing::Test::HasFailure())
        {
            testsupport::writeTestImage(*warped, "warped" + std::to_string(figure));
            testsupport::writeTestImage(*cube, "cube" + std::to_string(figure));
        }
    }
}

TEST(CuboidGLTest, TheParallelepipedIsAMatrixTransform)
{
    osg::Vec3d corners[8];
    cuboid::parallelepipedCorners(corners);
    const cuboid::Figure figure = cuboid::createFigure(corners);
    ASSERT_TRUE(figure.transform->isLinear());
    const osg::ref_ptr<osg::Image> trilinear = render(figure.root.get(), corners);

    // The transform's place in the scene taken by a MatrixTransform of its matrix.
    osg::ref_ptr<osg::MatrixTransform> matrix =
        new osg::MatrixTransform(figure.transform->getLinearMatrix());
    matrix->addChild(figure.transform->getChild(0));
    figure.root->replaceChild(figure.transform, matrix.get());
    const osg::ref_ptr<osg::Image> linear = render(figure.root.get(), corners);
    ASSERT_TRUE(trilinear.valid());
    ASSERT_TRUE(linear.valid());
    EXPECT_TRUE(testsupport::imagesMatch(*linear, *trilinear, 2, 0.001, "parallelepiped"));
}
