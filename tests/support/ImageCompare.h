// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#pragma once

// Image comparison for the GL tests: RGBA8 (or RGB8) osg::Image, bottom row first.

#include <osg/Image>
#include <osg/Vec4ub>

#include <gtest/gtest.h>

#include <string>

namespace testsupport
{

/** How two images differ, channel by channel (values 0..255). */
struct ImageDifference
{
    bool comparable = false;              ///< same size and an 8-bit RGB(A) format
    int maxChannelDifference = 0;         ///< largest |a - b| over all pixels and channels
    unsigned int pixelsOverThreshold = 0; ///< pixels with a channel differing by > threshold
    double fractionOverThreshold = 0.0;   ///< pixelsOverThreshold / pixel count
    double meanAbsDifference = 0.0;       ///< mean |a - b| over all pixels and channels
};

/** An inclusive pixel rectangle; empty when xMax < xMin. */
struct PixelRect
{
    int xMin = 0, yMin = 0, xMax = -1, yMax = -1;
    bool empty() const { return xMax < xMin || yMax < yMin; }
    int width() const { return empty() ? 0 : xMax - xMin + 1; }
    int height() const { return empty() ? 0 : yMax - yMin + 1; }
};

/** The pixel at (x, y) (y from the bottom) as RGBA; alpha 255 for RGB images. */
osg::Vec4ub pixelAt(const osg::Image& image, int x, int y);

/** A colour in [0,1] as 8-bit channels, rounded like GL does. */
osg::Vec4ub toUByte(const osg::Vec4& color);

/** Compares a and b; threshold is the per-channel difference that counts a pixel as different.
 *  compareAlpha false ignores the alpha channel. */
ImageDifference compareImages(const osg::Image& a, const osg::Image& b, int threshold = 0,
                              bool compareAlpha = true);

/** Pixels whose RGB differs from background by more than tolerance in some channel. */
unsigned int countNonBackground(const osg::Image& image, const osg::Vec4ub& background,
                                int tolerance = 0);

/** The bounding rectangle of the pixels countNonBackground() counts. */
PixelRect nonBackgroundBounds(const osg::Image& image, const osg::Vec4ub& background,
                              int tolerance = 0);

/** An RGBA8 image of |a - b| per channel (alpha 255), scaled by gain; null if not comparable. */
osg::ref_ptr<osg::Image> differenceImage(const osg::Image& a, const osg::Image& b, int gain = 8);

/** A file name for test output in the working folder: "<Suite>_<Test>_<name>.png", from the
 *  running GoogleTest test (parameterised names with '/' made safe). */
std::string testOutputPath(const std::string& name);

/** Asserts that actual matches expected: no channel differs by more than maxChannelDifference,
 *  except at most maxFractionOver of the pixels. On failure writes <name>_expected.png,
 *  <name>_actual.png and <name>_diff.png into the working folder and says so. */
::testing::AssertionResult imagesMatch(const osg::Image& expected, const osg::Image& actual,
                                       int maxChannelDifference, double maxFractionOver = 0.0,
                                       const std::string& name = "image");

/** Writes image as <testOutputPath(name)>; returns the path, or "" on failure. */
std::string writeTestImage(const osg::Image& image, const std::string& name);

} // namespace testsupport
