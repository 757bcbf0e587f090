// SPDX-License-Identifier: MIT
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

#include <cstdio>

namespace
{

int runInteractive(const tiles::Scene& scene, int width, int height)
{
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(scene.linear.get(), false);
    variants->addChild(scene.trilinear.get(), true);

    examples::Window window{width, height, tiles::Fovy, 1.0, 1000.0, tiles::Background, {}};
    tiles::computeView(tiles::Layout(), tiles::Fovy, double(width) / height, window.home.eye,
                       window.home.centre, window.home.up);
    return examples::runViewer(
        variants.get(), window,
        new examples::SwitchHandler(
            variants.get(), 't',
            {"linear: one MatrixTransform per tile", "trilinear: one DeformationGrid per tile"},
            "Switch linear transforms / deformation grid"),
        "trilinear: one DeformationGrid per tile ('t' switches, 's' stats)");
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
    if (!examples::hasDisplay("osgtrilinear_tiles"))
        return 1;
    return runInteractive(scene, args.width, args.height);
}
