// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// osgtrilinear_edit (issue 13) run as a program on files the tests write: --bake writes plain
// geometry whose vertices are the exact nested evaluation (written here from docs/DESIGN.md),
// --out writes lattices that reload with the control points the options ask for (the twist's
// formula and the fitted domain, written here), --headless draws the cage where the camera of a
// display (osgviewer's home) projects the control points.
#include "EditToolTestUtil.h"

#include <nodes/NodeTestUtil.h>

#include <osgTrilinear/headless/Headless>

#include <osg/MatrixTransform>

#include <cmath>

using namespace plugintest;
using namespace osgTrilinear;
using edittest::boundOf;

namespace
{

void runTool(const std::string& arguments)
{
    std::string output;
    const int rc = edittest::runTool(arguments, output);
    ASSERT_EQ(rc, 0) << output;
}

// The trilinear grid of docs/DESIGN.md: the cell of unit coordinates u (boundary cells extend)
// and the weighted corners of that cell.
osg::Vec3d referenceGrid(const DeformationGrid& g, const osg::Vec3d& q)
{
    const osg::Vec3i r = g.getResolution();
    const osg::Vec3d u = nodetest::toUnit(g.getDomain(), q);
    int cell[3];
    osg::Vec3d t;
    for (int a = 0; a < 3; ++a)
    {
        cell[a] = std::min(std::max(int(std::floor(u[a] * r[a])), 0), r[a] - 1);
        t[a] = u[a] * r[a] - cell[a];
    }
    osg::Vec3d p[8];
    for (unsigned int c = 0; c < 8; ++c)
        p[c] = g.getControlPoint(cell[0] + int(c & 1), cell[1] + int((c >> 1) & 1),
                                 cell[2] + int((c >> 2) & 1));
    return nodetest::referenceTrilinear(p, t);
}

class Vertices : public osg::NodeVisitor
{
public:
    Vertices() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Transform& t) override
    {
        ++transforms;
        traverse(t);
    }
    void apply(osg::Geometry& g) override
    {
        const osg::Vec3Array* v = dynamic_cast<const osg::Vec3Array*>(g.getVertexArray());
        if (v)
            points.insert(points.end(), v->begin(), v->end());
    }
    std::vector<osg::Vec3d> points;
    unsigned int transforms = 0;
};

} // namespace

TEST(EditTool, BakeIsTheExactNestedEvaluation)
{
    usePluginsOfThisBuild();
    // outer TrilinearTransform -> matrix -> inner 2x1x2 DeformationGrid -> box.
    osg::ref_ptr<TrilinearTransform> outer = new TrilinearTransform;
    const osg::BoundingBoxd outerDomain(-2.0, -2.0, -2.0, 2.0, 2.0, 2.0);
    outer->setDomain(outerDomain);
    osg::Vec3d corners[8];
    for (unsigned int i = 0; i < 8; ++i)
        corners[i] = nodetest::domainCorner(outerDomain, i) +
                     osg::Vec3d(0.1 * i, -0.05 * i * i, 0.2 * (i & 1));
    outer->setCorners(corners);
    osg::ref_ptr<osg::MatrixTransform> m = new osg::MatrixTransform(
        osg::Matrixd::rotate(0.3, osg::Vec3d(0, 0, 1)) * osg::Matrixd::translate(0.2, 0.1, 0.0));
    osg::ref_ptr<DeformationGrid> inner = new DeformationGrid;
    inner->setDomain(osg::BoundingBoxd(-1.0, -0.5, -0.5, 1.0, 0.5, 0.5));
    inner->setResolution(2, 1, 2);
    inner->setControlPoint(1, 1, 1, osg::Vec3d(0.2, 0.9, 0.1));
    inner->setControlPoint(2, 0, 2, osg::Vec3d(1.3, -0.6, 0.8));
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(osg::Vec3(2.0f, 1.0f, 1.0f), 3);
    inner->addChild(box.get());
    m->addChild(inner.get());
    outer->addChild(m.get());
    ASSERT_TRUE(osgDB::writeNodeFile(*outer, perTest("nested.osgt")));

    runTool("'" + perTest("nested.osgt") + "' --bake '" + perTest("baked.osgb") + "'");
    osg::ref_ptr<osg::Node> baked = osgDB::readRefNodeFile(perTest("baked.osgb"));
    ASSERT_TRUE(baked);
    Vertices before, after;
    box->accept(before);
    baked->accept(after);
    EXPECT_EQ(after.transforms, 0u); // plain geometry
    ASSERT_EQ(after.points.size(), before.points.size());
    ASSERT_GT(before.points.size(), 8u);
    for (std::size_t n = 0; n < before.points.size(); ++n)
    {
        const osg::Vec3d q = referenceGrid(*inner, before.points[n]) * m->getMatrix();
        const osg::Vec3d expected =
            nodetest::referenceTrilinear(corners, nodetest::toUnit(outerDomain, q));
        EXPECT_LT((after.points[n] - expected).length(), 1e-5) << n; // float vertices
    }
}

