// SPDX-License-Identifier: MIT
// The scene of the first part of the paper's Figure 7: a helix of many small, low-resolution
// spheres, each under its own (non-linear) TrilinearTransform, all below one global
// DeformationGrid that bends the whole helix. Shared by the example and its test.
#pragma once

#include "../common/ExampleScenes.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/Geometry>
#include <osg/Light>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/Notify>

#include <cmath>
#include <vector>

namespace helix
{

const double Fovy = 30.0;                             ///< vertical field of view, degrees
const osg::Vec4 Background(0.13f, 0.15f, 0.2f, 1.0f); ///< the clear colour

/** The helix, its spheres and the global bend. */
struct Layout
{
    int count = 2500;     ///< spheres
    double radius = 15.0; ///< of the helix
    double height = 50.0; ///< of the helix, along z
    double turns = 6.0;   ///< of the helix
    double sphere = 0.5;  ///< radius of a sphere
    int strands = 5;      ///< spheres around the helix's path
    double tube = 0.95;   ///< distance of the spheres from the path
    int rings = 6;        ///< a sphere's tessellation: low resolution, as in the paper
    int segments = 8;
    double bend = 1.4; ///< radians the global grid bends the helix's axis through
    int cells = 8;     ///< of the global grid along x and y (twice as many along z)

    /** The box of the helix: the global grid's domain. */
    osgTrilinear::math::Box box() const
    {
        const double m = radius + tube + 2.0 * sphere, h = 0.5 * height + tube + 2.0 * sphere;
        return {{-m, -m, -h}, {m, m, h}};
    }
    /** The centre of sphere i, in the global grid's local space: rings of `strands` spheres
     *  about the helical path, each ring turned by half a step against the previous one. */
    osg::Vec3d centre(int i) const
    {
        const int rings = (count + strands - 1) / strands, ring = i / strands;
        const double t = rings > 1 ? double(ring) / (rings - 1) : 0.5;
        const double a = 2.0 * osg::PI * turns * t;
        const osg::Vec3d path(radius * std::cos(a), radius * std::sin(a), height * (t - 0.5));
        // The ring's frame: the outward normal of the helix and its axis (z).
        const osg::Vec3d out(std::cos(a), std::sin(a), 0.0), axis(0.0, 0.0, 1.0);
        const double b = 2.0 * osg::PI * ((i % strands) + 0.5 * (ring % 2)) / strands;
        return path + (out * std::cos(b) + axis * std::sin(b)) * tube;
    }
};

/** The global deformation: the helix's axis bent into an arc towards +x. */
inline osgTrilinear::math::Function bendOf(const Layout& layout)
{
    return osgTrilinear::math::bend(layout.box(), osgTrilinear::math::Axis::Z, layout.bend);
}

/** The scene and the nodes the caller and the test look at. */
struct Scene
{
    osg::ref_ptr<osg::Group> root;     ///< lights, material, the global grid and the spheres
    osg::ref_ptr<osg::Group> straight; ///< lights, material and the same spheres, not bent
    osgTrilinear::DeformationGrid* global = nullptr;        ///< the bend of the whole helix
    std::vector<osgTrilinear::TrilinearTransform*> spheres; ///< one per sphere
};

/** A unit sphere of rings x segments quads (the domain of each sphere's transform: [-1, 1]^3). */
inline osg::ref_ptr<osg::Geometry> createSphere(int rings, int segments)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= segments; ++s)
        {
            const double theta = osg::PI * r / rings, phi = 2.0 * osg::PI * s / segments;
            v->push_back(osg::Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                   std::cos(theta)));
        }
    osg::ref_ptr<osg::DrawElementsUShort> triangles = new osg::DrawElementsUShort(GL_TRIANGLES);
    const int row = segments + 1;
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
        {
            const unsigned short a = r * row + s, b = a + 1, c = a + row, d = c + 1;
            for (unsigned short k : {a, c, b, b, c, d})
                triangles->push_back(k);
        }
    osg::ref_ptr<osg::Geometry> sphere = new osg::Geometry;
    sphere->setVertexArray(v.get());
    sphere->setNormalArray(v.get(), osg::Array::BIND_PER_VERTEX); // the unit sphere's normals
    sphere->addPrimitiveSet(triangles.get());
    return sphere;
}

/** A colour wheel along the helix. */
inline osg::Vec4 sphereColor(const Layout& layout, int i)
{
    const double hue = 5.0 * i / layout.count, value = 0.92, sat = 0.65;
    const double f = hue - std::floor(hue);
    const double p = value * (1 - sat), q = value * (1 - sat * f), t = value * (1 - sat * (1 - f));
    const double rgb[6][3] = {{value, t, p}, {q, value, p}, {p, value, t},
                              {p, q, value}, {t, p, value}, {value, p, q}};
    const double* c = rgb[int(hue) % 6];
    return osg::Vec4(c[0], c[1], c[2], 1.0f);
}

/** The corners of sphere i's cuboid: its box about the centre, tapered towards the top and the
 *  top turned (a drop, non-linear), the turn growing along the helix. */
