// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// LatticeEditor (issue 13) driven by synthetic events through the viewer's osgGA::EventQueue:
// a press on a control point's screen position selects it; a drag of N pixels moves it by the
// displacement that the camera's field of view gives at the point's depth (written here from the
// perspective's definition, not with the editor's rays); undo restores the exact value; a falloff
// drag moves the neighbours by the falloff weights; axis drags keep the other coordinates.
#include "NodeTestUtil.h"

#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/lattice/LatticeEditor>

#include <osg/Viewport>

using namespace nodetest;
using namespace osgTrilinear;

namespace
{

const int Size = 96;
const double Fovy = 30.0;

struct EditScene
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<TrilinearTransform> outer = new TrilinearTransform;
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    osg::ref_ptr<LatticeCage> cage = new LatticeCage;
    osg::ref_ptr<LatticeEditor> editor;
    osg::ref_ptr<HeadlessViewer> viewer;
    osg::Matrixd view = osg::Matrixd::lookAt(osg::Vec3d(2.5, -7.0, 1.8), osg::Vec3d(0.1, 0.0, 0.0),
                                             osg::Vec3d(0.0, 0.0, 1.0));
    osg::Vec3d corners[8];
    osg::BoundingBoxd outerDomain{-2.0, -2.0, -2.0, 2.0, 2.0, 2.0};

    bool nested;

    explicit EditScene(bool nestedScene) : nested(nestedScene)
    {
        grid->setDomain(osg::BoundingBoxd(-1.0, -1.0, -1.0, 1.0, 1.0, 1.0));
        grid->setResolution(2, 2, 2);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(makeBlock(osg::BoundingBoxd(-1, -1, -1, 1, 1, 1), 2).get());
        grid->addChild(geode.get());
        for (unsigned int i = 0; i < 8; ++i)
            corners[i] = domainCorner(outerDomain, i);
        if (nested)
        {
            corners[7] += osg::Vec3d(0.6, 0.3, 0.5);
            corners[2] += osg::Vec3d(-0.3, 0.2, 0.1);
            outer->setDomain(outerDomain);
            outer->setCorners(corners);
            outer->addChild(grid.get());
            root->addChild(outer.get());
        }
        else
            root->addChild(grid.get());
        cage->setDeformation(grid.get());
        root->addChild(cage.get());

        RenderOptions o;
        o.width = o.height = Size;
        o.fovy = Fovy;
        o.computeNearFar = false;
        o.captureColor = false;
        o.viewMatrix = view;
        viewer = new HeadlessViewer(o);
        editor = new LatticeEditor(cage.get());
        viewer->getViewer()->addEventHandler(editor.get());
        viewer->setSceneData(root.get());
        osgGA::EventQueue* q = queue();
        q->setMouseInputRange(0.0f, 0.0f, float(Size), float(Size));
        viewer->renderFrame();
    }

    osgGA::EventQueue* queue() { return viewer->getViewer()->getEventQueue(); }

    osg::Vec3d toWorld(const osg::Vec3d& p) const
    {
        return nested ? referenceTrilinear(corners, toUnit(outerDomain, p)) : p;
    }

    // The window position (pixels from the lower left) through the camera's own matrices.
    osg::Vec2d pixelOf(const osg::Vec3d& world)
    {
        osg::Camera* c = viewer->getCamera();
        const osg::Vec3d w = world * c->getViewMatrix() * c->getProjectionMatrix() *
                             c->getViewport()->computeWindowMatrix();
        return osg::Vec2d(w.x(), w.y());
    }

    // Events take window y downwards (the event queue's default orientation).
    void press(const osg::Vec2d& p)
    {
        queue()->mouseButtonPress(float(p.x()), float(Size - p.y()), 1);
        viewer->renderFrame();
    }
    void dragTo(const osg::Vec2d& p)
    {
        queue()->mouseMotion(float(p.x()), float(Size - p.y()));
        viewer->renderFrame();
    }
    void release(const osg::Vec2d& p)
    {
        queue()->mouseButtonRelease(float(p.x()), float(Size - p.y()), 1);
        viewer->renderFrame();
    }
    void drag(unsigned int index, const osg::Vec2d& pixels)
    {
        const osg::Vec2d start = pixelOf(toWorld(grid->getControlPoints()[index]));
        press(start);
        dragTo(start + pixels * 0.5);
        dragTo(start + pixels);
        release(start + pixels);
    }

    // The world displacement of a drag of pixels in the plane facing the camera at world point p:
    // the perspective of fovy spans 2 |z| tan(fovy / 2) at eye depth z over the viewport height.
    osg::Vec3d expectedDisplacement(const osg::Vec3d& p, const osg::Vec2d& pixels) const
    {
        const double z = -(p * view).z();
        const double perPixel = 2.0 * z * std::tan(osg::DegreesToRadians(Fovy) / 2.0) / Size;
        const osg::Vec3d eye(pixels.x() * perPixel, pixels.y() * perPixel, 0.0);
        return osg::Matrixd::transform3x3(eye, osg::Matrixd::inverse(view));
    }
};

void expectVecNear(const osg::Vec3d& a, const osg::Vec3d& b, double tol, const std::string& what)
{
    EXPECT_NEAR(a.x(), b.x(), tol) << what;
    EXPECT_NEAR(a.y(), b.y(), tol) << what;
    EXPECT_NEAR(a.z(), b.z(), tol) << what;
}

} // namespace

