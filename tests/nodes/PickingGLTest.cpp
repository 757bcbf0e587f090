// SPDX-License-Identifier: MIT
// Picking deformed content: rays through pixels where the deformed object is drawn hit it, with
// the original drawable, the world point on the deformed surface and the local point before
// deformation; rays through its rest pose, where nothing is drawn, miss.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Intersection>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>
#include <osgTrilinear/math/Inverse>

#include <support/ImageCompare.h>
#include <support/TestScenes.h>

#include <osg/Geode>
#include <osg/Geometry>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/PolytopeIntersector>

#include <gtest/gtest.h>

#include <cmath>

using namespace osgTrilinear;

namespace
{

const osg::Vec4ub Background(51, 51, 102, 255);

struct PickScene
{
    osg::ref_ptr<osg::Geometry> geometry =
        testsupport::makeSphere(osg::Vec3(0, 0, 0), 1.0f, 48, 24);
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    osg::ref_ptr<HeadlessViewer> viewer;
    osg::ref_ptr<osg::Image> image;

    /** directChild: the geometry is the grid's child itself (no Geode), as OSG 3.6 allows. */
    explicit PickScene(bool directChild = false)
    {
        // A bend that also moves the sphere well away from its rest pose.
        namespace m = osgTrilinear::math;
        const m::Box box(m::Vec3(-1.2), m::Vec3(1.2));
        const m::Function f = [bend = m::bend(box, m::Axis::X, 1.2)](const m::Vec3& q)
        { return bend(q) + m::Vec3(2.2, 0.0, 0.9); };
        m::Grid g;
        EXPECT_TRUE(m::Grid::sample(m::IVec3(8, 8, 8), box, f, g).ok());
        grid->setGrid(g);
        EXPECT_FALSE(grid->isLinear());
        if (directChild)
            grid->addChild(geometry.get());
        else
        {
            osg::ref_ptr<osg::Geode> geode = new osg::Geode;
            geode->addDrawable(geometry.get());
            grid->addChild(geode.get());
        }

        RenderOptions o;
        o.width = 200;
        o.height = 150;
        o.computeNearFar = false;
        o.zNear = 0.5;
        o.zFar = 100.0;
        o.viewMatrix = osg::Matrixd::lookAt(osg::Vec3d(1.0, -10.0, 2.0), osg::Vec3d(1.0, 0, 0.5),
                                            osg::Vec3d(0, 0, 1));
        viewer = new HeadlessViewer(o);
        viewer->setSceneData(grid.get());
        viewer->renderFrame();
        image = viewer->renderFrame().color;
    }

    // The nearest hit of the ray through pixel (x, y)'s centre; false when it hits nothing.
    bool pick(int x, int y, osgUtil::LineSegmentIntersector::Intersection& hit) const
    {
        osgUtil::LineSegmentIntersector::Intersections found;
        if (!viewer->getViewer()->computeIntersections(viewer->getCamera(),
                                                       osgUtil::Intersector::WINDOW,
                                                       float(x) + 0.5f, float(y) + 0.5f, found))
            return false;
        hit = *found.begin();
        return true;
    }

    // Where a world point lands in the window (pixel centre coordinates).
    osg::Vec2d project(const osg::Vec3d& p) const
    {
        const osg::Camera* c = viewer->getCamera();
        const osg::Vec3d w = p * c->getViewMatrix() * c->getProjectionMatrix() *
                             c->getViewport()->computeWindowMatrix();
        return osg::Vec2d(w.x(), w.y());
    }
};

} // namespace

TEST(PickingGLTest, RaysThroughTheDeformedObjectHitItWhereItIsDrawn)
{
    PickScene scene;
    ASSERT_TRUE(scene.image);
    const double size = scene.grid->getBound().radius();
    int hits = 0, tried = 0;
    double worstSurface = 0.0, worstUndeformed = 0.0, worstInverse = 0.0;
    for (int y = 2; y < scene.image->t(); y += 5)
        for (int x = 2; x < scene.image->s(); x += 5)
        {
            const osg::Vec4ub p = testsupport::pixelAt(*scene.image, x, y);
            const bool drawn = std::abs(int(p.r()) - Background.r()) > 8 ||
                               std::abs(int(p.g()) - Background.g()) > 8 ||
                               std::abs(int(p.b()) - Background.b()) > 8;
            // Skip the silhouette, where a pixel centre may miss while the pixel is partly covered.
            bool interior = drawn;
            for (int dy = -1; dy <= 1 && interior; ++dy)
                for (int dx = -1; dx <= 1 && interior; ++dx)
                {
                    const osg::Vec4ub q = testsupport::pixelAt(*scene.image, x + dx, y + dy);
                    interior = q != Background;
                }
            if (!interior)
                continue;
            ++tried;
            osgUtil::LineSegmentIntersector::Intersection hit;
            if (!scene.pick(x, y, hit))
                continue;
            ++hits;
            EXPECT_EQ(hit.drawable.get(), scene.geometry.get());
            ASSERT_EQ(hit.indexList.size(), 3u);
            // The world point lies on the deformed triangle: its corners deformed exactly.
            const osg::Vec3Array* v =
                static_cast<const osg::Vec3Array*>(scene.geometry->getVertexArray());
            osg::Vec3d onTriangle;
            for (int i = 0; i < 3; ++i)
                onTriangle +=
                    scene.grid->deform(osg::Vec3d((*v)[hit.indexList[i]])) * hit.ratioList[i];
            worstSurface =
                std::max(worstSurface, (hit.getWorldIntersectPoint() - onTriangle).length());
            // The local point before deformation, and the grid's inverse of the world point.
            osg::Vec3d local;
            ASSERT_TRUE(computeUndeformedPoint(hit, local));
            worstUndeformed =
                std::max(worstUndeformed,
                         (scene.grid->deform(local) - hit.getWorldIntersectPoint()).length());
            const osg::Vec3d w = hit.getWorldIntersectPoint();
            const math::InverseResult back =
                math::inverse(scene.grid->getGrid(), math::Vec3(w.x(), w.y(), w.z()));
            ASSERT_TRUE(back.converged());
            worstInverse =
                std::max(worstInverse,
                         (osg::Vec3d(back.local.x, back.local.y, back.local.z) - local).length());
            // And the hit projects back to the pixel it was picked through.
            const osg::Vec2d pixel = scene.project(w);
            EXPECT_NEAR(pixel.x(), x + 0.5, 0.05);
            EXPECT_NEAR(pixel.y(), y + 0.5, 0.05);
        }
    std::printf("picked %d of %d interior pixels; max distance to the deformed triangle %.3g, of "
                "deform(local) "
                "%.3g, local vs inverse %.3g (object size %.3g)\n",
                hits, tried, worstSurface, worstUndeformed, worstInverse, size);
    EXPECT_GT(tried, 50);
    EXPECT_EQ(hits, tried);
    EXPECT_LT(worstSurface, 1e-5 * size);
    // The drawn triangles are flat between deformed vertices; the curved map differs inside them.
    EXPECT_LT(worstUndeformed, 2e-2 * size);
    EXPECT_LT(worstInverse, 2e-2 * size);
}

