// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Anchor frames: on a plane, on a curved analytic host (a cylinder), degenerate input.
#include "AttachmentTestUtil.h"

#include <osgTrilinear/attachment/Anchor>
#include <osgTrilinear/attachment/AnchorPlacement>

#include <cmath>
#include <cstdio>

using osgTrilinear::Anchor;
using osgTrilinear::AnchorFrame;
using namespace attachtest;

namespace
{

void expectNear(const osg::Vec3d& a, const osg::Vec3d& b, double tol, const char* what)
{
    EXPECT_LE((a - b).length(), tol) << what << ": (" << a.x() << ", " << a.y() << ", " << a.z()
                                     << ") vs (" << b.x() << ", " << b.y() << ", " << b.z() << ")";
}

} // namespace

TEST(AnchorTest, FrameOnARotatedPlaneIsTheAnalyticFrame)
{
    // The plane z = 0 rotated and moved: the frame is the rotated (x, y, z) frame.
    const osg::Matrixd m =
        osg::Matrixd::rotate(0.7, osg::Vec3d(1, 2, 3)) * osg::Matrixd::translate(1.0, -2.0, 0.5);
    const osg::Vec3d p0 = osg::Vec3d(0, 0, 0) * m, p1 = osg::Vec3d(2, 0, 0) * m,
                     p2 = osg::Vec3d(0, 3, 0) * m;
    // Position (0.5, 0.75, 0), tangent point (1.5, 0.75, 0): tangent along the plane's +x.
    const AnchorFrame f =
        Anchor::computeFrame(p0, p1, p2, osg::Vec3d(0.5, 0.25, 0.25), osg::Vec3d(0.0, 0.75, 0.25));
    ASSERT_TRUE(f.valid());
    const osg::Vec3d ex = osg::Matrixd::transform3x3(osg::Vec3d(1, 0, 0), m);
    const osg::Vec3d ey = osg::Matrixd::transform3x3(osg::Vec3d(0, 1, 0), m);
    const osg::Vec3d ez = osg::Matrixd::transform3x3(osg::Vec3d(0, 0, 1), m);
    expectNear(f.origin, osg::Vec3d(0.5, 0.75, 0) * m, 1e-12, "origin");
    expectNear(f.tangent, ex, 1e-12, "tangent");
    expectNear(f.bitangent, ey, 1e-12, "bitangent");
    expectNear(f.normal, ez, 1e-12, "normal");
    // Right-handed and orthonormal.
    expectNear(f.tangent ^ f.bitangent, f.normal, 1e-12, "t x b = n");
}

TEST(AnchorTest, TangentPointOffThePlaneIsProjectedIntoIt)
{
    // Barycentric coordinates always give a point in the plane; the frame of a host array whose
    // anchor names vertices in a different order flips the normal with the winding.
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    v->push_back(osg::Vec3(0, 0, 0));
    v->push_back(osg::Vec3(1, 0, 0));
    v->push_back(osg::Vec3(0, 1, 0));
    osg::ref_ptr<Anchor> ccw = new Anchor(0, 1, 2, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0));
    osg::ref_ptr<Anchor> cw = new Anchor(0, 2, 1, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 0, 1));
    const AnchorFrame a = ccw->computeFrame(*v), b = cw->computeFrame(*v);
    ASSERT_TRUE(a.valid() && b.valid());
    expectNear(a.normal, osg::Vec3d(0, 0, 1), 1e-12, "ccw normal");
    expectNear(b.normal, osg::Vec3d(0, 0, -1), 1e-12, "cw normal");
    expectNear(a.origin, osg::Vec3d(1.0 / 3, 1.0 / 3, 0), 1e-12, "centroid");
    expectNear(a.tangent, b.tangent, 1e-12, "same tangent point");
}

