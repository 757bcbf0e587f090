// The paper's Figures 3 and 4: one TrilinearTransform warps all content of its domain (here a
// checkered unit cube) into the cuboid of its eight corners. General corners give a curved,
// non-linear warp evaluated in the vertex shader; corners of a parallelepiped give an affine
// map, and the node takes OpenSceneGraph's ordinary matrix path.
//
//   osgtrilinear_cuboid                      interactive ('t' switches cuboid / parallelepiped)
//   osgtrilinear_cuboid --headless <folder>  writes figure3_cuboid.png,
//                                            figure4_parallelepiped.png
//   --size WxH                               image or window size (default 800x600)
#include "CuboidScene.h"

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

struct Figures
{
    cuboid::Figure cuboid;         ///< Figure 3
    cuboid::Figure parallelepiped; ///< Figure 4
};

void describe(const char* name, const cuboid::Figure& figure)
{
    std::printf("%s: isLinear() = %s (%s)\n", name, figure.transform->isLinear() ? "true" : "false",
                figure.transform->isLinear() ? "OpenSceneGraph's matrix path"
                                             : "deformed in the vertex shader");
}

int renderHeadless(const Figures& figures, const std::string& folder, int width, int height)
{
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "osgtrilinear_cuboid: cannot create %s\n", folder.c_str());
        return 1;
    }
    const std::pair<const char*, const cuboid::Figure*> variants[] = {
        {"figure3_cuboid.png", &figures.cuboid},
        {"figure4_parallelepiped.png", &figures.parallelepiped}};
    for (const auto& [name, figure] : variants)
    {
        const auto start = std::chrono::steady_clock::now();
        osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
            new osgTrilinear::HeadlessViewer(cuboid::renderOptions(figure->corners, width, height));
        if (!viewer->valid())
            return 1;
        viewer->setSceneData(figure->root.get());
        const osgTrilinear::FrameCapture frame = viewer->renderFrame();
        const std::string path = folder + "/" + name;
        if (!frame.drawn || !frame.color.valid() ||
            !osgTrilinear::writePNG(frame.color.get(), path))
        {
            std::fprintf(stderr, "osgtrilinear_cuboid: could not render %s\n", path.c_str());
            return 1;
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::printf("wrote %s (%dx%d, %.0f ms)\n", path.c_str(), width, height, ms);
    }
    return 0;
}

/** 't' switches between the cuboid and the parallelepiped. */
class SwitchHandler : public osgGA::GUIEventHandler
{
public:
    SwitchHandler(osg::Switch* variants, const Figures& figures)
        : _variants(variants), _figures(figures)
    {
    }

    bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override
    {
        if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN || ea.getKey() != 't')
            return false;
        const bool cuboid = !_variants->getValue(0);
        _variants->setSingleChildOn(cuboid ? 0 : 1);
        if (cuboid)
            describe("cuboid", _figures.cuboid);
        else
            describe("parallelepiped", _figures.parallelepiped);
        return true;
    }

    void getUsage(osg::ApplicationUsage& usage) const override
    {
        usage.addKeyboardMouseBinding("t", "Switch cuboid (non-linear) / parallelepiped (linear)");
    }

private:
    osg::ref_ptr<osg::Switch> _variants;
    const Figures& _figures;
};

int runInteractive(const Figures& figures, int width, int height)
{
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(figures.cuboid.root.get(), true);
    variants->addChild(figures.parallelepiped.root.get(), false);

    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, width, height);
    viewer.getCamera()->setClearColor(cuboid::Background);
    viewer.getCamera()->setProjectionMatrixAsPerspective(cuboid::Fovy, double(width) / height, 0.1,
                                                         100.0);
    osg::Vec3d eye, centre, up;
    cuboid::computeView(figures.cuboid.corners, cuboid::Fovy, double(width) / height, eye, centre,
                        up);
    osg::ref_ptr<osgGA::TrackballManipulator> manipulator = new osgGA::TrackballManipulator;
    manipulator->setHomePosition(eye, centre, up);
    viewer.setCameraManipulator(manipulator.get());
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.addEventHandler(new osgViewer::HelpHandler);
    viewer.addEventHandler(new SwitchHandler(variants.get(), figures));
    viewer.setSceneData(variants.get());
    std::printf("cuboid ('t' switches, 's' stats)\n");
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

    osg::Vec3d corners[8];
    Figures figures;
    cuboid::cuboidCorners(corners);
    figures.cuboid = cuboid::createFigure(corners);
    cuboid::parallelepipedCorners(corners);
    figures.parallelepiped = cuboid::createFigure(corners);
    describe("figure 3, cuboid", figures.cuboid);
    describe("figure 4, parallelepiped", figures.parallelepiped);

    if (headless)
        return renderHeadless(figures, folder, width, height);
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_cuboid: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(figures, width, height);
}
