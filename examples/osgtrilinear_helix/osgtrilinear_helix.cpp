// The paper's Figure 7 (first part): a helix of many small, low-resolution spheres, each under
// its own TrilinearTransform (a tapered, turned cuboid), all below one global DeformationGrid
// that bends the helix. The nodekit composes each sphere's cuboid with the global grid during
// cull, into one grid per sphere evaluated in the vertex shader.
//
//   osgtrilinear_helix                      interactive ('t' switches the global bend on / off)
//   osgtrilinear_helix --headless <folder>  writes figure7_helix.png
//   --size WxH                              image or window size (default 800x600)
//   --count N                               spheres (default 2500)
#include "HelixScene.h"

#include <osgTrilinear/Headless>

#include <osg/Switch>
#include <osgDB/FileUtils>
#include <osgGA/GUIEventHandler>
#include <osgGA/TrackballManipulator>
#include <osgViewer/Viewer>
#include <osgViewer/ViewerEventHandlers>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{

int renderHeadless(const helix::Scene& scene, const helix::Layout& layout,
                   const std::string& folder, int width, int height)
{
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "osgtrilinear_helix: cannot create %s\n", folder.c_str());
        return 1;
    }
    const auto start = std::chrono::steady_clock::now();
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(helix::renderOptions(layout, width, height));
    if (!viewer->valid())
        return 1;
    viewer->setSceneData(scene.root.get());
    const osgTrilinear::FrameCapture frame = viewer->renderFrame();
    const std::string path = folder + "/figure7_helix.png";
    if (!frame.drawn || !frame.color.valid() || !osgTrilinear::writePNG(frame.color.get(), path))
    {
        std::fprintf(stderr, "osgtrilinear_helix: could not render %s\n", path.c_str());
        return 1;
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::printf("wrote %s (%dx%d, %.0f ms)\n", path.c_str(), width, height, ms);
    return 0;
}

/** 't' switches between the bent helix and the same spheres without the global grid. */
class SwitchHandler : public osgGA::GUIEventHandler
{
public:
    explicit SwitchHandler(osg::Switch* variants) : _variants(variants) {}

    bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override
    {
        if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN || ea.getKey() != 't')
            return false;
        const bool bent = !_variants->getValue(0);
        _variants->setSingleChildOn(bent ? 0 : 1);
        std::printf("%s\n", bent ? "global grid: bent" : "no global grid: straight");
        return true;
    }

    void getUsage(osg::ApplicationUsage& usage) const override
    {
        usage.addKeyboardMouseBinding("t", "Switch the global bend on / off");
    }

private:
    osg::ref_ptr<osg::Switch> _variants;
};

int runInteractive(const helix::Scene& scene, const helix::Layout& layout, int width, int height)
{
    // The same sphere transforms on two paths: below the global grid, and without it.
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(scene.root.get(), true);
    variants->addChild(scene.straight.get(), false);

    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, width, height);
    viewer.getCamera()->setClearColor(helix::Background);
    viewer.getCamera()->setProjectionMatrixAsPerspective(helix::Fovy, double(width) / height, 1.0,
                                                         1000.0);
    osg::Vec3d eye, centre, up;
    helix::computeView(layout, helix::Fovy, double(width) / height, eye, centre, up);
    osg::ref_ptr<osgGA::TrackballManipulator> manipulator = new osgGA::TrackballManipulator;
    manipulator->setHomePosition(eye, centre, up);
    viewer.setCameraManipulator(manipulator.get());
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.addEventHandler(new osgViewer::HelpHandler);
    viewer.addEventHandler(new SwitchHandler(variants.get()));
    viewer.setSceneData(variants.get());
    std::printf("global grid: bent ('t' switches, 's' stats)\n");
    return viewer.run();
}

} // namespace

int main(int argc, char** argv)
{
    std::string folder;
    bool headless = false;
    int width = 800, height = 600;
    helix::Layout layout;
    for (int a = 1; a < argc; ++a)
    {
        if (!std::strcmp(argv[a], "--headless") && a + 1 < argc)
        {
            headless = true;
            folder = argv[++a];
        }
        else if (!std::strcmp(argv[a], "--size") && a + 1 < argc &&
                 std::sscanf(argv[++a], "%dx%d", &width, &height) == 2 && width > 0 && height > 0)
        {
        }
        else if (!std::strcmp(argv[a], "--count") && a + 1 < argc &&
                 std::sscanf(argv[++a], "%d", &layout.count) == 1 && layout.count > 0)
        {
        }
        else
        {
            std::fprintf(stderr, "usage: %s [--headless <folder>] [--size WxH] [--count N]\n",
                         argv[0]);
            return 2;
        }
    }

    const helix::Scene scene = helix::createScene(layout);
    std::printf("%d spheres of %d triangles, each under its own TrilinearTransform, below one "
                "%dx%dx%d DeformationGrid\n",
                layout.count, 2 * layout.rings * layout.segments, layout.cells, layout.cells,
                2 * layout.cells);
    if (headless)
        return renderHeadless(scene, layout, folder, width, height);
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_helix: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(scene, layout, width, height);
}