TEST(EditTool, SavedLatticesReloadWithTheirControlPoints)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(osg::Vec3(2.0f, 1.0f, 0.5f), 2);
    ASSERT_TRUE(osgDB::writeNodeFile(*box, perTest("box.osgt")));
    const osg::BoundingBoxd b = boundOf(box.get());

    // A twist of 90 degrees about x at 8x2x2: the lattice points of the box, twisted.
    runTool("'" + perTest("box.osgt") + "' --twist 90,x --grid 8 2 2 --batch --out '" +
            perTest("twist.osgt") + "'");
    osg::ref_ptr<DeformationGrid> twist =
        dynamic_cast<DeformationGrid*>(osgDB::readRefNodeFile(perTest("twist.osgt")).get());
    ASSERT_TRUE(twist);
    ASSERT_EQ(twist->getResolution(), osg::Vec3i(8, 2, 2));
    EXPECT_EQ(twist->getDomain()._min, b._min);
    EXPECT_EQ(twist->getDomain()._max, b._max);
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 8; ++i)
            {
                const osg::Vec3d q(b.xMin() + (b.xMax() - b.xMin()) * i / 8.0,
                                   b.yMin() + (b.yMax() - b.yMin()) * j / 2.0,
                                   b.zMin() + (b.zMax() - b.zMin()) * k / 2.0);
                const double phi = osg::PI_2 * i / 8.0;
                const osg::Vec3d c = b.center(), d = q - c;
                const osg::Vec3d expected(q.x(),
                                          c.y() + std::cos(phi) * d.y() - std::sin(phi) * d.z(),
                                          c.z() + std::sin(phi) * d.y() + std::cos(phi) * d.z());
                EXPECT_LT((twist->getControlPoint(i, j, k) - expected).length(), 1e-12);
            }
    // The same file as the pseudo-loader's, bit for bit.
    osg::ref_ptr<osgDB::Options> resolution = new osgDB::Options("DeformResolution=8,2,2");
    osg::ref_ptr<DeformationGrid> loader = dynamic_cast<DeformationGrid*>(
        osgDB::readRefNodeFile(perTest("box.osgt") + ".twist(90,x).deform", resolution.get())
            .get());
    ASSERT_TRUE(loader);
    EXPECT_EQ(twist->getControlPoints(), loader->getControlPoints());

    // Re-saving the saved file keeps every control point, bit for bit.
    runTool("'" + perTest("twist.osgt") + "' --batch --out '" + perTest("again.osgb") + "'");
    osg::ref_ptr<DeformationGrid> again =
        dynamic_cast<DeformationGrid*>(osgDB::readRefNodeFile(perTest("again.osgb")).get());
    ASSERT_TRUE(again);
    EXPECT_EQ(again->getControlPoints(), twist->getControlPoints());

    // --grid around a flat model: the zero-extent axis padded by 1/1000 of the largest extent
    // on each side.
    osg::ref_ptr<osg::Geode> flat = makeBoxGeode(osg::Vec3(2.0f, 1.0f, 0.0f), 1);
    ASSERT_TRUE(osgDB::writeNodeFile(*flat, perTest("flat.osgt")));
    runTool("'" + perTest("flat.osgt") + "' --grid 2 3 1 --batch --out '" + perTest("grid.osgt") +
            "'");
    osg::ref_ptr<DeformationGrid> grid =
        dynamic_cast<DeformationGrid*>(osgDB::readRefNodeFile(perTest("grid.osgt")).get());
    ASSERT_TRUE(grid);
    const osg::BoundingBoxd f = boundOf(flat.get());
    EXPECT_EQ(grid->getResolution(), osg::Vec3i(2, 3, 1));
    EXPECT_NEAR(grid->getDomain().zMax() - grid->getDomain().zMin(), 4.0e-3, 1e-12);
    EXPECT_NEAR(grid->getDomain().center().z(), f.center().z(), 1e-12);
    EXPECT_NEAR(grid->getControlPoint(2, 3, 0).x(), f.xMax(), 1e-12);
    EXPECT_NEAR(grid->getControlPoint(1, 1, 1).y(), f.yMin() + (f.yMax() - f.yMin()) / 3.0, 1e-12);
}

// The image shows the cage's points centred where osgviewer's home camera projects the control
// points (GL points of 6 pixels: the centroid of each orange blob is the projected point).
TEST(EditTool, HeadlessDrawsTheCageWithTheDisplaysCamera)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(osg::Vec3(2.0f, 2.0f, 1.0f), 2);
    ASSERT_TRUE(osgDB::writeNodeFile(*box, perTest("box.osgt")));
    const int w = 128, h = 96;
    runTool("'" + perTest("box.osgt") + "' --grid 1 1 1 --cage only --size 128 96 --headless '" +
            perTest("cage.png") + "'");
    osg::ref_ptr<osg::Image> image = osgDB::readRefImageFile(perTest("cage.png"));
    ASSERT_TRUE(image);
    ASSERT_EQ(image->s(), w);
    ASSERT_EQ(image->t(), h);

    // The scene's bound is the box's (the cage's points and rest box lie on it).
    osg::ref_ptr<osg::Group> scene = new osg::Group;
    scene->addChild(box.get());
    const osg::Matrixd projection = osg::Matrixd::perspective(30.0, double(w) / h, 1.0, 100.0);
    const osg::Matrixd view = HeadlessViewer::computeHomeViewMatrix(scene->getBound(), projection);
    const osg::BoundingBoxd b = boundOf(box.get());
    for (unsigned int c = 0; c < 8; ++c)
    {
        const osg::Vec2d at =
            edittest::project(nodetest::domainCorner(b, c), view, projection, w, h);
        int count = 0;
        const osg::Vec2d centre = edittest::cagePointNear(*image, at, count);
        ASSERT_GT(count, 4) << "no cage point near " << at.x() << "," << at.y() << " (corner " << c
                            << ")";
        EXPECT_LT((centre - at).length(), 0.75) << "corner " << c;
    }
}
