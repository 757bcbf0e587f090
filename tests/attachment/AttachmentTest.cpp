// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The Attachment node on plain Geometry and MorphGeometry hosts: the grid follows the host in
// the next update, is rebuilt only when the host changes, and survives degenerate anchors.
#include "AttachmentTestUtil.h"

#include <osgTrilinear/attachment/AnchorPlacement>
#include <osgTrilinear/attachment/Attachment>

#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osgAnimation/MorphGeometry>

#include <limits>

using osgTrilinear::Anchor;
using osgTrilinear::AnchorFrame;
using osgTrilinear::Attachment;
using osgTrilinear::AttachmentHost;
using namespace attachtest;

namespace
{

struct PlaneScene
{
    osg::ref_ptr<osg::Group> root;
    osg::ref_ptr<osg::Geometry> host;
    osg::ref_ptr<WaveCallback> wave;
    osg::ref_ptr<Attachment> attachment;
    std::vector<osg::ref_ptr<Anchor>> anchors;
};

// A strip of 5 anchors along y = 1 (one per quad, inside the quad's lower-right triangle).
PlaneScene makePlaneScene(bool animated = true)
{
    PlaneScene s;
    s.root = new osg::Group;
    s.host = makePlane();
    s.wave = new WaveCallback;
    s.wave->frozen = !animated;
    s.host->setUpdateCallback(s.wave.get());
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(s.host.get());
    s.root->addChild(geode.get());
    const int n = 16;
    for (int q = 0; q < 5; ++q)
    {
        const unsigned int i = 2 + 3 * q, j = 4; // quad (i, j): a = j(n+1)+i, triangle a, b, d
        const unsigned int a = j * (n + 1) + i, b = a + 1, d = a + n + 2;
        s.anchors.push_back(
            new Anchor(a, b, d, osg::Vec3d(0.5, 0.3, 0.2), osg::Vec3d(0.2, 0.6, 0.2)));
    }
    s.attachment = new Attachment;
    s.attachment->setHost(s.host.get());
    s.attachment->setAnchors(s.anchors);
    s.attachment->setThickness(0.25);
    s.attachment->setOffset(0.05);
    s.attachment->setWidth(0.5);
    s.root->addChild(s.attachment.get());
    return s;
}

osg::Vec3d vertex(const osg::Geometry& g, unsigned int i)
{
    return osg::Vec3d((*static_cast<const osg::Vec3Array*>(g.getVertexArray()))[i]);
}

// The control points the issue defines, from reference frames of the host's current vertices.
std::vector<osg::Vec3d> expectedPoints(const PlaneScene& s)
{
    const Attachment& at = *s.attachment;
    return stripPoints(*s.host, s.anchors, at.getWidth(), at.getOffset(), at.getThickness());
}

} // namespace

TEST(AttachmentTest, GridIsTheAnchorLatticeWithThicknessAlongTheNormal)
{
    PlaneScene s = makePlaneScene(false);
    EXPECT_EQ(s.attachment->getResolution(), osg::Vec3i(4, 1, 1));
    EXPECT_EQ(s.attachment->getNumColumns(), 5u);
    EXPECT_EQ(s.attachment->getNumRows(), 1u);
    EXPECT_EQ(s.attachment->getAttachmentHost()->getKind(), AttachmentHost::GEOMETRY);
    update(s.root.get(), 1, 0.0);
    EXPECT_LE(maxDistance(s.attachment->getControlPoints(), expectedPoints(s)), 1e-12);
    // On the flat plane the normal is +z: the lower layer is 0.05 above the surface.
    for (const AnchorFrame& f : s.attachment->getFrames())
    {
        EXPECT_TRUE(f.valid());
        EXPECT_NEAR(f.normal.z(), 1.0, 1e-12);
    }
    EXPECT_NEAR(s.attachment->getControlPoint(0, 0, 0).z(), 0.05, 1e-12);
    EXPECT_NEAR(s.attachment->getControlPoint(0, 0, 1).z(), 0.30, 1e-12);
}

