// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The per-node composition settings (issue 15) reach the cull step's composition, and what it
// reached is readable in DeformationStatistics: nested non-linear grids composed with the default
// tolerance, a coarser one and a cap that stops the refinement.

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include "StagedTestUtil.h"
#include "support/TestScenes.h"

#include <osg/Geode>

#include <gtest/gtest.h>

namespace m = osgTrilinear::math;
using osgTrilinear::DeformationGrid;
using osgTrilinear::DeformationStatistics;

namespace
{

using stagedtest::sampled;

// Three non-linear levels: the outer grid is the outer stage, the middle one the inner stage of
// its path; the innermost one is composed with the middle one on the CPU (its settings apply).
struct Nested
{
    osg::ref_ptr<DeformationGrid> outer, middle, inner;
    osg::ref_ptr<osg::Group> root = new osg::Group;

    Nested()
    {
        const m::Box box(m::Vec3(-1.0), m::Vec3(1.0));
        outer = sampled(box, m::IVec3(8, 2, 2), m::bend(box, m::Axis::X, 0.6));
        middle = sampled(box, m::IVec3(6, 2, 2), m::bend(box, m::Axis::Y, 0.5));
        inner = sampled(box, m::IVec3(2, 2, 2), m::twist(box, m::Axis::X, 0.5));
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(testsupport::makeLatLongSphere(0.9f, 16, 8).get());
        inner->addChild(geode.get());
        middle->addChild(inner.get());
        outer->addChild(middle.get());
        root->addChild(outer.get());
    }
};

// The statistics of the compositions one frame makes after a change.
DeformationStatistics frameAfter(osgTrilinear::HeadlessViewer& viewer)
{
    osgTrilinear::resetDeformationStatistics();
    viewer.renderFrame();
    return osgTrilinear::getDeformationStatistics();
}

} // namespace

TEST(CompositionSettingsGLTest, ToleranceAndCapReachTheCompositionAndTheStatistics)
{
    Nested scene;
    osgTrilinear::RenderOptions o;
    o.width = 64;
    o.height = 48;
    o.captureColor = false;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(o);
    ASSERT_TRUE(viewer->valid());
    viewer->setSceneData(scene.root.get());

    const DeformationStatistics fine = frameAfter(*viewer);
    ASSERT_GE(fine.compositions, 1u);
    EXPECT_EQ(fine.cappedCompositions, 0u);
    EXPECT_GT(fine.largestCompositionError, 0.0);

    // A coarser tolerance on the inner node: a coarser composition, a larger error.
    scene.inner->setCompositionTolerance(5e-2);
    const DeformationStatistics coarse = frameAfter(*viewer);
    ASSERT_GE(coarse.compositions, 1u);
    EXPECT_EQ(coarse.cappedCompositions, 0u);
    EXPECT_GT(coarse.largestCompositionError, fine.largestCompositionError);

    // A cap of one cell per axis stops the refinement before the default tolerance is met.
    scene.inner->setCompositionTolerance(1e-3);
    scene.inner->setMaxCompositionResolution(1);
    const DeformationStatistics capped = frameAfter(*viewer);
    ASSERT_GE(capped.compositions, 1u);
    EXPECT_GE(capped.cappedCompositions, 1u);
    EXPECT_GT(capped.largestCompositionError, fine.largestCompositionError);

    // Nothing changed: no composition, nothing counted.
    const DeformationStatistics still = frameAfter(*viewer);
    EXPECT_EQ(still.compositions, 0u);
    EXPECT_EQ(still.cappedCompositions, 0u);
    EXPECT_EQ(still.largestCompositionError, 0.0);
}
