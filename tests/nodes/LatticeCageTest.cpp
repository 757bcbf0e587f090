// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// LatticeCage (issue 13): the cage's vertices are the control points of each node in world space,
// computed here with the trilinear formula of docs/DESIGN.md and the matrices of the path, never
// with the nodes' own evaluation; the arrays follow edits and are left alone when hidden.
#include "NodeTestUtil.h"

#include "../attachment/AttachmentTestUtil.h" // update traversals without a viewer

#include <osgTrilinear/lattice/LatticeCage>

#include <osg/MatrixTransform>

using namespace nodetest;
using osgTrilinear::LatticeCage;

namespace
{

// root -> M -> outer TrilinearTransform -> group -> inner DeformationGrid -> block;
// the cages beside the content, one of them below a matrix of its own.
struct NestedScene
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::MatrixTransform> m = new osg::MatrixTransform;
    osg::ref_ptr<osgTrilinear::TrilinearTransform> outer = new osgTrilinear::TrilinearTransform;
    osg::ref_ptr<osgTrilinear::DeformationGrid> inner = new osgTrilinear::DeformationGrid;
    osg::ref_ptr<LatticeCage> outerCage = new LatticeCage;
    osg::ref_ptr<LatticeCage> innerCage = new LatticeCage;
    osg::ref_ptr<osg::MatrixTransform> cageFrame = new osg::MatrixTransform;
    osg::ref_ptr<LatticeCage> framedCage = new LatticeCage;
    osg::BoundingBoxd outerDomain{-1.0, -1.0, -1.0, 1.0, 1.0, 1.0};
    osg::Vec3d corners[8];

    NestedScene()
    {
        Rng rng(1313);
        m->setMatrix(osg::Matrixd::rotate(0.4, osg::Vec3d(0.3, 1.0, 0.2)) *
                     osg::Matrixd::translate(2.0, -1.0, 0.5));
        outer->setDomain(outerDomain);
        for (unsigned int i = 0; i < 8; ++i)
            corners[i] = domainCorner(outerDomain, i) * 1.5 + rng.vec(-0.3, 0.3);
        outer->setCorners(corners);
        inner->setDomain(osg::BoundingBoxd(-0.5, -0.4, -0.3, 0.5, 0.4, 0.3));
        inner->setResolution(2, 1, 3);
        for (int k = 0; k <= 3; ++k)
            for (int j = 0; j <= 1; ++j)
                for (int i = 0; i <= 2; ++i)
                    inner->setControlPoint(i, j, k,
                                           inner->getControlPoint(i, j, k) + rng.vec(-0.1, 0.1));
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(makeBlock(osg::BoundingBoxd(-0.5, -0.4, -0.3, 0.5, 0.4, 0.3)).get());
        inner->addChild(geode.get());
        osg::ref_ptr<osg::Group> group = new osg::Group;
        group->addChild(inner.get());
        outer->addChild(group.get());
        m->addChild(outer.get());
        root->addChild(m.get());
        outerCage->setDeformation(outer.get());
        innerCage->setDeformation(inner.get());
        framedCage->setDeformation(inner.get());
        cageFrame->setMatrix(osg::Matrixd::scale(2.0, 2.0, 2.0) * osg::Matrixd::translate(0, 1, 0));
        cageFrame->addChild(framedCage.get());
        root->addChild(outerCage.get());
        root->addChild(innerCage.get());
        root->addChild(cageFrame.get());
    }

    // The reference: outer's trilinear map, then M.
    osg::Vec3d innerToWorld(const osg::Vec3d& q) const
    {
        return referenceTrilinear(corners, toUnit(outerDomain, q)) * m->getMatrix();
    }

    void runUpdate()
    {
        attachtest::update(root.get(), frame, 0.04 * frame);
        ++frame;
    }
    unsigned int frame = 0;
};

std::vector<osg::Vec3d> arrayOf(const osg::Geometry* g)
{
    return verticesOf(*g);
}