TEST(AttachmentTest, FramesFollowTheHostVerticesInTheNextUpdate)
{
    PlaneScene s = makePlaneScene(true);
    double worst = 0.0;
    for (unsigned int frame = 1; frame <= 12; ++frame)
    {
        const double t = 0.37 * frame;
        update(s.root.get(), frame, t);
        // The host moved this frame (its callback ran first): the grid already follows.
        EXPECT_NEAR(vertex(*s.host, 5).z(), wave(vertex(*s.host, 5).x(), 0.0, t), 1e-6);
        worst = std::max(worst, maxDistance(s.attachment->getControlPoints(), expectedPoints(s)));
    }
    EXPECT_LE(worst, 1e-12);
    EXPECT_EQ(s.attachment->getRebuildCount(), 12u);
}

TEST(AttachmentTest, StaticHostCausesNoGridRebuild)
{
    PlaneScene s = makePlaneScene(false);
    update(s.root.get(), 1, 0.0);
    const unsigned int revision = s.attachment->getRevision();
    const unsigned int rebuilds = s.attachment->getRebuildCount();
    EXPECT_EQ(rebuilds, 1u);
    for (unsigned int frame = 2; frame < 30; ++frame)
        update(s.root.get(), frame, 0.1 * frame);
    EXPECT_EQ(s.attachment->getRevision(), revision);
    EXPECT_EQ(s.attachment->getRebuildCount(), rebuilds);

    // One change of the host: exactly one rebuild, and a rebuild for a property change too.
    auto* v = static_cast<osg::Vec3Array*>(s.host->getVertexArray());
    (*v)[s.anchors[0]->getVertex(0)].z() += 0.1f;
    v->dirty();
    update(s.root.get(), 30, 3.0);
    update(s.root.get(), 31, 3.1);
    EXPECT_EQ(s.attachment->getRebuildCount(), rebuilds + 1);
    EXPECT_GT(s.attachment->getRevision(), revision);
    s.attachment->setThickness(0.5);
    update(s.root.get(), 32, 3.2);
    EXPECT_EQ(s.attachment->getRebuildCount(), rebuilds + 2);
}

TEST(AttachmentTest, HostTransformsAreFollowed)
{
    // The host under a transform, the attachment at the root: control points in the root space.
    PlaneScene s = makePlaneScene(false);
    osg::ref_ptr<osg::MatrixTransform> mt = new osg::MatrixTransform;
    const osg::Matrixd m =
        osg::Matrixd::rotate(0.5, osg::Z_AXIS) * osg::Matrixd::translate(1, 2, 3);
    mt->setMatrix(m);
    osg::ref_ptr<osg::Node> geode = s.root->getChild(0);
    s.root->replaceChild(geode.get(), mt.get());
    mt->addChild(geode.get());
    update(s.root.get(), 1, 0.0);
    std::vector<osg::Vec3d> expected = expectedPoints(s);
    for (osg::Vec3d& p : expected)
        p = p * m; // rigid: frames transform with the points
    EXPECT_LE(maxDistance(s.attachment->getControlPoints(), expected), 1e-9);
    // Moving the transform alone rebuilds the grid.
    const unsigned int rebuilds = s.attachment->getRebuildCount();
    mt->setMatrix(osg::Matrixd::translate(0, 0, 1));
    update(s.root.get(), 2, 0.0);
    EXPECT_EQ(s.attachment->getRebuildCount(), rebuilds + 1);
    s.attachment->setFollowHostTransforms(false);
    update(s.root.get(), 3, 0.0);
    EXPECT_LE(maxDistance(s.attachment->getControlPoints(), expectedPoints(s)), 1e-12);
}

