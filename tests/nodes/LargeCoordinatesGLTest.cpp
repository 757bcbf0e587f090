// SPDX-License-Identifier: MIT
// GL tests of deformations far from the origin (simulation and geospatial worlds): read-back
// positions, images against the origin case, and picking, with the helpers of the staged
// evaluation tests (StagedTestUtil.h).
#include "StagedTestUtil.h"

using namespace stagedtest;

namespace
{

// Simulation and geospatial worlds: content far from the origin, seen by a camera at the same
// place. The vertices stay small (OpenSceneGraph's way: a MatrixTransform at the offset carries
// them there in double precision); the deformations' domains and control points are large.
osg::Vec3d worldOffset(double offset)
{
    return osg::Vec3d(offset, 0.3 * offset, -0.2 * offset);
}

m::Box shifted(const m::Box& b, const osg::Vec3d& o)
{
    const m::Vec3 d(o.x(), o.y(), o.z());
    return m::Box(b.min + d, b.max + d);
}

osg::BoundingBoxd shifted(const osg::BoundingBoxd& b, const osg::Vec3d& o)
{
    return osg::BoundingBoxd(b._min + o, b._max + o);
}

enum class FarCase
{
    GridAtOffset,  ///< domain and control points at the offset
    NestedCuboid,  ///< that grid with a non-linear cuboid (also at the offset) below it
    BelowTransform ///< a grid at the origin below a MatrixTransform to the offset
};

Chain farChain(FarCase c, double offset)
{
    const osg::Vec3d o = worldOffset(offset);
    Chain chain;
    if (c == FarCase::BelowTransform)
    {
        chain.nodes.push_back(matrix(osg::Matrixd::translate(o)));
        chain.nodes.push_back(outerGrid());
    }
    else
    {
        const m::Box box = shifted(OuterBox, o);
        chain.nodes.push_back(sampled(box, m::IVec3(8, 8, 2), m::bend(box, m::Axis::X, 0.9)).get());
        if (c == FarCase::NestedCuboid)
        {
            // bentCuboid() bends relative to the origin: build it there, then move its domain
            // and corners to the offset.
            osg::ref_ptr<TrilinearTransform> t = bentCuboid(UnitBox, 1.0);
            osg::Vec3d corners[8];
            for (unsigned int i = 0; i < 8; ++i)
                corners[i] = t->getCorner(i) + o;
            t->setDomain(shifted(UnitBox, o));
            t->setCorners(corners);
            chain.nodes.push_back(t.get());
        }
        chain.nodes.push_back(matrix(osg::Matrixd::translate(o)));
    }
    chain.leafBox = osg::BoundingBoxd(-0.9, -0.9, -0.45, 0.85, 0.9, 0.45);
    chain.link();
    return chain;
}

double farError(FarCase c, double offset,
                DeformationNode::EvaluationMode mode = DeformationNode::PRECISE)
{
    Chain chain = farChain(c, offset);
    static_cast<DeformationNode*>(chain.nodes[c == FarCase::BelowTransform ? 1 : 0].get())
        ->setEvaluationMode(mode);
    Readback r = makeReadback(chain, 21u, mode);
    r.camera->setViewMatrix(osg::Matrixd::translate(-worldOffset(offset)));
    return renderAndCompare(chain, r);
}

} // namespace

class LargeCoordinatesGLTest : public ::testing::TestWithParam<double>
{
};