void expectNear(const osg::Vec3d& a, const osg::Vec3d& b, double tol, const char* what,
                std::size_t n)
{
    EXPECT_NEAR(a.x(), b.x(), tol) << what << " point " << n;
    EXPECT_NEAR(a.y(), b.y(), tol) << what << " point " << n;
    EXPECT_NEAR(a.z(), b.z(), tol) << what << " point " << n;
}

} // namespace

TEST(LatticeCage, VerticesAreControlPointsInWorldSpaceNested)
{
    NestedScene s;
    s.runUpdate();
    const std::vector<osg::Vec3d> pts = s.inner->getControlPoints();
    ASSERT_EQ(s.innerCage->getWorldPoints().size(), pts.size());
    const std::vector<osg::Vec3d> inner = arrayOf(s.innerCage->getPointGeometry());
    const std::vector<osg::Vec3d> framed = arrayOf(s.framedCage->getPointGeometry());
    const osg::Matrixd toFrame = osg::Matrixd::inverse(s.cageFrame->getMatrix());
    ASSERT_EQ(inner.size(), pts.size());
    ASSERT_EQ(framed.size(), pts.size());
    for (std::size_t n = 0; n < pts.size(); ++n)
    {
        const osg::Vec3d expected = s.innerToWorld(pts[n]);
        expectNear(s.innerCage->getWorldPoints()[n], expected, 1e-12, "world", n);
        expectNear(inner[n], expected, 1e-5, "array", n);
        expectNear(framed[n], expected * toFrame, 1e-5, "framed", n);
    }
    const std::vector<osg::Vec3d> outer = arrayOf(s.outerCage->getPointGeometry());
    ASSERT_EQ(outer.size(), 8u);
    for (unsigned int i = 0; i < 8; ++i)
        expectNear(outer[i], s.corners[i] * s.m->getMatrix(), 1e-5, "outer", i);
}

TEST(LatticeCage, EdgesJoinNeighbouringControlPoints)
{
    NestedScene s;
    s.runUpdate();
    const osg::DrawElementsUInt* lines = dynamic_cast<const osg::DrawElementsUInt*>(
        s.innerCage->getEdgeGeometry()->getPrimitiveSet(0));
    ASSERT_TRUE(lines);
    // 2 x 1 x 3 cells: edges along x, y, z.
    const unsigned int expectedEdges = 2 * 2 * 4 + 3 * 1 * 4 + 3 * 2 * 3;
    ASSERT_EQ(lines->size(), 2u * expectedEdges);
    for (std::size_t e = 0; e < lines->size(); e += 2)
    {
        const unsigned int a = (*lines)[e], b = (*lines)[e + 1];
        const int ai = int(a % 3), aj = int((a / 3) % 2), ak = int(a / 6);
        const int bi = int(b % 3), bj = int((b / 3) % 2), bk = int(b / 6);
        EXPECT_EQ(std::abs(ai - bi) + std::abs(aj - bj) + std::abs(ak - bk), 1) << a << "-" << b;
    }
}