TEST(AttachmentTest, DegenerateAnchorTriangleWarnsOnceAndGivesNoNaN)
{
    PlaneScene s = makePlaneScene(false);
    update(s.root.get(), 1, 0.0);
    const osg::Vec3d before = s.attachment->getControlPoint(1, 0, 1);
    // Collapse anchor 1's triangle onto a point.
    auto* v = static_cast<osg::Vec3Array*>(s.host->getVertexArray());
    const osg::Vec3 p = (*v)[s.anchors[1]->getVertex(0)];
    (*v)[s.anchors[1]->getVertex(1)] = p;
    (*v)[s.anchors[1]->getVertex(2)] = p;
    v->dirty();
    NotifyCapture capture;
    update(s.root.get(), 2, 0.0);
    (*v)[s.anchors[2]->getVertex(0)].z() += 0.01f; // another change: no second warning
    v->dirty();
    update(s.root.get(), 3, 0.0);
    EXPECT_NE(capture.text.find("degenerate triangle"), std::string::npos) << capture.text;
    EXPECT_EQ(capture.text.find("degenerate triangle"), capture.text.rfind("degenerate triangle"));
    EXPECT_EQ(s.attachment->getFrames()[1].status, AnchorFrame::DEGENERATE_TRIANGLE);
    for (const osg::Vec3d& q : s.attachment->getControlPoints())
        EXPECT_TRUE(finite(q));
    // The last valid frame is kept.
    EXPECT_LE((s.attachment->getControlPoint(1, 0, 1) - before).length(), 1e-12);
}

TEST(AttachmentTest, BadInputIsRefusedWithAWarning)
{
    NotifyCapture capture;
    osg::ref_ptr<Attachment> a = new Attachment;
    a->setAnchors(2, 2, {new Anchor, new Anchor, new Anchor});
    EXPECT_TRUE(a->getAnchors().empty());
    a->setAnchors({new Anchor, nullptr});
    EXPECT_TRUE(a->getAnchors().empty());
    a->setThickness(0.0);
    a->setWidth(-1.0);
    EXPECT_EQ(a->getThickness(), 1.0);
    EXPECT_EQ(a->getWidth(), 1.0);
    a->setThickness(-2e30); // finite, beyond math::MaxCoordinate
    a->setWidth(1e31);
    a->setOffset(std::numeric_limits<double>::infinity());
    a->setOffset(-1.5e30);
    EXPECT_EQ(a->getThickness(), 1.0);
    EXPECT_EQ(a->getWidth(), 1.0);
    EXPECT_EQ(a->getOffset(), 0.0);
    a->setOffset(-1e30); // the limit itself is accepted
    EXPECT_EQ(a->getOffset(), -1e30);
    EXPECT_FALSE(a->refresh()); // no host
    EXPECT_NE(capture.text.find("do not make a 2 x 2"), std::string::npos);
    EXPECT_NE(capture.text.find("null anchor"), std::string::npos);
    EXPECT_NE(capture.text.find("beyond +-1e30"), std::string::npos);
}

TEST(AttachmentTest, PatchAndSingleAnchorGrids)
{
    osg::ref_ptr<osg::Geometry> plane = makePlane();
    // A 3 x 2 patch over the texture rectangle [0.25, 0.75] x [0.25, 0.75] of the flat plane.
    std::vector<osg::ref_ptr<Anchor>> patch = osgTrilinear::placement::texCoordGrid(
        *plane, osg::Vec2d(0.25, 0.25), osg::Vec2d(0.75, 0.75), 3, 2);
    ASSERT_EQ(patch.size(), 6u);
    osg::ref_ptr<Attachment> a = new Attachment;
    a->setFollowHostTransforms(false);
    a->setHost(plane.get());
    a->setAnchors(3, 2, patch);
    a->setThickness(0.5);
    EXPECT_EQ(a->getResolution(), osg::Vec3i(2, 1, 1));
    ASSERT_TRUE(a->refresh());
    EXPECT_LE((a->getControlPoint(0, 0, 0) - osg::Vec3d(1.0, 0.5, 0.0)).length(), 1e-6);
    EXPECT_LE((a->getControlPoint(2, 1, 1) - osg::Vec3d(3.0, 1.5, 0.5)).length(), 1e-6);
    EXPECT_FALSE(a->refresh()); // nothing changed

    // One anchor: x from the tangent, y from the bitangent, both by the width.
    osg::ref_ptr<Attachment> one = new Attachment;
    one->setFollowHostTransforms(false);
    one->setHost(plane.get());
    one->setAnchors({patch[0]});
    one->setWidth(0.2);
    ASSERT_TRUE(one->refresh());
    EXPECT_EQ(one->getResolution(), osg::Vec3i(1, 1, 1));
    EXPECT_LE((one->getControlPoint(1, 1, 0) - osg::Vec3d(1.1, 0.6, 0.0)).length(), 1e-6);
}