TEST(LatticeEditor, PressOnProjectedPointSelectsIt)
{
    EditScene s(false);
    ASSERT_TRUE(s.viewer->valid());
    for (unsigned int n : {0u, 13u, 26u, 5u})
    {
        const osg::Vec2d p = s.pixelOf(s.grid->getControlPoints()[n]) + osg::Vec2d(1.5, -2.0);
        s.press(p);
        s.release(p);
        EXPECT_EQ(s.cage->getSelection(), std::set<unsigned int>{n}) << n;
    }
    // Far from every point: the selection is cleared.
    s.press(osg::Vec2d(1.0, 1.0));
    s.release(osg::Vec2d(1.0, 1.0));
    EXPECT_TRUE(s.cage->getSelection().empty());
}

TEST(LatticeEditor, DragMovesPointInViewPlaneAndUndoRestoresIt)
{
    EditScene s(false);
    ASSERT_TRUE(s.viewer->valid());
    const std::vector<osg::Vec3d> before = s.grid->getControlPoints();
    const unsigned int n = 17;
    const osg::Vec2d pixels(12.0, -7.0);
    s.drag(n, pixels);
    const std::vector<osg::Vec3d> after = s.grid->getControlPoints();
    expectVecNear(after[n], before[n] + s.expectedDisplacement(before[n], pixels), 1e-6,
                  "dragged"); // events carry float pixels
    for (std::size_t m = 0; m < after.size(); ++m)
        if (m != n)
            EXPECT_EQ(after[m], before[m]) << m;
    // The cage followed.
    expectVecNear(s.cage->getWorldPoints()[n], after[n], 1e-12, "cage");

    ASSERT_EQ(s.editor->getUndoCount(), 1u);
    s.queue()->keyPress('u');
    s.queue()->keyRelease('u');
    s.viewer->renderFrame();
    EXPECT_EQ(s.grid->getControlPoints()[n], before[n]);
    EXPECT_TRUE(s.editor->redo());
    EXPECT_EQ(s.grid->getControlPoints()[n], after[n]);
    EXPECT_TRUE(s.editor->undo());
    EXPECT_EQ(s.grid->getControlPoints(), before);

    // Snap back to rest after two edits.
    s.drag(4, osg::Vec2d(5.0, 9.0));
    s.drag(22, osg::Vec2d(-8.0, 3.0));
    EXPECT_NE(s.grid->getControlPoints(), before);
    s.cage->setSelection({});
    EXPECT_TRUE(s.editor->snapToRest());
    EXPECT_EQ(s.grid->getControlPoints(), before); // the identity lattice
}

TEST(LatticeEditor, FalloffDragMovesNeighboursByWeights)
{
    EditScene s(false);
    ASSERT_TRUE(s.viewer->valid());
    const double radius = 1.6;
    s.editor->setFalloffRadius(radius);
    const std::vector<osg::Vec3d> before = s.grid->getControlPoints();
    const unsigned int n = 13; // the centre
    s.drag(n, osg::Vec2d(-9.0, 10.0));
    const std::vector<osg::Vec3d> after = s.grid->getControlPoints();
    const osg::Vec3d d = after[n] - before[n];
    ASSERT_GT(d.length(), 0.1);
    unsigned int moved = 0;
    for (std::size_t m = 0; m < after.size(); ++m)
    {
        const double t = (before[m] - before[n]).length() / radius;
        const double w = t < 1.0 ? 1.0 - 3.0 * t * t + 2.0 * t * t * t : 0.0;
        expectVecNear(after[m] - before[m], d * w, 1e-12, "point " + std::to_string(m));
        moved += w > 0.0 ? 1 : 0;
    }
    EXPECT_EQ(moved, 1u + 6u + 12u); // distance 0, 1 and sqrt(2) < 1.6 <= sqrt(3)
}

TEST(LatticeEditor, AxisDragKeepsOtherCoordinates)
{
    EditScene s(false);
    ASSERT_TRUE(s.viewer->valid());
    const std::vector<osg::Vec3d> before = s.grid->getControlPoints();
    s.queue()->keyPress('x');
    s.drag(8, osg::Vec2d(10.0, 4.0));
    s.queue()->keyRelease('x');
    s.viewer->renderFrame();
    const osg::Vec3d after = s.grid->getControlPoints()[8];
    EXPECT_EQ(after.y(), before[8].y());
    EXPECT_EQ(after.z(), before[8].z());
    EXPECT_GT(after.x() - before[8].x(), 0.05); // the x axis points right on screen here
    // Its screen motion is the drag projected on the axis' screen direction.
    const osg::Vec2d p0 = s.pixelOf(before[8]), p1 = s.pixelOf(after);
    osg::Vec2d axis = s.pixelOf(before[8] + osg::Vec3d(1e-3, 0, 0)) - p0;
    axis.normalize();
    EXPECT_NEAR((p1 - p0).length(), osg::Vec2d(10.0, 4.0) * axis, 0.3);
    EXPECT_EQ(s.editor->getConstraint(), LatticeEditor::VIEW_PLANE);
}

TEST(LatticeEditor, NestedDragPutsPointUnderCursor)
{
    EditScene s(true);
    ASSERT_TRUE(s.viewer->valid());
    const unsigned int n = 25;
    const osg::Vec3d world0 = s.toWorld(s.grid->getControlPoints()[n]);
    expectVecNear(s.cage->getWorldPoints()[n], world0, 1e-9, "cage");
    const osg::Vec2d pixels(-6.0, 8.0);
    s.drag(n, pixels);
    // The new control point, mapped by the outer trilinear map written here, lies where the
    // drag put it in the world.
    expectVecNear(s.toWorld(s.grid->getControlPoints()[n]),
                  world0 + s.expectedDisplacement(world0, pixels), 1e-6, "nested");
}