inline void sphereCorners(const Layout& layout, int i, osg::Vec3d corners[8])
{
    const osg::Vec3d c = layout.centre(i);
    const double r = layout.sphere, turn = 4.0 * osg::PI * i / layout.count;
    for (int k = 0; k < 8; ++k)
    {
        const double x = (k & 1) ? 1.0 : -1.0, y = (k & 2) ? 1.0 : -1.0;
        const bool top = (k & 4) != 0;
        const double w = top ? 0.45 : 1.0, a = top ? 0.6 * std::sin(turn) : 0.0;
        corners[k] =
            c + osg::Vec3d(w * r * (x * std::cos(a) - y * std::sin(a)),
                           w * r * (x * std::sin(a) + y * std::cos(a)), top ? 1.25 * r : -r);
    }
}

/** The key light (from the upper left, beside the viewer's headlight) and the material. */
inline osg::ref_ptr<osg::Group> createLitRoot()
{
    return examples::makeLitRoot(osg::Vec4(-0.5f, -0.6f, 0.7f, 0.0f),
                                 osg::Vec4(0.45f, 0.45f, 0.42f, 1.0f), 0.4f, 0.05f, 0.35f, 40.0f);
}

/** The helix of layout.count spheres under one global DeformationGrid sampled from the bend. */
inline Scene createScene(const Layout& layout = Layout())
{
    Scene scene;
    osgTrilinear::math::Grid bent;
    const osgTrilinear::math::Status status = osgTrilinear::math::Grid::sample(
        {layout.cells, layout.cells, 2 * layout.cells}, layout.box(), bendOf(layout), bent);
    if (!status)
        OSG_WARN << "helix: " << status.message() << std::endl;
    osg::ref_ptr<osgTrilinear::DeformationGrid> global = new osgTrilinear::DeformationGrid;
    global->setGrid(bent);
    scene.global = global.get();

    osg::ref_ptr<osg::Group> straight = new osg::Group;
    const osg::ref_ptr<osg::Geometry> sphere = createSphere(layout.rings, layout.segments);
    const osg::BoundingBoxd unit(-1.0, -1.0, -1.0, 1.0, 1.0, 1.0);
    for (int i = 0; i < layout.count; ++i)
    {
        // Every sphere shares the vertices and normals, only the colour is its own.
        osg::ref_ptr<osg::Geometry> coloured = new osg::Geometry(*sphere);
        osg::ref_ptr<osg::Vec4Array> colour = new osg::Vec4Array(1);
        (*colour)[0] = sphereColor(layout, i);
        coloured->setColorArray(colour.get(), osg::Array::BIND_OVERALL);

        osg::Vec3d corners[8];
        sphereCorners(layout, i, corners);
        osg::ref_ptr<osgTrilinear::TrilinearTransform> transform =
            new osgTrilinear::TrilinearTransform;
        transform->setDomain(unit);
        transform->setCorners(corners);
        transform->addChild(coloured.get());
        global->addChild(transform.get());
        scene.spheres.push_back(transform.get());
        straight->addChild(transform.get()); // the same nodes on a second path
    }

    scene.root = createLitRoot();
    scene.root->addChild(global.get());
    scene.straight = createLitRoot();
    scene.straight->addChild(straight.get());
    return scene;
}

/** A view from the front (-y), slightly above, that frames the bent helix for aspect. */
inline void computeView(const Layout& layout, double fovy, double aspect, osg::Vec3d& eye,
                        osg::Vec3d& centre, osg::Vec3d& up)
{
    osg::BoundingBoxd box; // the bent helix: the hull of the bend's lattice
    const osgTrilinear::math::Function f = bendOf(layout);
    const osgTrilinear::math::Box b = layout.box();
    for (int k = 0; k <= 8; ++k)
        for (int c = 0; c < 4; ++c)
        {
            const osgTrilinear::math::Vec3 p =
                f(b.fromUnit({double(c & 1), double(c >> 1), k / 8.0}));
            box.expandBy(osg::Vec3d(p.x, p.y, p.z));
        }
    const double halfV = std::tan(osg::DegreesToRadians(fovy) / 2.0), halfH = halfV * aspect;
    const osg::Vec3d size = box._max - box._min;
    const double distance =
        1.05 * std::max(0.5 * size.x() / halfH, 0.5 * size.z() / halfV) + 0.5 * size.y();
    const double elevation = osg::DegreesToRadians(12.0);
    centre = box.center();
    eye = centre + osg::Vec3d(0.0, -std::cos(elevation), std::sin(elevation)) * distance;
    up = osg::Vec3d(0.0, 0.0, 1.0);
}

/** How the headless renderer shows the scene: width x height, the view of computeView(). */
inline osgTrilinear::RenderOptions renderOptions(const Layout& layout, int width, int height)
{
    examples::View view;
    computeView(layout, Fovy, double(width) / height, view.eye, view.centre, view.up);
    return examples::renderOptions(width, height, Fovy, Background, view);
}

} // namespace helix