TEST(AttachmentTest, MorphGeometryHostFollowsTheWeights)
{
    // A morph of the flat plane towards a raised copy (z = x / 4): the anchors ride the morph,
    // computed from the source and target with the current weights (hardware morphs included).
    osg::ref_ptr<osg::Geometry> plane = makePlane();
    osg::ref_ptr<osgAnimation::MorphGeometry> morph = new osgAnimation::MorphGeometry(*plane);
    osg::ref_ptr<osg::Geometry> target = makePlane();
    auto* tv = static_cast<osg::Vec3Array*>(target->getVertexArray());
    for (osg::Vec3& p : *tv)
        p.z() = p.x() / 4.0f;
    morph->addMorphTarget(target.get(), 0.0f);
    osg::ref_ptr<Attachment> a = new Attachment;
    a->setFollowHostTransforms(false);
    a->setHost(morph.get());
    ASSERT_EQ(a->getAttachmentHost()->getKind(), AttachmentHost::MORPH_GEOMETRY);
    const int n = 16;
    const unsigned int base = 4 * (n + 1) + 8; // quad (8, 4): triangle base, base+1, base+n+2
    a->setAnchors(
        {new Anchor(base, base + 1, base + n + 2, osg::Vec3d(1, 1, 1), osg::Vec3d(0, 1, 0))});
    a->setThickness(0.1);
    ASSERT_TRUE(a->refresh());
    const osg::Vec3d flat = a->getFrames()[0].origin;
    EXPECT_NEAR(flat.z(), 0.0, 1e-9);
    EXPECT_FALSE(a->refresh());

    for (float w : {0.25f, 0.5f, 1.0f})
    {
        morph->setWeight(0, w);
        ASSERT_TRUE(a->refresh()) << w;
        const AnchorFrame& f = a->getFrames()[0];
        // NORMALIZED: (1 - w) source + w target; the slope of the plane is w / 4.
        EXPECT_NEAR(f.origin.z(), w * f.origin.x() / 4.0, 1e-6);
        const osg::Vec3d expectedNormal =
            osg::Vec3d(-w / 4.0, 0.0, 1.0) / std::sqrt(1.0 + w * w / 16.0);
        EXPECT_LE((f.normal - expectedNormal).length(), 1e-6);
        EXPECT_FALSE(a->refresh());
    }
    // RELATIVE: the target is an offset, source + w target.
    morph->setMethod(osgAnimation::MorphGeometry::RELATIVE);
    morph->setWeight(0, 0.5f);
    ASSERT_TRUE(a->refresh());
    const osg::Vec3d expected = flat + osg::Vec3d(flat.x(), flat.y(), flat.x() / 4.0) * 0.5;
    EXPECT_LE((a->getFrames()[0].origin - expected).length(), 1e-6);
}

TEST(AttachmentTest, CubicInterpolationDrivesASmoothGridThroughTheAnchors)
{
    // Anchors on the waving plane drive a Catmull-Rom grid: the refresh keeps the interpolation,
    // the lattice is still the anchors' (Catmull-Rom interpolates its control points), and half
    // way between two inner columns the attachment is the Catmull-Rom midpoint of four of them,
    // (-P0 + 9 P1 + 9 P2 - P3) / 16, written out here.
    PlaneScene s = makePlaneScene(true);
    s.attachment->setInterpolation(osgTrilinear::DeformationGrid::CATMULL_ROM);
    update(s.root.get(), 1, 0.7);
    ASSERT_EQ(s.attachment->getInterpolation(), osgTrilinear::DeformationGrid::CATMULL_ROM);
    EXPECT_LE(maxDistance(s.attachment->getControlPoints(), expectedPoints(s)), 1e-12);

    const osg::BoundingBoxd domain = s.attachment->getDomain();
    const osg::Vec3d size = domain._max - domain._min;
    const auto local = [&](double i, double j, double k)
    { return domain._min + osg::Vec3d(size.x() * i / 4.0, size.y() * j, size.z() * k); };
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 1; ++j)
        {
            // Between columns 1 and 2: neighbours 0..3; at the nodes the grid is the point.
            const auto p = [&](int i) { return s.attachment->getControlPoint(i, j, k); };
            const osg::Vec3d midpoint = (-p(0) + p(1) * 9.0 + p(2) * 9.0 - p(3)) / 16.0;
            EXPECT_LE((s.attachment->deform(local(1.5, j, k)) - midpoint).length(), 1e-9);
            EXPECT_LE((s.attachment->deform(local(2.0, j, k)) - p(2)).length(), 1e-9);
        }

    // The host moves: the next update rebuilds the cubic grid from the moved anchors.
    update(s.root.get(), 2, 1.3);
    EXPECT_EQ(s.attachment->getInterpolation(), osgTrilinear::DeformationGrid::CATMULL_ROM);
    EXPECT_LE(maxDistance(s.attachment->getControlPoints(), expectedPoints(s)), 1e-12);
}

