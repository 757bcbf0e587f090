// SPDX-License-Identifier: MIT
// The scene of the paper's Figure 9: one geometric tile (a floor, a column and the arches that
// join it to the columns of the neighbouring tiles) repeated around a torus, each copy under its
// own DeformationGrid sampled from the torus wrap of its place in the flat layout, so that
// neighbouring tiles join seamlessly. For comparison, the same tiles under one linear transform
// each (the wrap linearized at the tile's centre) leave gaps. Shared by the example and its test.
#pragma once

#include "../common/ExampleScenes.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/Geometry>
#include <osg/Light>
#include <osg/LightSource>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/Notify>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tiles
{

const double Fovy = 30.0;                              ///< vertical field of view, degrees
const osg::Vec4 Background(0.14f, 0.16f, 0.21f, 1.0f); ///< the clear colour

/** The tile (in its own box [0,1] x [0,1] x [0,height]), the layout and the torus. */
struct Layout
{
    int columns = 18;      ///< tiles along x, around the major circle
    int rows = 7;          ///< tiles along y, around the minor circle
    double height = 0.95;  ///< the tile's box: floor, column, arches up to this
    double floor = 0.06;   ///< thickness of the floor slab
    double spring = 0.5;   ///< where the arches spring from the column's capital
    double column = 0.075; ///< radius of the column
    double capital = 0.12; ///< radius of the capital (the arches start at its edge)
    double wall = 0.09;    ///< thickness of the arches
    double majorRadius = 4.2;
    double minorRadius = 1.45;
    int cells = 6; ///< grid cells per tile along x and y (exact along z: the wrap is linear there)

    osgTrilinear::math::Box tileBox() const
    {
        return {osgTrilinear::math::Vec3(0.0), {1.0, 1.0, height}};
    }
    /** The flat layout of all tiles, which the torus wrap maps onto the torus. */
    osgTrilinear::math::Box box() const
    {
        return {osgTrilinear::math::Vec3(0.0), {double(columns), double(rows), height}};
    }
    /** Where tile (i, j) lies in the flat layout. */
    osg::Vec3d offset(int i, int j) const { return {double(i), double(j), 0.0}; }
};

inline osgTrilinear::math::Function torusOf(const Layout& layout)
{
    const double twoPi = 2.0 * osg::PI;
    return osgTrilinear::math::torus(layout.box(), layout.majorRadius, layout.minorRadius, twoPi,
                                     twoPi);
}

/** Both variants and the nodes that place each tile (index i + columns * j). */
struct Scene
{
    osg::ref_ptr<osg::Group> trilinear; ///< one DeformationGrid per tile
    osg::ref_ptr<osg::Group> linear;    ///< one MatrixTransform per tile
    osg::ref_ptr<osg::Geode> tile;      ///< the tile's geometry, shared by every copy
    std::vector<osgTrilinear::DeformationGrid*> grids;
    std::vector<osg::MatrixTransform*> transforms;
};

/** Appends quads to a geometry's arrays (vertices, normals, colours, triangles). */
class MeshBuilder
{
public:
    MeshBuilder()
        : _v(new osg::Vec3Array), _n(new osg::Vec3Array), _c(new osg::Vec4Array),
          _triangles(new osg::DrawElementsUInt(GL_TRIANGLES))
    {
    }

    /** A grid of (nu + 1) x (nv + 1) points p(u, v), u, v in [0, 1], with normals n(u, v);
     *  triangles wound so that the normals face the viewer. */
    template <typename P, typename N>
    void patch(int nu, int nv, const P& p, const N& n, const osg::Vec4& colour)
    {
        const unsigned int first = _v->size();
        for (int b = 0; b <= nv; ++b)
            for (int a = 0; a <= nu; ++a)
            {
                const double u = double(a) / nu, v = double(b) / nv;
                _v->push_back(p(u, v));
                _n->push_back(n(u, v));
                _c->push_back(colour);
            }
        for (int b = 0; b < nv; ++b)
            for (int a = 0; a < nu; ++a)
            {
                const unsigned int i = first + b * (nu + 1) + a, row = nu + 1;
                for (unsigned int k : {i, i + 1, i + row + 1, i, i + row + 1, i + row})
                    _triangles->push_back(k);
            }
    }

    osg::ref_ptr<osg::Geometry> build()
    {
        osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
        g->setVertexArray(_v.get());
        g->setNormalArray(_n.get(), osg::Array::BIND_PER_VERTEX);
        g->setColorArray(_c.get(), osg::Array::BIND_PER_VERTEX);
        g->addPrimitiveSet(_triangles.get());
        return g;
    }

private:
    osg::ref_ptr<osg::Vec3Array> _v, _n;
    osg::ref_ptr<osg::Vec4Array> _c;
    osg::ref_ptr<osg::DrawElementsUInt> _triangles;
};

/** The underside of the arches along x at distance s in [0, 1] from the tile's x = 0 edge: a
 *  semicircle between the capitals of neighbouring columns, its apex on the tile border. */
inline double intrados(const Layout& layout, double s)
{
    const double radius = 0.5 - layout.capital, d = std::min(s, 1.0 - s); // to the apex
    return d >= radius ? layout.spring
                       : layout.spring + std::sqrt(std::max(0.0, radius * radius - d * d));
}

// The tile's colours.
const osg::Vec4 Stone(0.88f, 0.85f, 0.78f, 1.0f), LightFloor(0.85f, 0.74f, 0.58f, 1.0f),
    DarkFloor(0.62f, 0.33f, 0.24f, 1.0f);

/** The floor slab, in four squares of a 2 x 2 checkerboard. */
inline void addFloor(MeshBuilder& mesh, const Layout& layout)
{
    const float top = layout.floor;
    for (int q = 0; q < 4; ++q) // the floor, in four squares
    {
        const float x0 = 0.5f * (q & 1), y0 = 0.5f * (q >> 1);
        mesh.patch(
            6, 6, [&](double u, double v) { return osg::Vec3(x0 + 0.5f * u, y0 + 0.5f * v, top); },
            [](double, double) { return osg::Vec3(0, 0, 1); },
            (q == 0 || q == 3) ? LightFloor : DarkFloor);
    }
}

/** The column and its capital: tubes about the tile's centre. */
inline void addColumn(MeshBuilder& mesh, const Layout& layout)
{
    const osg::Vec4 stone = Stone;
    const float top = layout.floor;
    auto tube = [&](double r, double z0, double z1, int rings)
    {
        mesh.patch(
            24, rings,
            [&](double u, double v)
            {
                const double a = 2.0 * osg::PI * u;
                return osg::Vec3(0.5 + r * std::cos(a), 0.5 + r * std::sin(a), z0 + (z1 - z0) * v);
            },
            [&](double u, double)
            {
                const double a = 2.0 * osg::PI * u;
                return osg::Vec3(std::cos(a), std::sin(a), 0.0);
            },
            stone);
    };
    tube(layout.column * 1.4, top, top + 0.04, 1); // base
    tube(layout.column, top + 0.04, layout.spring - 0.04, 8);
    tube(layout.capital, layout.spring - 0.04, layout.spring, 1);
}

/** The arches: along x (axis 0) and along y (axis 1), each a wall from the intrados to the top,
 *  split at the column so each half runs from the centre to an edge. */
inline void addArches(MeshBuilder& mesh, const Layout& layout)
{
    const osg::Vec4 stone = Stone;
    const float h = layout.height;
    for (int axis = 0; axis < 2; ++axis)
    {
        // (s, t, z) -> tile point: s along the arch, t across it.
        auto point = [axis](double s, double t, double z)
        { return axis == 0 ? osg::Vec3(s, t, z) : osg::Vec3(t, s, z); };
        auto dir = [axis](double s, double t, double z)
        { return axis == 0 ? osg::Vec3(s, t, z) : osg::Vec3(t, s, z); };
        const bool flip = axis == 1; // swapping x and y mirrors: turn the faces back out
        for (int half = 0; half < 2; ++half)
        {
            const double s0 = 0.5 * half;
            const double w0 = 0.5 - 0.5 * layout.wall, w1 = 0.5 + 0.5 * layout.wall;
            auto s = [&](double u) { return s0 + 0.5 * u; };
            for (int side = 0; side < 2; ++side) // the two faces of the wall
            {
                const double t = side ? w1 : w0, nt = side ? 1.0 : -1.0;
                const bool reverse = (side == 1) != flip;
                mesh.patch(
                    24, 4,
                    [&](double u, double v)
                    {
                        const double su = s(reverse ? 1.0 - u : u), z0 = intrados(layout, su);
                        return point(su, t, z0 + (h - z0) * v);
                    },
                    [&](double, double) { return dir(0.0, nt, 0.0); }, stone);
            }
            mesh.patch( // the underside, facing the centre of its semicircle
                24, 2,
                [&](double u, double v)
                {
                    const double su = s(flip ? u : 1.0 - u);
                    return point(su, w0 + (w1 - w0) * v, intrados(layout, su));
                },
                [&](double u, double)
                {
                    const double su = s(flip ? u : 1.0 - u), radius = 0.5 - layout.capital;
                    const double apex = su < 0.5 ? 0.0 : 1.0, d = su - apex;
                    if (std::abs(d) >= radius)
                        return osg::Vec3(0, 0, -1);
                    const osg::Vec3 n = dir(-d, 0.0, -(intrados(layout, su) - layout.spring));
                    return n / n.length();
                },
                stone);
            mesh.patch( // the top
                24, 2,
                [&](double u, double v)
                { return point(s(flip ? 1.0 - u : u), w0 + (w1 - w0) * v, h); },
                [](double, double) { return osg::Vec3(0, 0, 1); }, stone);
        }
    }
}

/**
 * The tile: a floor slab in a 2 x 2 checkerboard, a column with a capital at the centre and four
 * half arches running from it to the middle of the four edges, where they meet the half arches
 * of the neighbouring tiles. Everything is tessellated finely enough to bend, and the vertices on
 * opposite edges of the tile match.
 */
inline osg::ref_ptr<osg::Geode> createTile(const Layout& layout)
{
    MeshBuilder mesh;
    addFloor(mesh, layout);
    addColumn(mesh, layout);
    addArches(mesh, layout);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(mesh.build().get());
    return geode;
}

using examples::linearize;

/** The key light (from the upper left, beside the viewer's headlight) and the material. */
inline osg::ref_ptr<osg::Group> createLitRoot()
{
    return examples::makeLitRoot(osg::Vec4(-0.5f, -0.4f, 0.8f, 0.0f),
                                 osg::Vec4(0.45f, 0.45f, 0.42f, 1.0f), 0.3f, 0.05f, 0.2f, 24.0f);
}

/**
 * Builds both variants. TRILINEAR: tile (i, j) under a DeformationGrid whose domain is the
 * tile's box and whose control points are the torus wrap of the tile's place in the flat
 * layout; neighbours sample the same points on their shared face, so they join. LINEAR: the
 * tile under a MatrixTransform, the wrap linearized at the tile's centre.
 */
inline Scene createScene(const Layout& layout = Layout())
{
    Scene scene;
    scene.tile = createTile(layout);
    scene.trilinear = createLitRoot();
    scene.linear = createLitRoot();
    const osgTrilinear::math::Function wrap = torusOf(layout);
    for (int j = 0; j < layout.rows; ++j)
        for (int i = 0; i < layout.columns; ++i)
        {
            const osg::Vec3d o = layout.offset(i, j);
            const osgTrilinear::math::Vec3 offset(o.x(), o.y(), o.z());
            osgTrilinear::math::Grid sampled;
            const osgTrilinear::math::Status status = osgTrilinear::math::Grid::sample(
                {layout.cells, layout.cells, 1}, layout.tileBox(),
                [&](const osgTrilinear::math::Vec3& q) { return wrap(q + offset); }, sampled);
            if (!status)
                OSG_WARN << "tiles: " << status.message() << std::endl;
            osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
            grid->setGrid(sampled);
            grid->addChild(scene.tile.get());
            scene.trilinear->addChild(grid.get());
            scene.grids.push_back(grid.get());

            const osg::Vec3d centre(0.5, 0.5, 0.0);
            osg::ref_ptr<osg::MatrixTransform> placed =
                new osg::MatrixTransform(osg::Matrixd::translate(o) * linearize(wrap, o + centre));
            placed->addChild(scene.tile.get());
            scene.linear->addChild(placed.get());
            scene.transforms.push_back(placed.get());
        }
    return scene;
}

/** An oblique view of the torus (from above and in front, z up) that frames it for aspect. */
inline void computeView(const Layout& layout, double fovy, double aspect, osg::Vec3d& eye,
                        osg::Vec3d& centre, osg::Vec3d& up)
{
    const examples::View view =
        examples::torusView(layout.majorRadius + layout.minorRadius + layout.height,
                            layout.minorRadius + layout.height, 40.0, -65.0, fovy, aspect);
    eye = view.eye;
    centre = view.centre;
    up = view.up;
}

/** How the headless renderer shows the scene: width x height, the view of computeView(). */
inline osgTrilinear::RenderOptions renderOptions(const Layout& layout, int width, int height)
{
    examples::View view;
    computeView(layout, Fovy, double(width) / height, view.eye, view.centre, view.up);
    return examples::renderOptions(width, height, Fovy, Background, view);
}

} // namespace tiles
