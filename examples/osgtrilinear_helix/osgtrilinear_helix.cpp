// SPDX-License-Identifier: MIT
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

#include "../common/ExampleSupport.h"

#include <cstdio>
#include <cstring>

namespace
{

int runInteractive(const helix::Scene& scene, const helix::Layout& layout, int width, int height)
{
    // The same sphere transforms on two paths: below the global grid, and without it.
    osg::ref_ptr<osg::Switch> variants = new osg::Switch;
    variants->addChild(scene.root.get(), true);
    variants->addChild(scene.straight.get(), false);

    examples::Window window{width, height, helix::Fovy, 1.0, 1000.0, helix::Background, {}};
    helix::computeView(layout, helix::Fovy, double(width) / height, window.home.eye,
                       window.home.centre, window.home.up);
    return examples::runViewer(
        variants.get(), window,
        new examples::SwitchHandler(variants.get(), 't',
                                    {"global grid: bent", "no global grid: straight"},
                                    "Switch the global bend on / off"),
        "global grid: bent ('t' switches, 's' stats)");
}

} // namespace

int main(int argc, char** argv)
{
    examples::Arguments args;
    helix::Layout layout;
    const examples::ExtraOption count = [&layout](int argc, char** argv, int& a)
    {
        return !std::strcmp(argv[a], "--count") && a + 1 < argc &&
               std::sscanf(argv[++a], "%d", &layout.count) == 1 && layout.count > 0;
    };
    if (!examples::parseArguments(argc, argv, args, count, "[--count N]"))
        return 2;

    const helix::Scene scene = helix::createScene(layout);
    std::printf("%d spheres of %d triangles, each under its own TrilinearTransform, below one "
                "%dx%dx%d DeformationGrid\n",
                layout.count, 2 * layout.rings * layout.segments, layout.cells, layout.cells,
                2 * layout.cells);
    if (args.headless)
        return examples::renderVariants("osgtrilinear_helix",
                                        helix::renderOptions(layout, args.width, args.height),
                                        args.folder, {{"figure7_helix.png", scene.root.get()}});
    if (!examples::hasDisplay("osgtrilinear_helix"))
        return 1;
    return runInteractive(scene, layout, args.width, args.height);
}