TEST(AttachmentTest, GridEditsAreOverwrittenAtTheNextRefreshAndTheAnchorsSayWhatTheyHold)
{
    // The grid setters are a DeformationGrid's (no longer refused): they change the grid, and the
    // driver writes the anchors' grid back at its next refresh, the host unchanged.
    PlaneScene s = makePlaneScene(false);
    ASSERT_TRUE(s.attachment->refresh());
    const osg::Vec3i res = s.attachment->getResolution();
    const std::vector<osg::Vec3d> points = s.attachment->getControlPoints();
    EXPECT_FALSE(s.attachment->refresh()); // nothing changed
    NotifyCapture capture;
    s.attachment->setResolution(7, 7, 7);
    EXPECT_EQ(s.attachment->getResolution(), osg::Vec3i(7, 7, 7));
    ASSERT_TRUE(s.attachment->refresh());
    EXPECT_EQ(s.attachment->getResolution(), res);
    EXPECT_EQ(s.attachment->getControlPoints(), points);
    s.attachment->setControlPoint(0, 0, 0, osg::Vec3d(9, 9, 9));
    EXPECT_EQ(s.attachment->getControlPoint(0, 0, 0), osg::Vec3d(9, 9, 9));
    update(s.root.get(), 1, 0.0); // the update traversal refreshes too
    EXPECT_EQ(s.attachment->getControlPoints(), points);
    osgTrilinear::DeformationGrid& asGrid = *s.attachment;
    asGrid.resetToIdentity();
    ASSERT_TRUE(s.attachment->refresh());
    EXPECT_EQ(s.attachment->getControlPoints(), points);
    osgTrilinear::math::Grid identity;
    s.attachment->setGrid(identity);
    ASSERT_TRUE(s.attachment->refresh());
    EXPECT_EQ(s.attachment->getResolution(), res);
    EXPECT_EQ(s.attachment->getControlPoints(), points);
    EXPECT_TRUE(capture.text.empty()) << capture.text;
    // A property of the driver still rebuilds the grid.
    s.attachment->setThickness(0.5);
    ASSERT_TRUE(s.attachment->refresh());
    EXPECT_NE(s.attachment->getControlPoints(), points);

    // The accessors named for what they hold, and the former names, agree.
    const Anchor& a = *s.anchors[2];
    for (unsigned int i = 0; i < 3; ++i)
        EXPECT_EQ(a.getVertexIndex(i), a.getVertex(i));
    EXPECT_EQ(a.getBarycentric(), a.getPosition());
    EXPECT_EQ(a.getTangentBarycentric(), a.getTangentPoint());
    osg::ref_ptr<Anchor> b = new Anchor;
    b->setBarycentric(osg::Vec3d(1.0, 2.0, 1.0)); // kept as given (normalised where used)
    b->setTangentBarycentric(osg::Vec3d(0.0, 0.0, 1.0));
    b->setBarycentric(osg::Vec3d(1.0, -1.0, 0.0)); // sums to zero: refused
    EXPECT_EQ(b->getBarycentric(), osg::Vec3d(1.0, 2.0, 1.0));
    EXPECT_EQ(b->getTangentBarycentric(), osg::Vec3d(0.0, 0.0, 1.0));
}
