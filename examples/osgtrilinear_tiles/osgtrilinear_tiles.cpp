// The paper's Figure 9: a geometric tile (a floor, a column and the arches that join it to its
// neighbours) repeated around a torus. Each copy is the same geometry under its own
// DeformationGrid, sampled from the torus wrap of the tile's place in the flat layout:
// neighbouring tiles share the control points of their common face and join seamlessly. With one
// linear transform per tile instead, the tiles stay flat and gaps open between them.
//
//   osgtrilinear_tiles                      interactive ('t' switches linear / trilinear)
//   osgtrilinear_tiles --headless <folder>  writes figure9_tiles.png, figure9_tiles_linear.png
//   --size WxH                              image or window size (default 800x600)
#include "TilesScene.h"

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
#include <utility>

namespace
{

int renderHeadless(const tiles::Scene& scene, const std::string& folder, int width, int height)
{
    const osgTrilinear::RenderOptions options =
        tiles::renderOptions(tiles::Layout(), width, height);
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "osgtrilinear_tiles: cannot create %s\n", folder.c_str());
        return 1;
    }
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
        return 1;
    const std::pair<const char*, osg::Node*> variants[] = {
        {"figure9_tiles.png", scene.trilinear.get()},
        {"figure9_tiles_linear.png", scene.linear.get()}};
    for (const auto& [name, node] : variants)
    {
        const auto start = std::chrono::steady_clock::now();
        viewer->setSceneData(node);
        const osgTrilinear::FrameCapture frame = viewer->renderFrame();
        const std::string path = folder + "/" + name;
        if (!frame.drawn || !frame.color.valid() ||
            !osgTrilinear::writePNG(frame.color.get(), path))
        {
            std::fprintf(stderr, "osgtrilinear_tiles: could not render %s\n", path.c_str());
            return 1;
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::printf("wrote %s (%dx%d, %.0f ms)\n", path.c_str(), width, height, ms);
    }
    return 0;
}

/** 't' switches between the linear and the trilinear variant. */
class SwitchHandler : public osgGA::GUIEventHandler
{
public:
    explicit SwitchHandler(osg::Switch* variants) : _variants(variants) {}

    bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override
    {
        if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN || ea.getKey() != 't')
            return false;
        const bool linear = !_variants->getValue(0);
        _variants->setSingleChildOn(linear ? 0 : 1);
        std::printf("%s\n", linear ? "linear: one MatrixTransform per tile"
                                   : "trilinear: one DeformationGrid per tile");
        return true;
    }

    void getUsage(osg::ApplicationUsage& usage) const override
    {
        usage.addKeyboardMouseBinding("t", "Switch linear transforms / deformation grid");
    }

private:
    osg::ref_ptr<osg::Switch> _variants;
};

int runInteractive(const tiles::Scene& scene, int width, int height)
{
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(scene.linear.get(), false);
    variants->addChild(scene.trilinear.get(), true);

    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, width, height);
    viewer.getCamera()->setClearColor(tiles::Background);
    viewer.getCamera()->setProjectionMatrixAsPerspective(tiles::Fovy, double(width) / height, 1.0,
                                                         1000.0);
    osg::Vec3d eye, centre, up;
    tiles::computeView(tiles::Layout(), tiles::Fovy, double(width) / height, eye, centre, up);
    osg::ref_ptr<osgGA::TrackballManipulator> manipulator = new osgGA::TrackballManipulator;
    manipulator->setHomePosition(eye, centre, up);
    viewer.setCameraManipulator(manipulator.get());
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.addEventHandler(new osgViewer::HelpHandler);
    viewer.addEventHandler(new SwitchHandler(variants.get()));
    viewer.setSceneData(variants.get());
    std::printf("trilinear: one DeformationGrid per tile ('t' switches, 's' stats)\n");
    return viewer.run();
}

} // namespace

int main(int argc, char** argv)
{
    std::string folder;
    bool headless = false;
    int width = 800, height = 600;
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
        else
        {
            std::fprintf(stderr, "usage: %s [--headless <folder>] [--size WxH]\n", argv[0]);
            return 2;
        }
    }

    const tiles::Scene scene = tiles::createScene();
    if (headless)
        return renderHeadless(scene, folder, width, height);
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_tiles: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(scene, width, height);
}
