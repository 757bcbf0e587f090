// SPDX-License-Identifier: MIT
// The scene of the paper's Figure 1: a flat grid of tubes standing on a base plate, wrapped
// around a torus by the scene graph alone, once with one linear transform per tube and once
// with one deformation grid over the whole flat layout. Shared by the example and its test.
#pragma once

#include "../common/ExampleScenes.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/Geometry>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Notify>

#include <algorithm>
#include <cmath>
#include <vector>

namespace figure1
{

const double Fovy = 30.0;                              ///< vertical field of view, degrees
const osg::Vec4 Background(0.16f, 0.18f, 0.23f, 1.0f); ///< the clear colour

/** The flat layout (tube axes along z, columns along x, rows along y) and the torus. */
struct Layout
{
    int columns = 24;        ///< tubes along x, wrapped around the major circle
    int rows = 8;            ///< tubes along y, wrapped around the minor circle
    double spacing = 1.0;    ///< distance between neighbouring tube axes
    double tubeRadius = 0.5; ///< spacing / 2: neighbours touch in the flat layout
    double tubeHeight = 1.2; ///< the tubes stand on the plate from z = plate to z = plate + this
    double plateThickness = 0.15;
    double majorRadius = 3.8;
    double minorRadius = 1.2;
    int segments = 24; ///< around a tube (a multiple of 4: rim vertices face the neighbours)
    int rings = 12;    ///< along a tube, so that it can bend

    double width() const { return columns * spacing; }
    double depth() const { return rows * spacing; }
    double height() const { return plateThickness + tubeHeight; }
    /** The flat box that the torus deformation wraps: plate and tubes. */
    osgTrilinear::math::Box box() const
    {
        return {osgTrilinear::math::Vec3(0.0), {width(), depth(), height()}};
    }
    /** Where tube (i, j) stands: the centre of its foot on top of the plate. */
    osg::Vec3d foot(int i, int j) const
    {
        return {(i + 0.5) * spacing, (j + 0.5) * spacing, plateThickness};
    }
};

/** Both variants and the nodes that place each tube (index i + columns * j). */
struct Scene
{
    osg::ref_ptr<osg::Group> linear;
    osg::ref_ptr<osg::Group> trilinear;
    std::vector<osg::MatrixTransform*> linearTubes; ///< flat tube space -> torus, one per tube
    osgTrilinear::DeformationGrid* grid = nullptr;  ///< flat layout -> torus
    std::vector<osg::MatrixTransform*> flatTubes;   ///< tube space -> flat layout, under grid
};

inline osgTrilinear::math::Function torusOf(const Layout& layout)
{
    const double twoPi = 2.0 * osg::PI;
    return osgTrilinear::math::torus(layout.box(), layout.majorRadius, layout.minorRadius, twoPi,
                                     twoPi);
}

/** A tube of radius r from z = 0 to z = h with a closed top, in its own space. */
inline osg::ref_ptr<osg::Geometry> createTube(double r, double h, int segments, int rings)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Geometry> tube = new osg::Geometry;
    for (int k = 0; k <= rings; ++k) // the side, one strip per ring
    {
        for (int s = 0; s <= segments; ++s)
        {
            const double a = 2.0 * osg::PI * s / segments;
            v->push_back(osg::Vec3(r * std::cos(a), r * std::sin(a), h * k / rings));
            n->push_back(osg::Vec3(std::cos(a), std::sin(a), 0.0));
        }
        if (k > 0)
        {
            osg::ref_ptr<osg::DrawElementsUShort> strip =
                new osg::DrawElementsUShort(GL_TRIANGLE_STRIP);
            for (int s = 0; s <= segments; ++s)
            {
                strip->push_back(k * (segments + 1) + s);
                strip->push_back((k - 1) * (segments + 1) + s);
            }
            tube->addPrimitiveSet(strip.get());
        }
    }
    const int capRings = 3; // concentric, so that the top bends with the tube
    const unsigned int centre = v->size();
    v->push_back(osg::Vec3(0.0, 0.0, h));
    n->push_back(osg::Vec3(0.0, 0.0, 1.0));
    for (int c = 1; c <= capRings; ++c)
    {
        for (int s = 0; s <= segments; ++s)
        {
            const double a = 2.0 * osg::PI * s / segments, rc = r * c / capRings;
            v->push_back(osg::Vec3(rc * std::cos(a), rc * std::sin(a), h));
            n->push_back(osg::Vec3(0.0, 0.0, 1.0));
        }
        osg::ref_ptr<osg::DrawElementsUShort> strip =
            new osg::DrawElementsUShort(GL_TRIANGLE_STRIP);
        for (int s = 0; s <= segments; ++s)
        {
            strip->push_back(c == 1 ? centre : centre + 1 + (c - 2) * (segments + 1) + s);
            strip->push_back(centre + 1 + (c - 1) * (segments + 1) + s);
        }
        tube->addPrimitiveSet(strip.get());
    }
    tube->setVertexArray(v.get());
    tube->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    return tube;
}

