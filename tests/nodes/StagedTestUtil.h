// SPDX-License-Identifier: MIT
// What the staged-evaluation GL tests share (StagedEvaluationGLTest.cpp,
// LargeCoordinatesGLTest.cpp): chains of nested deformations with their exact nested evaluation,
// and the read-back of their deformed points from the GPU.
#pragma once

#include <osgTrilinear/Capabilities>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <support/ImageCompare.h>
#include <support/TestScenes.h>
#include <support/VertexReadback.h>

#include "NodeTestUtil.h"

#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

namespace stagedtest
{

using namespace osgTrilinear;
namespace m = osgTrilinear::math;

const int Side = 32; // read-back image side: Side * Side points

inline osg::ref_ptr<DeformationGrid> sampled(const m::Box& box, const m::IVec3& res,
                                             const m::Function& f)
{
    m::Grid g;
    EXPECT_TRUE(m::Grid::sample(res, box, f, g).ok());
    osg::ref_ptr<DeformationGrid> node = new DeformationGrid;
    node->setGrid(g);
    return node;
}

// A non-linear cuboid over box: its corners pushed about (a taper and a shear of one corner).
inline osg::ref_ptr<TrilinearTransform> bentCuboid(const osg::BoundingBoxd& box, double amount)
{
    osg::ref_ptr<TrilinearTransform> t = testsupport::bentCuboid(box, amount, 0.3);
    EXPECT_FALSE(t->isLinear());
    return t;
}

// A chain of nodes, root first; the leaf content goes below the last one.
struct Chain
{
    std::vector<osg::ref_ptr<osg::Group>> nodes;
    osg::BoundingBoxd leafBox; // where the leaf points are drawn from (local to the last node)

    osg::Group* root() const { return nodes.front().get(); }

    // The exact nested evaluation: each node's own map, innermost first.
    osg::Vec3d evaluate(osg::Vec3d x) const
    {
        for (auto it = nodes.rbegin(); it != nodes.rend(); ++it)
        {
            if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(it->get()))
                x = d->deform(x);
            else if (const osg::MatrixTransform* mt =
                         dynamic_cast<const osg::MatrixTransform*>(it->get()))
                x = x * mt->getMatrix();
        }
        return x;
    }

    void link()
    {
        for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
            nodes[i]->addChild(nodes[i + 1].get());
    }
};

const m::Box OuterBox(m::Vec3(-2.0, -2.0, -1.0), m::Vec3(2.0, 2.0, 1.0));
const osg::BoundingBoxd UnitBox(-1.0, -1.0, -0.5, 1.0, 1.0, 0.5);

inline osg::ref_ptr<osg::Group> outerGrid()
{
    return sampled(OuterBox, m::IVec3(8, 8, 2), m::bend(OuterBox, m::Axis::X, 0.9)).get();
}

inline osg::ref_ptr<osg::Group> matrix(const osg::Matrixd& mat)
{
    return new osg::MatrixTransform(mat);
}

// Depth = the number of non-linear deformations on the path.
inline Chain chainOfDepth(int depth)
{
    Chain c;
    const osg::Matrixd tilt =
        osg::Matrixd::rotate(0.3, osg::Vec3d(0, 0, 1)) * osg::Matrixd::translate(0.1, -0.1, 0.05);
    const m::Box innerBox(m::Vec3(-1.0, -1.0, -0.5), m::Vec3(1.0, 1.0, 0.5));
    c.nodes.push_back(outerGrid());
    if (depth >= 2)
    {
        c.nodes.push_back(matrix(tilt));
        c.nodes.push_back(bentCuboid(UnitBox, 1.0).get());
    }
    if (depth >= 3)
        c.nodes.push_back(
            sampled(innerBox, m::IVec3(4, 4, 2), m::twist(innerBox, m::Axis::Z, 0.8)).get());
    if (depth >= 4)
    {
        c.nodes.push_back(matrix(osg::Matrixd::scale(0.9, 0.9, 0.9)));
        c.nodes.push_back(bentCuboid(UnitBox, 0.6).get());
    }
    c.nodes.push_back(matrix(osg::Matrixd::translate(0.05, 0.0, 0.0))); // linear below the last
    c.leafBox = osg::BoundingBoxd(-0.9, -0.9, -0.45, 0.85, 0.9, 0.45);
    c.link();
    return c;
}

struct Readback
{
    osg::ref_ptr<osg::Camera> camera;
    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Vec3Array> points;
};

// Points inside the leaf box drawn by a program that writes the deformed eye position (identity
// view and projection: eye space = world space) into a float image.
inline Readback makeReadback(const Chain& chain, unsigned int seed,
                             DeformationNode::EvaluationMode mode = DeformationNode::PRECISE)
{
    Readback r;
    std::mt19937 rng(seed);
    const osg::BoundingBoxd& b = chain.leafBox;
    std::uniform_real_distribution<double> ux(b.xMin(), b.xMax()), uy(b.yMin(), b.yMax()),
        uz(b.zMin(), b.zMax());
    r.points = new osg::Vec3Array;
    for (int i = 0; i < Side * Side; ++i)
        r.points->push_back(osg::Vec3(ux(rng), uy(rng), uz(rng)));
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setVertexArray(r.points.get());
    g->addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(r.points->size())));
    g->setCullingActive(false);
    g->getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(mode, testsupport::ReadbackValue::Position, Side).get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    chain.nodes.back()->addChild(geode.get());

    r.camera = testsupport::makeReadbackCamera(r.image, Side);
    r.camera->addChild(chain.root());
    return r;
}

// The largest distance between the GPU's and the exact nested positions (in eye space: through
// the read-back camera's view matrix, in double), over the diagonal of the exact positions' box.
inline double relativeReadbackError(const Chain& chain, const Readback& r)
{
    osg::BoundingBoxd box;
    double worst = 0.0;
    const osg::Matrixd view = r.camera->getViewMatrix();
    for (int i = 0; i < Side * Side; ++i)
    {
        const osg::Vec3d expected = chain.evaluate(osg::Vec3d((*r.points)[i])) * view;
        const osg::Vec3d got = testsupport::readbackAt(*r.image, i);
        box.expandBy(expected);
        worst = std::max(worst, (got - expected).length());
    }
    return worst / box.radius() / 2.0;
}

inline RenderOptions smallView()
{
    RenderOptions o;
    o.width = 32;
    o.height = 32;
    return o;
}

// Two frames (the second with every path's stages in place), then the relative error; 1 when no
// context could be made (so that the test fails).
inline double renderAndCompare(const Chain& chain, const Readback& r)
{
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(smallView());
    EXPECT_TRUE(viewer->valid());
    if (!viewer->valid())
        return 1.0;
    viewer->setSceneData(r.camera.get());
    viewer->renderFrame();
    viewer->renderFrame();
    return relativeReadbackError(chain, r);
}

} // namespace stagedtest
