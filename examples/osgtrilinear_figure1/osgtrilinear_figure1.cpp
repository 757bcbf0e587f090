// The paper's Figure 1: a flat grid of tubes wrapped around a torus by the scene graph alone.
// With one linear transform per tube the tubes stay straight and stick out, losing contact;
// under one deformation grid they bend and stay in contact.
//
//   osgtrilinear_figure1                      interactive ('t' switches linear / trilinear)
//   osgtrilinear_figure1 --headless <folder>  writes figure1_linear.png, figure1_trilinear.png
//   --size WxH                                image or window size (default 800x600)
#include "Figure1Scene.h"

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

int renderHeadless(const figure1::Scene& scene, const std::string& folder, int width, int height)
{
    const osgTrilinear::RenderOptions options =
        figure1::renderOptions(figure1::Layout(), width, height);
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "osgtrilinear_figure1: cannot create %s\n", folder.c_str());
        return 1;
    }
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
        return 1;
    const std::pair<const char*, osg::Node*> variants[] = {
        {"figure1_linear.png", scene.linear.get()},
        {"figure1_trilinear.png", scene.trilinear.get()}};
    for (const auto& [name, node] : variants)
    {
        const auto start = std::chrono::steady_clock::now();
        viewer->setSceneData(node);
        const osgTrilinear::FrameCapture frame = viewer->renderFrame();
        const std::string path = folder + "/" + name;
        if (!frame.drawn || !frame.color.valid() ||
            !osgTrilinear::writePNG(frame.color.get(), path))
        {
            std::fprintf(stderr, "osgtrilinear_figure1: could not render %s\n", path.c_str());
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
        std::printf("%s\n", linear ? "linear: one MatrixTransform per tube"
                                   : "trilinear: one DeformationGrid over the flat grid");
        return true;
    }

    void getUsage(osg::ApplicationUsage& usage) const override
    {
        usage.addKeyboardMouseBinding("t", "Switch linear transforms / deformation grid");
    }

private:
    osg::ref_ptr<osg::Switch> _variants;
};

int runInteractive(const figure1::Scene& scene, int width, int height)
{
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(scene.linear.get(), false);
    variants->addChild(scene.trilinear.get(), true);

    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, width, height);
    viewer.getCamera()->setClearColor(figure1::Background);
    viewer.getCamera()->setProjectionMatrixAsPerspective(figure1::Fovy, double(width) / height, 1.0,
                                                         1000.0);
    osg::Vec3d eye, centre, up;
    figure1::computeView(figure1::Layout(), figure1::Fovy, double(width) / height, eye, centre, up);
    osg::ref_ptr<osgGA::TrackballManipulator> manipulator = new osgGA::TrackballManipulator;
    manipulator->setHomePosition(eye, centre, up);
    viewer.setCameraManipulator(manipulator.get());
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.addEventHandler(new osgViewer::HelpHandler);
    viewer.addEventHandler(new SwitchHandler(variants.get()));
    viewer.setSceneData(variants.get());
    std::printf("trilinear: one DeformationGrid over the flat grid ('t' switches, 's' stats)\n");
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

    const figure1::Scene scene = figure1::createScene();
    if (headless)
        return renderHeadless(scene, folder, width, height);
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_figure1: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(scene, width, height);
}