/** The box [lo, hi] with its top and bottom divided into nu x nv quads (to be deformed). */
inline osg::ref_ptr<osg::Geometry> createPlate(const osg::Vec3& lo, const osg::Vec3& hi, int nu,
                                               int nv)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    osg::ref_ptr<osg::Geometry> plate = new osg::Geometry;
    // One face: origin o, edges eu and ev divided into cu and cv quads, normal nf.
    auto face = [&](const osg::Vec3& o, const osg::Vec3& eu, const osg::Vec3& ev, int cu, int cv)
    {
        const osg::Vec3 nf = osg::Vec3(eu ^ ev) / (eu ^ ev).length();
        const unsigned int first = v->size();
        for (int b = 0; b <= cv; ++b)
            for (int a = 0; a <= cu; ++a)
            {
                v->push_back(o + eu * (float(a) / cu) + ev * (float(b) / cv));
                n->push_back(nf);
            }
        for (int b = 0; b < cv; ++b)
        {
            osg::ref_ptr<osg::DrawElementsUInt> strip =
                new osg::DrawElementsUInt(GL_TRIANGLE_STRIP);
            for (int a = 0; a <= cu; ++a)
            {
                strip->push_back(first + (b + 1) * (cu + 1) + a);
                strip->push_back(first + b * (cu + 1) + a);
            }
            plate->addPrimitiveSet(strip.get());
        }
    };
    const osg::Vec3 d = hi - lo, ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
    face(osg::Vec3(lo.x(), lo.y(), hi.z()), ex, ey, nu, nv); // top
    face(lo + ey, ex, -ey, nu, nv);                          // bottom
    face(lo, ex, ez, nu, 1);                                 // y = lo
    face(lo + ey + ex, -ex, ez, nu, 1);                      // y = hi
    face(lo + ey, -ey, ez, nv, 1);                           // x = lo
    face(lo + ex, ey, ez, nv, 1);                            // x = hi
    plate->setVertexArray(v.get());
    plate->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    return plate;
}

/** A colour wheel around the major circle, lighter and darker in a checkerboard. */
inline osg::Vec4 tubeColor(const Layout& layout, int i, int j)
{
    const double hue = 6.0 * i / layout.columns, value = (i + j) % 2 ? 0.95 : 0.72;
    const double sat = 0.7, f = hue - std::floor(hue);
    const double p = value * (1 - sat), q = value * (1 - sat * f), t = value * (1 - sat * (1 - f));
    const double rgb[6][3] = {{value, t, p}, {q, value, p}, {p, value, t},
                              {p, q, value}, {t, p, value}, {value, p, q}};
    const double* c = rgb[int(hue) % 6];
    return osg::Vec4(c[0], c[1], c[2], 1.0f);
}

/** Lit, coloured by vertex colours, specular highlights; normals renormalized after scaling. */
inline void setSceneState(osg::Node* root)
{
    examples::setVertexColourMaterial(*root->getOrCreateStateSet(), 0.35f, 48.0f);
}

using examples::linearize;

/**
 * Builds both variants. LINEAR: each tube and its square of the plate under its own
 * MatrixTransform, the torus linearized at the tube's foot (placed and oriented on the surface,
 * straight). TRILINEAR: the flat layout (tubes under their flat placements, one plate) under one
 * DeformationGrid sampled from the torus wrap of the layout's box.
 */
