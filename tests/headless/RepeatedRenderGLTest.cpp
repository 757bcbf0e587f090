// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Rendering the same scene again, in a new HeadlessViewer (a new context) or through
// renderToImage() called twice, gives the same picture, textures included. OSG's loaders set
// Texture::setUnRefImageDataAfterApply(true): after the first context has uploaded a texture,
// its image is gone, and the next context would draw the texture empty.

#include <osgTrilinear/headless/Headless>

#include "support/ImageCompare.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Texture2D>

#include <gtest/gtest.h>

using namespace osgTrilinear;
using testsupport::pixelAt;

namespace
{

// The texels of a 2 x 2 checker, bottom row first, as osg::Image holds them.
const osg::Vec4ub Texels[4] = {osg::Vec4ub(255, 0, 0, 255), osg::Vec4ub(0, 255, 0, 255),
                               osg::Vec4ub(0, 0, 255, 255), osg::Vec4ub(255, 255, 0, 255)};

// A unit square filling the view, textured (nearest texel, no lighting) as OSG's loaders leave
// their textures: image data dropped once applied.
osg::ref_ptr<osg::Node> createTexturedSquare()
{
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(2, 2, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int t = 0; t < 4; ++t)
        for (int c = 0; c < 4; ++c)
            image->data()[4 * t + c] = Texels[t][c];
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D(image.get());
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    texture->setUnRefImageDataAfterApply(true);

    osg::ref_ptr<osg::Geometry> square = osg::createTexturedQuadGeometry(
        osg::Vec3(-1.0f, -1.0f, 0.0f), osg::Vec3(2.0f, 0.0f, 0.0f), osg::Vec3(0.0f, 2.0f, 0.0f));
    osg::StateSet* state = square->getOrCreateStateSet();
    state->setTextureAttributeAndModes(0, texture.get());
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(square.get());
    return geode;
}

RenderOptions squareView()
{
    RenderOptions options;
    options.width = 64;
    options.height = 64;
    options.projectionMatrix = osg::Matrixd::ortho(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
    options.viewMatrix = osg::Matrixd();
    options.computeNearFar = false;
    return options;
}

// Each quarter of the picture shows its texel.
::testing::AssertionResult showsTheChecker(const osg::Image* image)
{
    if (!image)
        return ::testing::AssertionFailure() << "no image";
    const int at[4][2] = {{16, 16}, {48, 16}, {16, 48}, {48, 48}};
    for (int t = 0; t < 4; ++t)
    {
        const osg::Vec4ub p = pixelAt(*image, at[t][0], at[t][1]);
        if (p != Texels[t])
            return ::testing::AssertionFailure() << "texel " << t << " drawn as (" << int(p.r())
                                                 << ", " << int(p.g()) << ", " << int(p.b()) << ")";
    }
    return ::testing::AssertionSuccess();
}

} // namespace

TEST(RepeatedRenderGLTest, RenderToImageTwiceDrawsTheTextureTwice)
{
    osg::ref_ptr<osg::Node> scene = createTexturedSquare();
    osg::ref_ptr<osg::Image> first = renderToImage(scene.get(), squareView());
    osg::ref_ptr<osg::Image> second = renderToImage(scene.get(), squareView());
    EXPECT_TRUE(showsTheChecker(first.get())) << "first picture";
    EXPECT_TRUE(showsTheChecker(second.get())) << "second picture";
    ASSERT_TRUE(first.valid() && second.valid());
    EXPECT_TRUE(testsupport::imagesMatch(*first, *second, 0, 0.0, "second"));
}

TEST(RepeatedRenderGLTest, NewViewerOnARenderedSceneDrawsTheSamePicture)
{
    osg::ref_ptr<osg::Node> scene = createTexturedSquare();
    osg::ref_ptr<osg::Image> first;
    {
        osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(squareView());
        ASSERT_TRUE(viewer->valid());
        viewer->setSceneData(scene.get());
        first = viewer->renderFrame().color;
        // The same viewer again: its context still holds the texture.
        osg::ref_ptr<osg::Image> again = viewer->renderFrame().color;
        ASSERT_TRUE(first.valid() && again.valid());
        EXPECT_TRUE(testsupport::imagesMatch(*first, *again, 0, 0.0, "again"));
    }
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(squareView());
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(scene.get());
    osg::ref_ptr<osg::Image> second = viewer->renderFrame().color;
    EXPECT_TRUE(showsTheChecker(first.get())) << "first viewer";
    EXPECT_TRUE(showsTheChecker(second.get())) << "second viewer";
}
