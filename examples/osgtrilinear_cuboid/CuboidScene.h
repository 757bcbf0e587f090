// SPDX-License-Identifier: MIT
// The scenes of the paper's Figures 3 and 4: a checkered unit cube warped by one trilinear
// transformation, once into a general cuboid (non-linear corners, the shader path) and once
// into a parallelepiped (affine corners, OpenSceneGraph's matrix path). Shared by the example
// and its test.
#pragma once

#include "../common/ExampleScenes.h"

#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/headless/Headless>

#include <osg/Geometry>
#include <osg/Light>
#include <osg/LightSource>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/Point>

#include <cmath>

namespace cuboid
{

const double Fovy = 30.0;                              ///< vertical field of view, degrees
const osg::Vec4 Background(0.16f, 0.18f, 0.23f, 1.0f); ///< the clear colour

/** Figure 3: corners that no affine map reaches: the top face turned by 50 degrees against the
 *  bottom (the side faces become saddles), shrunk, and one of its corners pulled up. */
inline void cuboidCorners(osg::Vec3d corners[8])
{
    const double turn = osg::DegreesToRadians(50.0), c = std::cos(turn), s = std::sin(turn);
    for (int i = 0; i < 8; ++i)
    {
        const double x = (i & 1) - 0.5, y = ((i >> 1) & 1) - 0.5;
        if (i < 4)
            corners[i] = osg::Vec3d(0.5 + 1.1 * x, 0.5 + 1.1 * y, 0.0);
        else
            corners[i] = osg::Vec3d(0.5 + 0.8 * (c * x - s * y), 0.5 + 0.8 * (s * x + c * y), 1.0);
    }
    corners[7] += osg::Vec3d(0.1, 0.1, 0.35);
}

/** Figure 4: p_i = o + x a + y b + z c, a sheared and scaled cube (an affine map). */
inline void parallelepipedCorners(osg::Vec3d corners[8])
{
    const osg::Vec3d o(-0.2, 0.0, 0.0), a(1.25, 0.15, 0.0), b(0.3, 1.0, 0.1), c(0.35, 0.25, 0.95);
    for (int i = 0; i < 8; ++i)
        corners[i] = o + a * double(i & 1) + b * double((i >> 1) & 1) + c * double((i >> 2) & 1);
}

/** The unit cube's six faces, each divided into n x n quads coloured as a checkerboard (each
 *  face its own pair of colours), tessellated finely enough to bend. */
inline osg::ref_ptr<osg::Geometry> createCheckeredCube(int n = 8, int subdivide = 4)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> normals = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec4Array> colours = new osg::Vec4Array;
    osg::ref_ptr<osg::DrawElementsUInt> triangles = new osg::DrawElementsUInt(GL_TRIANGLES);
    const osg::Vec4 tints[6] = {{0.90f, 0.35f, 0.30f, 1.0f}, {0.30f, 0.65f, 0.90f, 1.0f},
                                {0.40f, 0.80f, 0.40f, 1.0f}, {0.95f, 0.75f, 0.30f, 1.0f},
                                {0.70f, 0.45f, 0.85f, 1.0f}, {0.35f, 0.80f, 0.75f, 1.0f}};
    // Face f: origin o, edges eu and ev (eu x ev points out of the cube).
    const osg::Vec3 faces[6][3] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}};
    const int cells = n * subdivide; // quads per edge; each checker square is subdivide^2 quads
    for (int f = 0; f < 6; ++f)
    {
        const osg::Vec3 &o = faces[f][0], &eu = faces[f][1], &ev = faces[f][2];
        const osg::Vec3 normal = eu ^ ev;
        for (int b = 0; b < cells; ++b)
            for (int a = 0; a < cells; ++a)
            {
                const bool dark = ((a / subdivide) + (b / subdivide)) % 2 == 1;
                const osg::Vec4 colour = dark
                                             ? osg::Vec4(tints[f].x() * 0.55f, tints[f].y() * 0.55f,
                                                         tints[f].z() * 0.55f, 1.0f)
                                             : tints[f];
                const unsigned int first = v->size();
                for (int corner = 0; corner < 4; ++corner)
                {
                    const float u = float(a + (corner & 1)) / cells;
                    const float w = float(b + (corner >> 1)) / cells;
                    v->push_back(o + eu * u + ev * w);
                    normals->push_back(normal);
                    colours->push_back(colour);
                }
                for (unsigned int i : {0u, 1u, 3u, 0u, 3u, 2u})
                    triangles->push_back(first + i);
            }
    }
    osg::ref_ptr<osg::Geometry> cube = new osg::Geometry;
    cube->setVertexArray(v.get());
    cube->setNormalArray(normals.get(), osg::Array::BIND_PER_VERTEX);
    cube->setColorArray(colours.get(), osg::Array::BIND_PER_VERTEX);
    cube->addPrimitiveSet(triangles.get());
    return cube;
}

