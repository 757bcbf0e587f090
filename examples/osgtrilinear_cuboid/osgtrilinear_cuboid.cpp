// SPDX-License-Identifier: MIT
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

#include "../common/ExampleSupport.h"

#include <cstdio>
#include <string>

namespace
{

struct Figures
{
    cuboid::Figure cuboid;         ///< Figure 3
    cuboid::Figure parallelepiped; ///< Figure 4
};

std::string describe(const char* name, const cuboid::Figure& figure)
{
    const bool linear = figure.transform->isLinear();
    return std::string(name) + ": isLinear() = " + (linear ? "true" : "false") + " (" +
           (linear ? "OpenSceneGraph's matrix path" : "deformed in the vertex shader") + ")";
}

int renderHeadless(const Figures& figures, const std::string& folder, int width, int height)
{
    // Each figure framed by its own view.
    const osgTrilinear::RenderOptions cuboidView =
        cuboid::renderOptions(figures.cuboid.corners, width, height);
    const osgTrilinear::RenderOptions parallelepipedView =
        cuboid::renderOptions(figures.parallelepiped.corners, width, height);
    examples::Variant figure3{"figure3_cuboid.png", figures.cuboid.root.get()};
    figure3.own = &cuboidView;
    examples::Variant figure4{"figure4_parallelepiped.png", figures.parallelepiped.root.get()};
    figure4.own = &parallelepipedView;
    return examples::renderVariants("osgtrilinear_cuboid", cuboidView, folder, {figure3, figure4});
}

int runInteractive(const Figures& figures, int width, int height)
{
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(figures.cuboid.root.get(), true);
    variants->addChild(figures.parallelepiped.root.get(), false);

    examples::Window window{width, height, cuboid::Fovy, 0.1, 100.0, cuboid::Background, {}};
    cuboid::computeView(figures.cuboid.corners, cuboid::Fovy, double(width) / height,
                        window.home.eye, window.home.centre, window.home.up);
    return examples::runViewer(
        variants.get(), window,
        new examples::SwitchHandler(variants.get(), 't',
                                    {describe("cuboid", figures.cuboid),
                                     describe("parallelepiped", figures.parallelepiped)},
                                    "Switch cuboid (non-linear) / parallelepiped (linear)"),
        "cuboid ('t' switches, 's' stats)");
}

} // namespace

int main(int argc, char** argv)
{
    examples::Arguments args;
    if (!examples::parseArguments(argc, argv, args))
        return 2;

    osg::Vec3d corners[8];
    Figures figures;
    cuboid::cuboidCorners(corners);
    figures.cuboid = cuboid::createFigure(corners);
    cuboid::parallelepipedCorners(corners);
    figures.parallelepiped = cuboid::createFigure(corners);
    std::printf("%s\n%s\n", describe("figure 3, cuboid", figures.cuboid).c_str(),
                describe("figure 4, parallelepiped", figures.parallelepiped).c_str());

    if (args.headless)
        return renderHeadless(figures, args.folder, args.width, args.height);
    if (!examples::hasDisplay("osgtrilinear_cuboid"))
        return 1;
    return runInteractive(figures, args.width, args.height);
}
