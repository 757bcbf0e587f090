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
    viewer.addEventHandler(new examples::SwitchHandler(
        variants.get(), 't',
        {"linear: one MatrixTransform per tile", "trilinear: one DeformationGrid per tile"},
        "Switch linear transforms / deformation grid"));
    viewer.setSceneData(variants.get());
    std::printf("trilinear: one DeformationGrid per tile ('t' switches, 's' stats)\n");
    return viewer.run();
}

} // namespace

int main(int argc, char** argv)
{
    examples::Arguments args;
    if (!examples::parseArguments(argc, argv, args))
        return 2;
    const tiles::Scene scene = tiles::createScene();
    if (args.headless)
        return examples::renderVariants(
            "osgtrilinear_tiles", tiles::renderOptions(tiles::Layout(), args.width, args.height),
            args.folder,
            {{"figure9_tiles.png", scene.trilinear.get()},
             {"figure9_tiles_linear.png", scene.linear.get()}});
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_tiles: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(scene, args.width, args.height);
}