TEST(PickingGLTest, TheRestPoseIsNotHitWhereNothingIsDrawn)
{
    PickScene scene;
    // Pixels covered by the undeformed sphere but not by the deformed one.
    const osg::BoundingSphere rest = scene.geometry->getBound();
    int probed = 0;
    for (int y = 0; y < scene.image->t(); y += 3)
        for (int x = 0; x < scene.image->s(); x += 3)
        {
            if (testsupport::pixelAt(*scene.image, x, y) != Background)
                continue;
            // Is the pixel inside the rest sphere's projection? Intersect the ray with the sphere.
            osg::Matrixd inverseMVPW;
            const osg::Camera* c = scene.viewer->getCamera();
            inverseMVPW.invert(c->getViewMatrix() * c->getProjectionMatrix() *
                               c->getViewport()->computeWindowMatrix());
            const osg::Vec3d a = osg::Vec3d(x + 0.5, y + 0.5, 0.0) * inverseMVPW;
            const osg::Vec3d b = osg::Vec3d(x + 0.5, y + 0.5, 1.0) * inverseMVPW;
            osg::Vec3d d = b - a;
            d.normalize();
            const osg::Vec3d oc = a - osg::Vec3d(rest.center());
            const double t = -(oc * d);
            if ((oc + d * t).length() > rest.radius() * 0.9)
                continue;
            ++probed;
            osgUtil::LineSegmentIntersector::Intersections found;
            EXPECT_FALSE(scene.viewer->getViewer()->computeIntersections(
                scene.viewer->getCamera(), osgUtil::Intersector::WINDOW, float(x) + 0.5f,
                float(y) + 0.5f, found))
                << "pixel " << x << "," << y;
        }
    EXPECT_GT(probed, 30);
}

TEST(PickingGLTest, PolytopeIntersectorHitsTheDeformedObject)
{
    PickScene scene;
    const osg::BoundingBoxd& box = scene.grid->getDeformedBox();
    // A thin box polytope around the deformed centre, and one around the rest centre.
    auto pick = [&scene](const osg::Vec3d& c)
    {
        osg::Polytope polytope;
        const double h = 0.15;
        polytope.add(osg::Plane(1, 0, 0, -(c.x() - h)));
        polytope.add(osg::Plane(-1, 0, 0, c.x() + h));
        polytope.add(osg::Plane(0, 0, 1, -(c.z() - h)));
        polytope.add(osg::Plane(0, 0, -1, c.z() + h));
        osg::ref_ptr<osgUtil::PolytopeIntersector> pi = new osgUtil::PolytopeIntersector(polytope);
        osgUtil::IntersectionVisitor iv(pi.get());
        scene.grid->accept(iv);
        return pi;
    };
    const osg::Vec3d deformedCentre = scene.grid->deform(osg::Vec3d(0, 0, 0));
    ASSERT_TRUE(box.contains(deformedCentre));
    osg::ref_ptr<osgUtil::PolytopeIntersector> atDeformed = pick(deformedCentre);
    ASSERT_TRUE(atDeformed->containsIntersections());
    for (const auto& hit : atDeformed->getIntersections())
        EXPECT_EQ(hit.drawable.get(), scene.geometry.get());
    EXPECT_FALSE(pick(osg::Vec3d(0, 0, 0))->containsIntersections());
}

TEST(PickingGLTest, HitsOnAGeometryThatIsTheDeformationsChildReportIt)
{
    PickScene scene(true);
    ASSERT_TRUE(scene.image);
    // Every 7th pixel of the drawn interior: each hit reports the application's geometry and
    // its path (not the picking copy's), the point on its deformed triangle.
    int hits = 0;
    for (int y = 3; y < scene.image->t(); y += 7)
        for (int x = 3; x < scene.image->s(); x += 7)
        {
            if (testsupport::pixelAt(*scene.image, x, y) == Background)
                continue;
            osgUtil::LineSegmentIntersector::Intersection hit;
            if (!scene.pick(x, y, hit))
                continue;
            ++hits;
            EXPECT_EQ(hit.drawable.get(), scene.geometry.get());
            ASSERT_FALSE(hit.nodePath.empty());
            EXPECT_EQ(hit.nodePath.back(), scene.geometry.get());
        }
    EXPECT_GT(hits, 20);
}
