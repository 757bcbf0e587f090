// The paper's Figure 1: a flat grid of tubes wrapped around a torus by the scene graph alone.
// With one linear transform per tube the tubes stay straight and stick out, losing contact;
// under one deformation grid they bend and stay in contact.
//
//   osgtrilinear_figure1                      interactive ('t' switches linear / trilinear)
//   osgtrilinear_figure1 --headless <folder>  writes figure1_linear.png, figure1_trilinear.png
//   --size WxH                                image or window size (default 800x600)
#include "Figure1Scene.h"

#include "../common/ExampleSupport.h"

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
    viewer.addEventHandler(
        new examples::SwitchHandler(variants.get(), 't',
                                    {"linear: one MatrixTransform per tube",
                                     "trilinear: one DeformationGrid over the flat grid"},
                                    "Switch linear transforms / deformation grid"));
    viewer.setSceneData(variants.get());
    std::printf("trilinear: one DeformationGrid over the flat grid ('t' switches, 's' stats)\n");
    return viewer.run();
}

} // namespace

int main(int argc, char** argv)
{
    examples::Arguments args;
    if (!examples::parseArguments(argc, argv, args))
        return 2;
    const figure1::Scene scene = figure1::createScene();
    if (args.headless)
        return examples::renderVariants(
            "osgtrilinear_figure1",
            figure1::renderOptions(figure1::Layout(), args.width, args.height), args.folder,
            {{"figure1_linear.png", scene.linear.get()},
             {"figure1_trilinear.png", scene.trilinear.get()}});
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_figure1: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(scene, args.width, args.height);
}