TEST_P(LargeCoordinatesGLTest, PositionsStayPreciseFarFromTheOrigin)
{
    const double offset = GetParam();
    const double grid = farError(FarCase::GridAtOffset, offset);
    const double nested = farError(FarCase::NestedCuboid, offset);
    const double below = farError(FarCase::BelowTransform, offset);
    const double hardware = farError(FarCase::NestedCuboid, offset, DeformationNode::HARDWARE);
    std::printf("offset %.3g: error / diagonal: grid at the offset %.3g, nested cuboid %.3g, "
                "below a MatrixTransform %.3g, nested cuboid in HARDWARE mode %.3g\n",
                offset, grid, nested, below, hardware);
    EXPECT_LE(grid, 1e-5);
    EXPECT_LE(nested, 1e-5);
    EXPECT_LE(below, 1e-5);
    // llvmpipe filters with float weights; real GPUs with about 8 bits (1e-2 holds there).
    EXPECT_LE(hardware, 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Offsets, LargeCoordinatesGLTest,
                         ::testing::Values(0.0, 1e3, 1e5, 1e6, 6.4e6, 1e8));

namespace
{

// The nested case drawn lit by the default program, seen from a camera at the offset (near/far
// computed from the deformed bound), on the GPU path or on the CPU path.
osg::ref_ptr<osg::Image> renderFar(double offset, bool cpu)
{
    Chain chain = farChain(FarCase::NestedCuboid, offset);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(nodetest::makeSphere(osg::Vec3(0, 0, 0), 0.8f, 32, 16).get());
    osg::ref_ptr<osg::Material> material = new osg::Material;
    material->setDiffuse(osg::Material::FRONT_AND_BACK, osg::Vec4(0.9f, 0.6f, 0.2f, 1.0f));
    material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.5f, 0.5f, 0.5f, 1.0f));
    material->setShininess(osg::Material::FRONT_AND_BACK, 24.0f);
    geode->getOrCreateStateSet()->setAttributeAndModes(material.get());
    chain.nodes.back()->addChild(geode.get());
    RenderOptions o;
    o.width = 96;
    o.height = 72;
    const osg::Vec3d at = worldOffset(offset);
    o.viewMatrix = osg::Matrixd::lookAt(at + osg::Vec3d(0.5, -6.0, 3.0), at, osg::Vec3d(0, 0, 1));
    setCpuDeformationForced(cpu);
    osg::ref_ptr<osg::Image> image = renderToImage(chain.root(), o);
    setCpuDeformationForced(false);
    return image;
}

} // namespace

TEST(LargeCoordinatesImageGLTest, ImagesFarFromTheOriginMatchTheOriginCase)
{
    for (bool cpu : {false, true})
    {
        osg::ref_ptr<osg::Image> origin = renderFar(0.0, cpu);
        ASSERT_TRUE(origin);
        const osg::Vec4ub background(51, 51, 102, 255);
        EXPECT_GT(testsupport::countNonBackground(*origin, background, 8), 500u);
        for (double offset : {1e5, 6.4e6, 1e8})
        {
            osg::ref_ptr<osg::Image> far = renderFar(offset, cpu);
            ASSERT_TRUE(far);
            const testsupport::ImageDifference d = testsupport::compareImages(*origin, *far, 8);
            std::printf("%s, offset %.3g: %.4f of the pixels differ by more than 8, mean "
                        "difference %.3f\n",
                        cpu ? "CPU path" : "GPU path", offset, d.fractionOverThreshold,
                        d.meanAbsDifference);
            EXPECT_LE(d.fractionOverThreshold, 0.01) << offset;
            EXPECT_LE(d.meanAbsDifference, 0.02 * 255.0) << offset;
        }
    }
}

TEST(LargeCoordinatesPickingGLTest, HitsLieOnTheDeformedTrianglesFarFromTheOrigin)
{
    for (double offset : {0.0, 6.4e6, 1e8})
    {
        Chain chain = farChain(FarCase::NestedCuboid, offset);
        osg::ref_ptr<osg::Geometry> sphere = nodetest::makeSphere(osg::Vec3(), 0.8f, 32, 16);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(sphere.get());
        chain.nodes.back()->addChild(geode.get());
        // A segment through the middle of the deformed content, along y.
        const osg::Vec3d centre = chain.evaluate(osg::Vec3d());
        osg::ref_ptr<osgUtil::LineSegmentIntersector> picker = new osgUtil::LineSegmentIntersector(
            centre - osg::Vec3d(0.0, 10.0, 0.0), centre + osg::Vec3d(0.0, 10.0, 0.0));
        osgUtil::IntersectionVisitor iv(picker.get());
        chain.root()->accept(iv);
        ASSERT_TRUE(picker->containsIntersections()) << offset;
        const osgUtil::LineSegmentIntersector::Intersection& hit =
            *picker->getIntersections().begin();
        EXPECT_EQ(hit.drawable.get(), sphere.get()) << "hits report the original drawable";
        ASSERT_EQ(hit.indexList.size(), 3u);
        // The hit against the same triangle of the exact nested evaluation (in double).
        const osg::Vec3Array* v = static_cast<const osg::Vec3Array*>(sphere->getVertexArray());
        osg::Vec3d onTriangle;
        for (int i = 0; i < 3; ++i)
            onTriangle += chain.evaluate(osg::Vec3d((*v)[hit.indexList[i]])) * hit.ratioList[i];
        const double error = (hit.getWorldIntersectPoint() - onTriangle).length();
        std::printf("offset %.3g: picked point %.3g from the exact deformed triangle\n", offset,
                    error);
        EXPECT_LE(error, 1e-5) << offset;
    }
}
