// SPDX-License-Identifier: MIT
// The paper's Figure 1: a flat grid of tubes wrapped around a torus by the scene graph alone.
// With one linear transform per tube the tubes stay straight and stick out, losing contact;
// under one deformation grid they bend and stay in contact.
//
//   osgtrilinear_figure1                      interactive ('t' switches linear / trilinear)
//   osgtrilinear_figure1 --headless <folder>  writes figure1_linear.png, figure1_trilinear.png
//   --size WxH                                image or window size (default 800x600)
#include "Figure1Scene.h"

#include "../common/ExampleSupport.h"

#include <cstdio>

namespace
{

int runInteractive(const figure1::Scene& scene, int width, int height)
{
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(scene.linear.get(), false);
    variants->addChild(scene.trilinear.get(), true);

    examples::Window window{width, height, figure1::Fovy, 1.0, 1000.0, figure1::Background, {}};
    figure1::computeView(figure1::Layout(), figure1::Fovy, double(width) / height, window.home.eye,
                         window.home.centre, window.home.up);
    return examples::runViewer(
        variants.get(), window,
        new examples::SwitchHandler(variants.get(), 't',
                                    {"linear: one MatrixTransform per tube",
                                     "trilinear: one DeformationGrid over the flat grid"},
                                    "Switch linear transforms / deformation grid"),
        "trilinear: one DeformationGrid over the flat grid ('t' switches, 's' stats)");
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
    if (!examples::hasDisplay("osgtrilinear_figure1"))
        return 1;
    return runInteractive(scene, args.width, args.height);
}