inline Scene createScene(const Layout& layout = Layout())
{
    Scene scene;
    const osgTrilinear::math::Function wrap = torusOf(layout);
    const osg::ref_ptr<osg::Geometry> tube =
        createTube(layout.tubeRadius, layout.tubeHeight, layout.segments, layout.rings);
    const float half = 0.5f * layout.spacing, t = layout.plateThickness;
    const osg::ref_ptr<osg::Geometry> tile =
        createPlate(osg::Vec3(-half, -half, -t), osg::Vec3(half, half, 0.0f), 4, 4);
    const osg::ref_ptr<osg::Vec4Array> grey = new osg::Vec4Array(1);
    (*grey)[0] = osg::Vec4(0.78f, 0.78f, 0.74f, 1.0f);
    tile->setColorArray(grey.get(), osg::Array::BIND_OVERALL);

    osgTrilinear::math::Grid torusGrid;
    // x and y: 4 cells per tube; z: the wrap is linear along the normal, one cell is exact.
    const osgTrilinear::math::Status status = osgTrilinear::math::Grid::sample(
        {4 * layout.columns, 4 * layout.rows, 1}, layout.box(), wrap, torusGrid);
    if (!status)
        OSG_WARN << "figure1: " << status.message() << std::endl;
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    grid->setGrid(torusGrid);
    osg::ref_ptr<osg::Geometry> plate =
        createPlate(osg::Vec3(0.0f, 0.0f, 0.0f), osg::Vec3(layout.width(), layout.depth(), t),
                    8 * layout.columns, 8 * layout.rows);
    plate->setColorArray(grey.get(), osg::Array::BIND_OVERALL);
    grid->addChild(plate.get());

    scene.linear = new osg::Group;
    scene.trilinear = new osg::Group;
    scene.trilinear->addChild(grid.get());
    scene.grid = grid.get();
    for (int j = 0; j < layout.rows; ++j)
        for (int i = 0; i < layout.columns; ++i)
        {
            // Every tube shares the vertices and normals, only the colour is its own.
            osg::ref_ptr<osg::Geometry> coloured = new osg::Geometry(*tube);
            osg::ref_ptr<osg::Vec4Array> colour = new osg::Vec4Array(1);
            (*colour)[0] = tubeColor(layout, i, j);
            coloured->setColorArray(colour.get(), osg::Array::BIND_OVERALL);

            const osg::Vec3d foot = layout.foot(i, j);
            osg::ref_ptr<osg::MatrixTransform> placed =
                new osg::MatrixTransform(osg::Matrixd::translate(foot) * linearize(wrap, foot));
            placed->addChild(coloured.get());
            placed->addChild(tile.get());
            scene.linear->addChild(placed.get());
            scene.linearTubes.push_back(placed.get());

            osg::ref_ptr<osg::MatrixTransform> flat =
                new osg::MatrixTransform(osg::Matrixd::translate(foot));
            flat->addChild(coloured.get());
            grid->addChild(flat.get());
            scene.flatTubes.push_back(flat.get());
        }
    setSceneState(scene.linear.get());
    setSceneState(scene.trilinear.get());
    return scene;
}

/** An oblique view of the torus (from above and in front, z up) that frames it for aspect. */
inline void computeView(const Layout& layout, double fovy, double aspect, osg::Vec3d& eye,
                        osg::Vec3d& centre, osg::Vec3d& up)
{
    const examples::View view =
        examples::torusView(layout.majorRadius + layout.minorRadius + layout.height(),
                            layout.minorRadius + layout.height(), 38.0, -70.0, fovy, aspect);
    eye = view.eye;
    centre = view.centre;
    up = view.up;
}

/** The view matrix of computeView(). */
inline osg::Matrixd viewMatrix(const Layout& layout, double fovy, double aspect)
{
    osg::Vec3d eye, centre, up;
    computeView(layout, fovy, aspect, eye, centre, up);
    return osg::Matrixd::lookAt(eye, centre, up);
}

/** How the headless renderer shows the scene: width x height, the view of computeView(). */
inline osgTrilinear::RenderOptions renderOptions(const Layout& layout, int width, int height)
{
    examples::View view;
    computeView(layout, Fovy, double(width) / height, view.eye, view.centre, view.up);
    return examples::renderOptions(width, height, Fovy, Background, view);
}

} // namespace figure1
