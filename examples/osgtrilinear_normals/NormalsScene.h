// SPDX-License-Identifier: MIT
// The scene of the paper's Figure 5: one finely tessellated, rippled sheet bent into a tapered
// half-cylinder by a coarse deformation grid, its normals deformed by either method. Shared by
// the example and its test.
#pragma once

#include "../common/ExampleScenes.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/Geometry>
#include <osg/Light>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/Notify>

#include <cmath>

namespace normals
{

const double Fovy = 30.0;                              ///< vertical field of view, degrees
const osg::Vec4 Background(0.15f, 0.17f, 0.21f, 1.0f); ///< the clear colour

/** The flat sheet, the coarse grid that bends it and the tessellation of the sheet. */
struct Layout
{
    double width = 4.0;             ///< along x, wrapped around the cylinder
    double height = 2.4;            ///< along y, the cylinder's axis
    double thickness = 0.2;         ///< the domain's extent along z (the sheet lies at z = 0)
    double ripple = 0.035;          ///< amplitude of the ridges running along x
    int ridges = 5;                 ///< ridges across the height
    double radius = 1.3;            ///< of the cylinder at the bottom of the sheet
    double angle = 4.0;             ///< radians the sheet spans around the cylinder
    double topScale = 0.7;          ///< taper: the radius at the top relative to the bottom
    int cellsX = 6;                 ///< the grid's cells around the cylinder: few, so borders show
    int quadsX = 240, quadsY = 160; ///< the sheet's tessellation

    /** The domain box of the grid, in the sheet's space. */
    osgTrilinear::math::Box box() const
    {
        return {{-0.5 * width, -0.5 * height, -0.5 * thickness},
                {0.5 * width, 0.5 * height, 0.5 * thickness}};
    }
    /** The x of the border between cells c - 1 and c of the grid, in the sheet's space. */
    double cellBorder(int c) const { return -0.5 * width + width * c / cellsX; }
};

/** The sheet and the grid whose normal method the caller switches. */
struct Scene
{
    osg::ref_ptr<osg::Group> root;                 ///< lights, material and the grid
    osgTrilinear::DeformationGrid* grid = nullptr; ///< sheet space -> the bent sheet
};

/** The bend: the sheet around a cylinder about y, centred on +z, tapered towards the top. */
inline osgTrilinear::math::Function bendOf(const Layout& layout)
{
    using osgTrilinear::math::Vec3;
    const osgTrilinear::math::Box box = layout.box();
    const double r0 = layout.radius, scaleTop = layout.topScale, angle = layout.angle;
    return [=](const Vec3& q)
    {
        const Vec3 u = box.toUnit(q);
        const double a = angle * (u.x - 0.5);
        const double r = (r0 + q.z) * (1.0 + (scaleTop - 1.0) * u.y);
        return Vec3(r * std::sin(a), q.y, r * std::cos(a));
    };
}

/** The sheet z = ripple * sin(ridges * 2 pi y / height): its normals have no x component, so
 *  the direct method is continuous across the grid's cell borders in x. */
inline osg::ref_ptr<osg::Geometry> createSheet(const Layout& layout)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    const double k = 2.0 * osg::PI * layout.ridges / layout.height;
    for (int b = 0; b <= layout.quadsY; ++b)
        for (int a = 0; a <= layout.quadsX; ++a)
        {
            const double x = layout.width * (double(a) / layout.quadsX - 0.5);
            const double y = layout.height * (double(b) / layout.quadsY - 0.5);
            const double dzdy = layout.ripple * k * std::cos(k * y);
            v->push_back(osg::Vec3(x, y, layout.ripple * std::sin(k * y)));
            osg::Vec3 normal(0.0f, -dzdy, 1.0f);
            normal.normalize();
            n->push_back(normal);
        }
    osg::ref_ptr<osg::Geometry> sheet = new osg::Geometry;
    for (int b = 0; b < layout.quadsY; ++b)
    {
        osg::ref_ptr<osg::DrawElementsUInt> strip = new osg::DrawElementsUInt(GL_TRIANGLE_STRIP);
        for (int a = 0; a <= layout.quadsX; ++a)
        {
            strip->push_back((b + 1) * (layout.quadsX + 1) + a);
            strip->push_back(b * (layout.quadsX + 1) + a);
        }
        sheet->addPrimitiveSet(strip.get());
    }
    sheet->setVertexArray(v.get());
    sheet->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    osg::ref_ptr<osg::Vec4Array> colour = new osg::Vec4Array(1);
    (*colour)[0] = osg::Vec4(0.8f, 0.5f, 0.22f, 1.0f);
    sheet->setColorArray(colour.get(), osg::Array::BIND_OVERALL);
    return sheet;
}

/**
 * The sheet under one DeformationGrid of layout.cellsX x 1 x 1 cells sampled from the bend
 * (exact along y and z, a chord per cell around the cylinder), lit by the headlight and a key
 * light from the upper left, with a strong specular highlight that shows the normals.
 */
inline Scene createScene(
    const Layout& layout = Layout(),
    osgTrilinear::DeformationNode::NormalMethod method = osgTrilinear::DeformationNode::DIRECT)
{
    Scene scene;
    osgTrilinear::math::Grid bent;
    const osgTrilinear::math::Status status =
        osgTrilinear::math::Grid::sample({layout.cellsX, 1, 1}, layout.box(), bendOf(layout), bent);
    if (!status)
        OSG_WARN << "normals: " << status.message() << std::endl;
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->setGrid(bent);
    grid->setNormalMethod(method);
    grid->addChild(createSheet(layout).get());
    scene.grid = grid.get();

    // Directional, from the upper left.
    osg::ref_ptr<osg::LightSource> light = examples::makeKeyLight(
        osg::Vec4(-0.6f, 0.5f, 0.6f, 0.0f), osg::Vec4(0.5f, 0.5f, 0.47f, 1.0f), 0.6f, 0.0f);
    light->addChild(grid.get());
    scene.root = light.get();

    examples::setVertexColourMaterial(*scene.root->getOrCreateStateSet(), 0.5f, 40.0f, false);
    return scene;
}

/** A view from the front (+z), y up, that frames the bent sheet for aspect. */
inline void computeView(const Layout& layout, double fovy, double aspect, osg::Vec3d& eye,
                        osg::Vec3d& centre, osg::Vec3d& up)
{
    const double halfV = std::tan(osg::DegreesToRadians(fovy) / 2.0), halfH = halfV * aspect;
    const double extentH = layout.radius * 1.02, extentV = 0.5 * layout.height * 1.08;
    const double distance = std::max(extentH / halfH, extentV / halfV) + layout.radius;
    centre = osg::Vec3d(0.0, 0.0, 0.35 * layout.radius);
    eye = centre + osg::Vec3d(0.0, 0.2, 1.0) * (distance / std::sqrt(1.0 + 0.2 * 0.2));
    up = osg::Vec3d(0.0, 1.0, 0.0);
}

/** How the headless renderer shows the scene: width x height, the view of computeView(). */
inline osgTrilinear::RenderOptions renderOptions(const Layout& layout, int width, int height)
{
    examples::View view;
    computeView(layout, Fovy, double(width) / height, view.eye, view.centre, view.up);
    return examples::renderOptions(width, height, Fovy, Background, view);
}

} // namespace normals