/** The twelve edges of the cuboid and its eight corners as points, unlit, in the parent space:
 *  where the corners went (the edges are straight lines between them). */
inline osg::ref_ptr<osg::Geometry> createCornerFrame(const osg::Vec3d corners[8],
                                                     const osg::Vec4& colour)
{
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int i = 0; i < 8; ++i)
        v->push_back(osg::Vec3(corners[i]));
    osg::ref_ptr<osg::DrawElementsUShort> edges = new osg::DrawElementsUShort(GL_LINES);
    for (int i = 0; i < 8; ++i)
        for (int bit = 1; bit < 8; bit <<= 1)
            if (!(i & bit))
            {
                edges->push_back(i);
                edges->push_back(i | bit);
            }
    osg::ref_ptr<osg::Geometry> frame = new osg::Geometry;
    frame->setVertexArray(v.get());
    osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array(1);
    (*c)[0] = colour;
    frame->setColorArray(c.get(), osg::Array::BIND_OVERALL);
    frame->addPrimitiveSet(edges.get());
    frame->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, 8));
    osg::StateSet* state = frame->getOrCreateStateSet();
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    state->setAttributeAndModes(new osg::LineWidth(2.0f));
    state->setAttributeAndModes(new osg::Point(7.0f));
    return frame;
}

/** One figure: the cube under its TrilinearTransform, with the frame of the corners. */
struct Figure
{
    osg::ref_ptr<osg::Group> root;
    osgTrilinear::TrilinearTransform* transform = nullptr; ///< unit cube -> the corners
    osg::Vec3d corners[8];                                 ///< the corners it was built with
};

/** The checkered unit cube (the transform's default domain) under a TrilinearTransform with
 *  the given corners, beside the frame of those corners. */
inline Figure createFigure(const osg::Vec3d corners[8])
{
    Figure figure;
    osg::ref_ptr<osgTrilinear::TrilinearTransform> transform = new osgTrilinear::TrilinearTransform;
    transform->setCorners(corners);
    transform->addChild(createCheckeredCube().get());
    figure.transform = transform.get();
    for (int i = 0; i < 8; ++i)
        figure.corners[i] = corners[i];

    // A key light from the upper left beside the viewer's headlight.
    osg::ref_ptr<osg::LightSource> light = examples::makeKeyLight(
        osg::Vec4(-0.4f, -0.8f, 0.9f, 0.0f), osg::Vec4(0.4f, 0.4f, 0.37f, 1.0f), 0.5f, 0.05f);
    figure.root = light.get();
    figure.root->addChild(transform.get());
    figure.root->addChild(createCornerFrame(corners, osg::Vec4(1.0f, 1.0f, 0.85f, 1.0f)).get());

    examples::setVertexColourMaterial(*figure.root->getOrCreateStateSet(), 0.25f, 32.0f);
    return figure;
}

/** An oblique view from the front right, above (z up), that frames the corners for aspect. */
inline void computeView(const osg::Vec3d corners[8], double fovy, double aspect, osg::Vec3d& eye,
                        osg::Vec3d& centre, osg::Vec3d& up)
{
    osg::BoundingBoxd box;
    for (int i = 0; i < 8; ++i)
        box.expandBy(corners[i]);
    centre = box.center();
    const double radius = 0.5 * (box._max - box._min).length();
    const double halfV = std::tan(osg::DegreesToRadians(fovy) / 2.0);
    const double half = std::min(halfV, halfV * aspect);
    const double distance = 1.08 * radius / std::sin(std::atan(half));
    const double elevation = osg::DegreesToRadians(28.0), azimuth = osg::DegreesToRadians(-58.0);
    eye = centre + osg::Vec3d(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation)) *
                       distance;
    up = osg::Vec3d(0.0, 0.0, 1.0);
}

/** How the headless renderer shows the scene: width x height, the view of computeView(). */
inline osgTrilinear::RenderOptions renderOptions(const osg::Vec3d corners[8], int width, int height)
{
    examples::View view;
    computeView(corners, Fovy, double(width) / height, view.eye, view.centre, view.up);
    return examples::renderOptions(width, height, Fovy, Background, view);
}

} // namespace cuboid
