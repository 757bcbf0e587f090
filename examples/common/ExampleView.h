// The view of an example's scene, for the headless renderer and the interactive viewer alike.
// The scene headers use it (so do the tests that render them); ExampleSupport.h includes it.
#pragma once

#include <osgTrilinear/Headless>

#include <osg/Matrixd>
#include <osg/Vec3d>
#include <osg/Vec4>

namespace examples
{

/** A camera's home: where it stands, what it looks at, which way is up. */
struct View
{
    osg::Vec3d eye, centre, up;

    osg::Matrixd matrix() const { return osg::Matrixd::lookAt(eye, centre, up); }
};

/** How the headless renderer shows a scene: width x height pixels, the vertical field of view
 *  fovy (degrees), the background and the view. */
inline osgTrilinear::RenderOptions renderOptions(int width, int height, double fovy,
                                                 const osg::Vec4& background, const View& view)
{
    osgTrilinear::RenderOptions options;
    options.width = width;
    options.height = height;
    options.fovy = fovy;
    options.clearColor = background;
    options.viewMatrix = view.matrix();
    return options;
}

} // namespace examples
