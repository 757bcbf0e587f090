// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "support/ImageCompare.h"

#include <osgDB/Registry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace testsupport
{

namespace
{

int channelsOf(const osg::Image& image)
{
    if (image.getDataType() != GL_UNSIGNED_BYTE)
        return 0;
    switch (image.getPixelFormat())
    {
    case GL_RGBA:
        return 4;
    case GL_RGB:
        return 3;
    default:
        return 0;
    }
}

bool differs(const osg::Vec4ub& p, const osg::Vec4ub& q, int tolerance)
{
    for (int c = 0; c < 3; ++c)
        if (std::abs(int(p[c]) - int(q[c])) > tolerance)
            return true;
    return false;
}

bool writePNG(const osg::Image& image, const std::string& path)
{
    osgDB::ReaderWriter* png = osgDB::Registry::instance()->getReaderWriterForExtension("png");
    return png && png->writeImage(image, path).success();
}

} // namespace

osg::Vec4ub pixelAt(const osg::Image& image, int x, int y)
{
    const int n = channelsOf(image);
    if (n == 0 || x < 0 || y < 0 || x >= image.s() || y >= image.t())
        return osg::Vec4ub(0, 0, 0, 0);
    const unsigned char* p = image.data(x, y);
    return osg::Vec4ub(p[0], p[1], p[2], n == 4 ? p[3] : 255);
}

osg::Vec4ub toUByte(const osg::Vec4& color)
{
    osg::Vec4ub result;
    for (int c = 0; c < 4; ++c)
        result[c] = (unsigned char)(std::lround(std::clamp(color[c], 0.0f, 1.0f) * 255.0f));
    return result;
}

ImageDifference compareImages(const osg::Image& a, const osg::Image& b, int threshold,
                              bool compareAlpha)
{
    ImageDifference d;
    if (channelsOf(a) == 0 || channelsOf(b) == 0 || a.s() != b.s() || a.t() != b.t() ||
        a.s() == 0 || a.t() == 0)
        return d;
    d.comparable = true;
    const int channels = compareAlpha ? 4 : 3;
    double sum = 0.0;
    for (int y = 0; y < a.t(); ++y)
        for (int x = 0; x < a.s(); ++x)
        {
            const osg::Vec4ub p = pixelAt(a, x, y), q = pixelAt(b, x, y);
            int worst = 0;
            for (int c = 0; c < channels; ++c)
            {
                const int diff = std::abs(int(p[c]) - int(q[c]));
                worst = std::max(worst, diff);
                sum += diff;
            }
            d.maxChannelDifference = std::max(d.maxChannelDifference, worst);
            if (worst > threshold)
                ++d.pixelsOverThreshold;
        }
    const double pixels = double(a.s()) * double(a.t());
    d.fractionOverThreshold = d.pixelsOverThreshold / pixels;
    d.meanAbsDifference = sum / (pixels * channels);
    return d;
}

unsigned int countNonBackground(const osg::Image& image, const osg::Vec4ub& background,
                                int tolerance)
{
    unsigned int count = 0;
    for (int y = 0; y < image.t(); ++y)
        for (int x = 0; x < image.s(); ++x)
            if (differs(pixelAt(image, x, y), background, tolerance))
                ++count;
    return count;
}

PixelRect nonBackgroundBounds(const osg::Image& image, const osg::Vec4ub& background, int tolerance)
{
    PixelRect r;
    r.xMin = image.s();
    r.yMin = image.t();
    for (int y = 0; y < image.t(); ++y)
        for (int x = 0; x < image.s(); ++x)
            if (differs(pixelAt(image, x, y), background, tolerance))
            {
                r.xMin = std::min(r.xMin, x);
                r.xMax = std::max(r.xMax, x);
                r.yMin = std::min(r.yMin, y);
                r.yMax = std::max(r.yMax, y);
            }
    if (r.xMax < 0)
        r = PixelRect();
    return r;
}

osg::ref_ptr<osg::Image> differenceImage(const osg::Image& a, const osg::Image& b, int gain)
{
    if (channelsOf(a) == 0 || channelsOf(b) == 0 || a.s() != b.s() || a.t() != b.t())
        return nullptr;
    osg::ref_ptr<osg::Image> diff = new osg::Image;
    diff->allocateImage(a.s(), a.t(), 1, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int y = 0; y < a.t(); ++y)
        for (int x = 0; x < a.s(); ++x)
        {
            const osg::Vec4ub p = pixelAt(a, x, y), q = pixelAt(b, x, y);
            unsigned char* out = diff->data(x, y);
            for (int c = 0; c < 3; ++c)
                out[c] = (unsigned char)std::min(255, gain * std::abs(int(p[c]) - int(q[c])));
            out[3] = 255;
        }
    return diff;
}

std::string testOutputPath(const std::string& name)
{
    std::string base = "image";
    if (const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info())
        base = std::string(info->test_suite_name()) + "_" + info->name();
    std::string path = base + "_" + name + ".png";
    std::replace_if(
        path.begin(), path.end(),
        [](char c)
        { return !(std::isalnum((unsigned char)c) || c == '_' || c == '.' || c == '-'); },
        '_');
    return path;
}

std::string writeTestImage(const osg::Image& image, const std::string& name)
{
    const std::string path = testOutputPath(name);
    return writePNG(image, path) ? path : std::string();
}

::testing::AssertionResult imagesMatch(const osg::Image& expected, const osg::Image& actual,
                                       int maxChannelDifference, double maxFractionOver,
                                       const std::string& name)
{
    const ImageDifference d = compareImages(expected, actual, maxChannelDifference);
    if (d.comparable && d.fractionOverThreshold <= maxFractionOver)
        return ::testing::AssertionSuccess();

    std::ostringstream message;
    if (!d.comparable)
        message << "images not comparable (" << expected.s() << "x" << expected.t() << " vs "
                << actual.s() << "x" << actual.t() << ", 8-bit RGB(A) needed)";
    else
        message << d.pixelsOverThreshold << " pixels (" << 100.0 * d.fractionOverThreshold
                << "%, allowed " << 100.0 * maxFractionOver << "%) differ by more than "
                << maxChannelDifference << "; max difference " << d.maxChannelDifference
                << ", mean " << d.meanAbsDifference;
    const std::string e = writeTestImage(expected, name + "_expected");
    const std::string a = writeTestImage(actual, name + "_actual");
    message << "; wrote " << e << ", " << a;
    if (osg::ref_ptr<osg::Image> diff = differenceImage(expected, actual))
        message << ", " << writeTestImage(*diff, name + "_diff");
    return ::testing::AssertionFailure() << message.str();
}

} // namespace testsupport
