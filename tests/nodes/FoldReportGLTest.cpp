// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// A lattice that folds over (a control cell turned inside out) is reported when culled: one
// osg::notify warning per node naming the first folded cell, and DeformationStatistics::
// foldedLattices counts it. A lattice mirrored as a whole, or merely bent, is not a fold.
#include "NodeTestUtil.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>

#include <osg/Geode>
#include <osg/ShapeDrawable>

#include <gtest/gtest.h>

using namespace osgTrilinear;
using nodetest::ScopedNotifyCapture;

namespace
{

// A 3 x 1 x 1 lattice over [0,3] x [0,1] x [0,1] around a box, its points moved by move(i, j, k).
template <typename Move> osg::ref_ptr<DeformationGrid> lattice(Move move)
{
    osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
    g->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 3.0, 1.0, 1.0));
    g->setResolution(3, 1, 1);
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 1; ++j)
            for (int i = 0; i <= 3; ++i)
                g->setControlPoint(i, j, k, move(i, j, k, osg::Vec3d(i, j, k)));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(1.5f, 0.5f, 0.5f), 0.5f)));
    g->addChild(geode.get());
    g->setName("lattice");
    return g;
}

unsigned int folds()
{
    return getDeformationStatistics().foldedLattices;
}

void renderTwice(osg::Node* scene)
{
    RenderOptions options;
    options.width = 32;
    options.height = 32;
    osg::ref_ptr<HeadlessViewer> viewer = new HeadlessViewer(options);
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(scene);
    viewer->renderFrame();
    viewer->renderFrame();
}

} // namespace

TEST(FoldReportGLTest, FoldedLatticeIsReportedOnceAndCounted)
{
    // The column of points i = 2 pushed behind i = 1 (x 0.5 instead of 2): cells 1 and 2 turn
    // inside out along x; cell (1, 0, 0) is the first, x fastest. The bulge keeps it non-linear.
    osg::ref_ptr<DeformationGrid> g = lattice(
        [](int i, int j, int k, osg::Vec3d p)
        {
            if (i == 2)
                p.x() = 0.5;
            if (i == 3 && j == 1 && k == 1)
                p += osg::Vec3d(0.0, 0.3, 0.2);
            return p;
        });
    ASSERT_FALSE(g->isLinear());
    const unsigned int before = folds();
    ScopedNotifyCapture capture;
    renderTwice(g.get());
    EXPECT_TRUE(capture->mentions("folds over at control cell (1, 0, 0)"))
        << "the first folded cell named";
    EXPECT_TRUE(capture->mentions("\"lattice\"")) << "the node named";
    // What to change (issue 33): the cell's lattice points, and the bend and wrap case.
    EXPECT_TRUE(capture->mentions("To change: move the control points of that cell (lattice "
                                  "points 1..2, 0..1, 0..1)"));
    EXPECT_TRUE(capture->mentions("a smaller angle or a larger radius"));
    unsigned int warnings = 0;
    for (const std::string& m : capture->messages)
        warnings += m.find("folds over") != std::string::npos ? 1u : 0u;
    EXPECT_EQ(warnings, 1u) << "once per node, not per frame";
    EXPECT_EQ(folds(), before + 1) << "one revision of one grid";

    // A new revision, still folded: counted, not said again.
    g->setControlPoint(0, 0, 0, osg::Vec3d(-0.1, 0.0, 0.0));
    renderTwice(g.get());
    EXPECT_EQ(folds(), before + 2);
    warnings = 0;
    for (const std::string& m : capture->messages)
        warnings += m.find("folds over") != std::string::npos ? 1u : 0u;
    EXPECT_EQ(warnings, 1u);
}

TEST(FoldReportGLTest, MirroredOrBentLatticeIsNoFold)
{
    // Mirrored in x as a whole (every determinant negative), with a bulge; and bent upwards.
    osg::ref_ptr<DeformationGrid> mirrored = lattice(
        [](int i, int j, int k, osg::Vec3d p)
        {
            p.x() = -p.x();
            if (i == 3 && j == 1 && k == 1)
                p += osg::Vec3d(0.0, 0.3, 0.2);
            return p;
        });
    osg::ref_ptr<DeformationGrid> bent = lattice(
        [](int i, int, int, osg::Vec3d p)
        {
            p.z() += 0.2 * (i - 1.5) * (i - 1.5);
            return p;
        });
    ASSERT_FALSE(mirrored->isLinear());
    ASSERT_FALSE(bent->isLinear());
    const unsigned int before = folds();
    ScopedNotifyCapture capture;
    renderTwice(mirrored.get());
    renderTwice(bent.get());
    EXPECT_FALSE(capture->mentions("folds over"));
    EXPECT_EQ(folds(), before);
}
