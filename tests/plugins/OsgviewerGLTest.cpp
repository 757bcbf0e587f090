// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// OpenSceneGraph's own osgviewer shows a scene file written by the nodekit deformed, with no
// application code: osgviewer runs under Xvfb (OSG_RUN_FRAME_COUNT ends it), the Xvfb screen is
// captured while it runs (Xvfb -fbdir keeps the screen in an XWD file, copied by a script), and
// the captured window is compared with the nodekit's own headless render of the same file,
// read through osgDB with the same plugin. xvfb-run or osgviewer missing is a failure.

#include "PluginTestUtil.h"

#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/lattice/UpdateLattice>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>

#include <osgAnimation/Channel>
#include <osgDB/FileNameUtils>
#include <osgDB/FileUtils>

#include <cstdint>

using namespace plugintest;
namespace math = osgTrilinear::math;

namespace
{

constexpr int Width = 320, Height = 240;

// The scene: a subdivided box twisted by 120 degrees about z, seen from osgviewer's home.
osg::ref_ptr<osg::Node> makeScene(bool deformed)
{
    const osg::Vec3 size(1.0f, 1.0f, 3.0f);
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(size, 12);
    if (!deformed)
        return box;
    const math::Box domain(math::Vec3(0.0), math::Vec3(size.x(), size.y(), size.z()));
    math::Grid grid;
    EXPECT_TRUE(math::Grid::sample(math::IVec3(4, 4, 24), domain,
                                   math::twist(domain, math::Axis::Z, 120.0 * 3.14159265 / 180.0),
                                   grid));
    osg::ref_ptr<osgTrilinear::DeformationGrid> node = new osgTrilinear::DeformationGrid;
    node->setGrid(grid);
    node->addChild(box.get());
    return node;
}

std::uint32_t be32(const std::string& d, std::size_t at)
{
    const auto* p = reinterpret_cast<const unsigned char*>(d.data() + at);
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

int maskShift(std::uint32_t mask)
{
    int s = 0;
    while (mask && !(mask & 1u))
    {
        mask >>= 1;
        ++s;
    }
    return s;
}

// The window rectangle (0, 0, Width, Height) of an XWD screen dump (32 bits per pixel, as
// Xvfb's 24-bit screen has it) as an RGBA image, bottom row first like OSG's.
osg::ref_ptr<osg::Image> readXwdWindow(const std::string& path)
{
    const std::string d = readText(path);
    if (d.size() < 100)
        return nullptr;
    const std::uint32_t headerSize = be32(d, 0), format = be32(d, 8), width = be32(d, 16),
                        height = be32(d, 20), byteOrder = be32(d, 28), bpp = be32(d, 44),
                        bytesPerLine = be32(d, 48), redMask = be32(d, 56), greenMask = be32(d, 60),
                        blueMask = be32(d, 64), ncolors = be32(d, 76);
    if (format != 2 || bpp != 32 || width < Width || height < Height)
        return nullptr;
    const std::size_t data = std::size_t(headerSize) + std::size_t(ncolors) * 12;
    if (d.size() < data + std::size_t(bytesPerLine) * height)
        return nullptr;
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(Width, Height, 1, GL_RGBA, GL_UNSIGNED_BYTE);
    for (int y = 0; y < Height; ++y)
        for (int x = 0; x < Width; ++x)
        {
            const auto* p = reinterpret_cast<const unsigned char*>(
                d.data() + data + std::size_t(y) * bytesPerLine + std::size_t(x) * 4);
            const std::uint32_t v =
                byteOrder == 0
                    ? (std::uint32_t(p[3]) << 24 | std::uint32_t(p[2]) << 16 |
                       std::uint32_t(p[1]) << 8 | p[0])
                    : be32(d, std::size_t(p - reinterpret_cast<const unsigned char*>(d.data())));
            unsigned char* out = image->data(x, Height - 1 - y);
            out[0] = (v & redMask) >> maskShift(redMask);
            out[1] = (v & greenMask) >> maskShift(greenMask);
            out[2] = (v & blueMask) >> maskShift(blueMask);
            out[3] = 255;
        }
    return image;
}

osgTrilinear::RenderOptions viewerLikeOptions()
{
    osgTrilinear::RenderOptions options;
    options.width = Width;
    options.height = Height;
    return options; // fovy 30, OSG's clear colour, headlight, home view: as osgviewer
}

// Runs osgviewer on file under Xvfb and returns the screen copy that matches reference best
// (null on failure, with what went wrong in output).
osg::ref_ptr<osg::Image> osgviewerShot(const std::string& file, const osg::Image& reference,
                                       std::string& output)
{
    // osgviewer under Xvfb; the script copies the screen every 0.1 s while osgviewer runs.
    const std::string fbdir = osgDB::getCurrentWorkingDirectory() + "/" + perTest("viewer_fb");
    const std::string shots = osgDB::getCurrentWorkingDirectory() + "/" + perTest("viewer_shots");
    const std::string script = perTest("viewer_capture.sh");
    if (std::system(
            ("rm -rf '" + fbdir + "' '" + shots + "' && mkdir -p '" + fbdir + "' '" + shots + "'")
                .c_str()) != 0)
        return nullptr;
    writeText(script,
              "#!/bin/sh\n"
              "# $1: Xvfb's -fbdir, $2: where the shots go\n"
              "osgviewer --window 0 0 " +
                  std::to_string(Width) + " " + std::to_string(Height) + " '" + file +
                  "' &\n"
                  "pid=$!\n"
                  "i=0\n"
                  "while kill -0 $pid 2>/dev/null; do\n"
                  "    sleep 0.1\n"
                  "    cp \"$1/Xvfb_screen0\" \"$2/shot_$i.xwd\" 2>/dev/null && i=$((i+1))\n"
                  "done\n"
                  "wait $pid\n"
                  "rc=$?\n"
                  "echo \"osgviewer exit status $rc, $i screen copies\"\n"
                  "exit $rc\n");
    const int rc = run(toolEnvironment() +
                           "OSG_RUN_FRAME_COUNT=90 OSG_RUN_MAX_FRAME_RATE=30 xvfb-run -a -s "
                           "\"-screen 0 640x480x24 -fbdir " +
                           fbdir + "\" sh " + script + " '" + fbdir + "' '" + shots + "'",
                       output);
    if (rc != 0 || output.find("Unsupported wrapper class") != std::string::npos)
        return nullptr;

    // The copy that matches the reference best (the first ones may predate the window, the
    // last ones its closing).
    osg::ref_ptr<osg::Image> best;
    double bestFraction = 2.0;
    int copies = 0;
    for (int i = 0;; ++i)
    {
        const std::string path = shots + "/shot_" + std::to_string(i) + ".xwd";
        if (!osgDB::fileExists(path))
            break;
        ++copies;
        osg::ref_ptr<osg::Image> shot = readXwdWindow(path);
        if (!shot)
            continue;
        const testsupport::ImageDifference diff =
            testsupport::compareImages(reference, *shot, 24, false);
        if (diff.comparable && diff.fractionOverThreshold < bestFraction)
        {
            bestFraction = diff.fractionOverThreshold;
            best = shot;
        }
    }
    output += std::to_string(copies) +
              " screen copies; best: " + std::to_string(bestFraction * 100.0) +
              "% of the pixels differ from the headless render by more than 24\n";
    return best;
}

// What osgviewer shows: like the headless render of the file, not like the undeformed box.
void expectDeformedShot(const osg::Image& best, const osg::Image& reference,
                        const osg::Image& undeformed)
{
    EXPECT_TRUE(testsupport::imagesMatch(reference, best, 24, 0.01, "osgviewer_vs_headless"));
    const osg::Vec4ub background = testsupport::toUByte(osg::Vec4(0.2f, 0.2f, 0.4f, 1.0f));
    EXPECT_GT(testsupport::countNonBackground(best, background, 8), 5000u);
    const testsupport::ImageDifference plain =
        testsupport::compareImages(undeformed, best, 24, false);
    EXPECT_GT(plain.fractionOverThreshold, 0.03)
        << "the osgviewer image looks like the undeformed box";
}

} // namespace

TEST(OsgviewerGLTest, ShowsTheDeformedSceneOfAWrittenFile)
{
    usePluginsOfThisBuild();
    ASSERT_TRUE(onPath("xvfb-run")) << "xvfb-run (package xvfb) is not installed";
    ASSERT_TRUE(onPath("osgviewer")) << "osgviewer (package openscenegraph) is not installed";

    ASSERT_TRUE(osgDB::writeNodeFile(*makeScene(true), "viewer_scene.osgt"));

    // The nodekit's own render of the file, through the same plugin.
    osg::ref_ptr<osg::Node> loaded = osgDB::readRefNodeFile("viewer_scene.osgt");
    ASSERT_TRUE(dynamic_cast<osgTrilinear::DeformationGrid*>(loaded.get()));
    osg::ref_ptr<osg::Image> reference =
        osgTrilinear::renderToImage(loaded.get(), viewerLikeOptions());
    ASSERT_TRUE(reference.valid());
    osg::ref_ptr<osg::Image> undeformed =
        osgTrilinear::renderToImage(makeScene(false).get(), viewerLikeOptions());
    ASSERT_TRUE(undeformed.valid());
    testsupport::writeTestImage(*reference, "headless");

    std::string output;
    osg::ref_ptr<osg::Image> best = osgviewerShot("viewer_scene.osgt", *reference, output);
    std::cout << output;
    ASSERT_TRUE(best.valid()) << "no readable screen copy\n" << output;
    testsupport::writeTestImage(*best, "osgviewer");
    expectDeformedShot(*best, *reference, *undeformed);
}

// osgviewer plays a keyframed lattice: the twist is a pose of an UpdateLattice whose weight
// channel holds 1 from t = 0 on, played by a PlayingAnimationManager (nothing calls
// playAnimation); the lattice at rest is the identity, so an unplayed file shows the plain box.
TEST(OsgviewerGLTest, PlaysAKeyframedLattice)
{
    usePluginsOfThisBuild();
    ASSERT_TRUE(onPath("xvfb-run")) << "xvfb-run (package xvfb) is not installed";
    ASSERT_TRUE(onPath("osgviewer")) << "osgviewer (package openscenegraph) is not installed";
    osg::ref_ptr<osgTrilinear::DeformationGrid> twisted =
        dynamic_cast<osgTrilinear::DeformationGrid*>(makeScene(true).get());
    ASSERT_TRUE(twisted);
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid(*twisted);
    grid->resetToIdentity();
    osg::ref_ptr<osgTrilinear::UpdateLattice> cb = new osgTrilinear::UpdateLattice("lattice");
    cb->addPose("twist", twisted->getControlPoints());
    grid->setUpdateCallback(cb.get());
    osg::ref_ptr<osgAnimation::FloatLinearChannel> channel = new osgAnimation::FloatLinearChannel;
    channel->setName("twist");
    channel->setTargetName("lattice");
    auto* keys = channel->getOrCreateSampler()->getOrCreateKeyframeContainer();
    keys->push_back(osgAnimation::FloatKeyframe(0.0, 1.0f));
    keys->push_back(osgAnimation::FloatKeyframe(1000.0, 1.0f));
    osg::ref_ptr<osgAnimation::Animation> animation = new osgAnimation::Animation;
    animation->addChannel(channel.get());
    osg::ref_ptr<osgTrilinear::PlayingAnimationManager> manager =
        new osgTrilinear::PlayingAnimationManager;
    manager->registerAnimation(animation.get());
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(grid.get());
    root->setUpdateCallback(manager.get());
    ASSERT_TRUE(osgDB::writeNodeFile(*root, perTest("keyed.osgt")));

    // osgviewer's home comes from the bound of the first frame, the lattice at rest: the box's.
    osgTrilinear::RenderOptions options = viewerLikeOptions();
    options.viewMatrix = osgTrilinear::HeadlessViewer::computeHomeViewMatrix(
        makeScene(false)->getBound(),
        osg::Matrixd::perspective(options.fovy, double(Width) / Height, 1.0, 100.0));
    osg::ref_ptr<osg::Image> reference = osgTrilinear::renderToImage(twisted.get(), options);
    osg::ref_ptr<osg::Image> undeformed =
        osgTrilinear::renderToImage(makeScene(false).get(), options);
    ASSERT_TRUE(reference.valid() && undeformed.valid());
    std::string output;
    osg::ref_ptr<osg::Image> best = osgviewerShot(perTest("keyed.osgt"), *reference, output);
    std::cout << output;
    ASSERT_TRUE(best.valid()) << "no readable screen copy\n" << output;
    testsupport::writeTestImage(*best, "osgviewer_keyed");
    expectDeformedShot(*best, *reference, *undeformed);
}