TEST(AnchorTest, FramesOnACylinderMatchTheAnalyticFrames)
{
    // A cylinder of radius 1 about z, 48 segments: the anchor normal is the triangle's normal,
    // which deviates from the surface normal by at most the half angle of a segment; the origin
    // lies within the chord's sagitta of the surface.
    const int segments = 48, rings = 8;
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= segments; ++s)
        {
            const double a = 2 * M_PI * s / segments;
            v->push_back(osg::Vec3(std::cos(a), std::sin(a), 2.0 * r / rings));
        }
    osg::ref_ptr<osg::DrawElementsUInt> t = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
        {
            const unsigned int a = r * (segments + 1) + s, b = a + 1, c = a + segments + 1,
                               d = c + 1;
            for (unsigned int e : {a, b, d, a, d, c})
                t->push_back(e);
        }
    g->setVertexArray(v.get());
    g->addPrimitiveSet(t.get());

    const double half = M_PI / segments, sagitta = 1.0 - std::cos(half);
    double worstAngle = 0.0, worstRadial = 0.0, worstTangent = 0.0;
    for (int k = 0; k < 40; ++k)
    {
        const double a = 0.1 + 2 * M_PI * k / 40.0, z = 0.2 + 1.6 * k / 40.0;
        const osg::Vec3d point(1.3 * std::cos(a), 1.3 * std::sin(a), z);
        osg::ref_ptr<Anchor> anchor =
            osgTrilinear::placement::nearestPoint(*g, point, osg::Vec3d(0, 0, 1));
        ASSERT_TRUE(anchor.valid());
        const AnchorFrame f = anchor->computeFrame(*v);
        ASSERT_TRUE(f.valid());
        const osg::Vec3d radial(std::cos(a), std::sin(a), 0.0);
        worstAngle = std::max(worstAngle, std::acos(std::min(1.0, f.normal * radial)));
        const double r = std::hypot(f.origin.x(), f.origin.y());
        worstRadial = std::max(worstRadial, 1.0 - r);
        // The analytic tangent of a direction along the axis is the axis.
        worstTangent = std::max(worstTangent, (f.tangent - osg::Vec3d(0, 0, 1)).length());
        expectNear(f.bitangent, f.normal ^ f.tangent, 1e-12, "bitangent");
    }
    std::printf("cylinder, %d segments: normal within %.3g rad (bound %.3g), origin within %.3g "
                "of the surface (sagitta %.3g), tangent within %.3g\n",
                segments, worstAngle, half, worstRadial, sagitta, worstTangent);
    EXPECT_LE(worstAngle, half * 1.0001);
    EXPECT_LE(worstRadial, sagitta * 1.0001);
    EXPECT_LE(worstTangent, 1e-9);
}

TEST(AnchorTest, DegenerateTrianglesAndCoincidentPointsAreReportedWithoutNaN)
{
    const osg::Vec3d a(0, 0, 0), b(1, 1, 1), c(2, 2, 2); // collinear
    AnchorFrame f = Anchor::computeFrame(a, b, c, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0));
    EXPECT_EQ(f.status, AnchorFrame::DEGENERATE_TRIANGLE);
    EXPECT_TRUE(finite(f.origin) && finite(f.normal) && finite(f.tangent));
    f = Anchor::computeFrame(a, a, a, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0));
    EXPECT_EQ(f.status, AnchorFrame::DEGENERATE_TRIANGLE);
    EXPECT_TRUE(finite(f.origin) && finite(f.normal) && finite(f.tangent));
    // A tiny but well-shaped triangle is not degenerate (the test is relative to its size).
    f = Anchor::computeFrame(a, osg::Vec3d(1e-8, 0, 0), osg::Vec3d(0, 1e-8, 0), osg::Vec3d(1, 1, 1),
                             osg::Vec3d(0, 1, 0));
    EXPECT_TRUE(f.valid());
    f = Anchor::computeFrame(a, osg::Vec3d(1, 0, 0), osg::Vec3d(0, 1, 0), osg::Vec3d(1, 1, 1),
                             osg::Vec3d(2, 2, 2));
    EXPECT_EQ(f.status, AnchorFrame::COINCIDENT_POINTS);
    EXPECT_TRUE(finite(f.tangent) && finite(f.bitangent));
    const double nan = std::nan("");
    f = Anchor::computeFrame(osg::Vec3d(nan, 0, 0), b, c, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0));
    EXPECT_EQ(f.status, AnchorFrame::INVALID_VERTEX);
    EXPECT_TRUE(finite(f.origin));

    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array(2);
    osg::ref_ptr<Anchor> past = new Anchor(0, 1, 2, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0));
    EXPECT_EQ(past->computeFrame(*v).status, AnchorFrame::INVALID_VERTEX);
}

TEST(AnchorTest, RefusedBarycentricCoordinatesAreWarnedAndIgnored)
{
    NotifyCapture capture;
    osg::ref_ptr<Anchor> a = new Anchor;
    a->setPosition(osg::Vec3d(1, -1, 0));
    a->setTangentPoint(osg::Vec3d(std::nan(""), 0, 0));
    EXPECT_EQ(a->getPosition(), osg::Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3));
    EXPECT_EQ(a->getTangentPoint(), osg::Vec3d(0, 1, 0));
    EXPECT_NE(capture.text.find("sum to zero"), std::string::npos);
    EXPECT_NE(capture.text.find("non-finite"), std::string::npos);
}