TEST(LatticeCage, FollowsEditsAndRebuildsOnlyOnChange)
{
    NestedScene s;
    s.runUpdate();
    const unsigned int first = s.innerCage->getRebuildCount();
    s.runUpdate();
    EXPECT_EQ(s.innerCage->getRebuildCount(), first);

    s.inner->setControlPoint(1, 1, 2, osg::Vec3d(0.05, 0.5, 0.1));
    s.runUpdate();
    EXPECT_EQ(s.innerCage->getRebuildCount(), first + 1);
    EXPECT_EQ(s.outerCage->getRebuildCount(), first);
    const std::size_t n = 1 + 3 * (1 + 2 * 2);
    expectNear(arrayOf(s.innerCage->getPointGeometry())[n],
               s.innerToWorld(osg::Vec3d(0.05, 0.5, 0.1)), 1e-5, "edited", n);

    // An edit of the outer node moves the inner cage.
    s.corners[7] += osg::Vec3d(0.2, -0.1, 0.3);
    s.outer->setCorner(7, s.corners[7]);
    s.runUpdate();
    EXPECT_EQ(s.innerCage->getRebuildCount(), first + 2);
    expectNear(s.innerCage->getWorldPoints()[n], s.innerToWorld(osg::Vec3d(0.05, 0.5, 0.1)), 1e-12,
               "outer edit", n);

    // A matrix above moves it too.
    s.m->setMatrix(s.m->getMatrix() * osg::Matrixd::translate(0.0, 0.0, 1.0));
    s.runUpdate();
    EXPECT_EQ(s.innerCage->getRebuildCount(), first + 3);
    expectNear(s.innerCage->getWorldPoints()[n], s.innerToWorld(osg::Vec3d(0.05, 0.5, 0.1)), 1e-12,
               "matrix edit", n);

    // Hidden: no work at all, until shown again.
    s.innerCage->setNodeMask(0);
    s.inner->setControlPoint(0, 0, 0, osg::Vec3d(-0.6, -0.5, -0.4));
    s.runUpdate();
    EXPECT_EQ(s.innerCage->getRebuildCount(), first + 3);
    s.innerCage->setNodeMask(~0u);
    s.runUpdate();
    EXPECT_EQ(s.innerCage->getRebuildCount(), first + 4);
    expectNear(s.innerCage->getWorldPoints()[0], s.innerToWorld(osg::Vec3d(-0.6, -0.5, -0.4)),
               1e-12, "shown", 0);
}

TEST(LatticeCage, SelectionRestDomainAndBoxes)
{
    NestedScene s;
    s.innerCage->setSelection({4});
    s.innerCage->setShowRestDomain(true);
    s.outerCage->setPointStyle(LatticeCage::BOXES);
    s.outerCage->setBoxSize(0.1);
    s.runUpdate();
    const osg::Vec4Array* colors =
        static_cast<const osg::Vec4Array*>(s.innerCage->getPointGeometry()->getColorArray());
    ASSERT_EQ(colors->size(), s.inner->getControlPoints().size());
    for (std::size_t n = 0; n < colors->size(); ++n)
        EXPECT_EQ((*colors)[n],
                  n == 4 ? osg::Vec4(1.0f, 0.1f, 0.1f, 1.0f) : osg::Vec4(1.0f, 0.5f, 0.1f, 1.0f))
            << n;

    const std::vector<osg::Vec3d> rest = arrayOf(s.innerCage->getRestGeometry());
    ASSERT_EQ(rest.size(), 8u);
    const osg::BoundingBoxd d(-0.5, -0.4, -0.3, 0.5, 0.4, 0.3);
    for (unsigned int i = 0; i < 8; ++i)
        expectNear(rest[i], s.innerToWorld(domainCorner(d, i)), 1e-5, "rest", i);

    const std::vector<osg::Vec3d> boxes = arrayOf(s.outerCage->getPointGeometry());
    ASSERT_EQ(boxes.size(), 64u);
    for (unsigned int i = 0; i < 8; ++i)
    {
        osg::BoundingBoxd b;
        for (unsigned int c = 0; c < 8; ++c)
            b.expandBy(boxes[i * 8 + c]);
        expectNear(b.center(), s.corners[i] * s.m->getMatrix(), 1e-5, "box", i);
        EXPECT_NEAR(b.xMax() - b.xMin(), 0.1, 1e-5);
    }
}

TEST(LatticeCage, WithoutNodeDrawsNothing)
{
    osg::ref_ptr<LatticeCage> cage = new LatticeCage;
    cage->update();
    EXPECT_TRUE(cage->getWorldPoints().empty());
    EXPECT_EQ(cage->getEdgeGeometry()->getVertexArray()->getNumElements(), 0u);
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
        cage->setDeformation(grid.get());
        cage->update();
        EXPECT_EQ(cage->getWorldPoints().size(), 8u);
    }
    cage->update(); // the node is gone: the cage empties, no dangling access
    EXPECT_TRUE(cage->getWorldPoints().empty());
}
