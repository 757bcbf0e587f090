// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Built against osgTrilinear::Headless and osgTrilinear::osgTrilinear: renders a deformed box
// off-screen with the installed headless renderer and checks that it covers the image centre.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>

#include <osg/Geode>
#include <osg/ShapeDrawable>

#include <cstdio>

int main()
{
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::ShapeDrawable(new osg::Box(osg::Vec3(), 1.0f)));
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->addChild(geode.get());

    osgTrilinear::RenderOptions options;
    options.width = options.height = 32;
    osg::ref_ptr<osg::Image> image = osgTrilinear::renderToImage(grid.get(), options);
    if (!image.valid())
    {
        std::printf("FAILED: no image from the headless renderer\n");
        return 1;
    }
    const unsigned char* centre = image->data(16, 16);
    const unsigned char* corner = image->data(0, 0);
    const bool covered = centre[0] != corner[0] || centre[1] != corner[1] || centre[2] != corner[2];
    std::printf("%s: the headless renderer draws the box over the clear colour\n",
                covered ? "ok" : "FAILED");
    return covered ? 0 : 1;
}
