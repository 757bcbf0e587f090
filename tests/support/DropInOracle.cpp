// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "support/DropInOracle.h"

#include "support/ImageCompare.h"

#include <osgTrilinear/Bake>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/math/Deformations>

#include <osg/ComputeBoundsVisitor>
#include <osg/MatrixTransform>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace testsupport
{

osgTrilinear::RenderOptions oracleRenderOptions(const OracleView& view)
{
    osgTrilinear::RenderOptions o;
    o.width = view.width;
    o.height = view.height;
    o.clearColor = view.background;
    o.computeNearFar = view.computeNearFar;
    o.zNear = view.zNear;
    o.zFar = view.zFar;
    o.headlight = view.headlight;
    o.captureDepth = true;
    o.viewMatrix = osg::Matrixd::lookAt(view.eye, view.center, view.up);
    return o;
}

OracleRender renderOracleView(osg::Node* root, const OracleView& view)
{
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(oracleRenderOptions(view));
    OracleRender r;
    if (!viewer->valid())
        return r;
    viewer->setSceneData(root);
    if (view.setup)
        view.setup(*viewer);
    const std::vector<osgTrilinear::FrameCapture> captures =
        viewer->renderFrames(view.frames,
                             [&view](unsigned int i, osgTrilinear::HeadlessViewer&)
                             {
                                 if (view.beforeFrame)
                                     view.beforeFrame(i);
                             });
    if (captures.size() != view.frames || !captures.back().drawn)
        return r;
    r.color = captures.back().color;
    r.depth = captures.back().depth;
    return r;
}

namespace
{

bool covered(const osg::Image& depth, int x, int y)
{
    return *reinterpret_cast<const float*>(depth.data(x, y)) < 1.0f;
}

} // namespace

OracleDifference compareOracleRenders(const OracleRender& a, const OracleRender& b)
{
    OracleDifference d;
    if (!a.valid() || !b.valid() || a.color->s() != b.color->s() || a.color->t() != b.color->t() ||
        a.depth->s() != a.color->s() || b.depth->s() != b.color->s() ||
        a.depth->t() != a.color->t() || b.depth->t() != b.color->t())
        return d;
    unsigned int either = 0, one = 0, both = 0;
    double sum = 0.0;
    for (int y = 0; y < a.color->t(); ++y)
        for (int x = 0; x < a.color->s(); ++x)
        {
            const bool ca = covered(*a.depth, x, y), cb = covered(*b.depth, x, y);
            d.coveredExpected += ca;
            d.coveredActual += cb;
            if (ca || cb)
                ++either;
            if (ca != cb)
                ++one;
            if (ca && cb)
            {
                ++both;
                const osg::Vec4ub p = pixelAt(*a.color, x, y), q = pixelAt(*b.color, x, y);
                for (int c = 0; c < 3; ++c)
                    sum += std::abs(int(p[c]) - int(q[c]));
            }
        }
    d.coveredEither = either;
    d.coveredOne = one;
    d.coveredBoth = both;
    d.comparable = either > 0;
    d.silhouette = either ? double(one) / either : 0.0;
    d.meanColour = both ? sum / (3.0 * 255.0 * both) : (either ? 1.0 : 0.0);
    return d;
}

osg::BoundingBox modelBox(const OracleScene& scene)
{
    osg::ComputeBoundsVisitor cbv;
    scene.model->accept(cbv);
    return cbv.getBoundingBox();
}

osg::ref_ptr<osgTrilinear::DeformationGrid> makeBarelyNonLinearGrid(const osg::BoundingBox& b)
{
    osg::Vec3d h;
    for (int a = 0; a < 3; ++a)
        h[a] = std::max(0.5 * (b._max[a] - b._min[a]), 0.25);
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
    const osg::BoundingBoxd domain(osg::Vec3d(b._min) - h, osg::Vec3d(b._max) + h);
    grid->setDomain(domain);
    grid->setResolution(1, 1, 1);
    const osg::Vec3d extent = domain._max - domain._min;
    grid->setControlPoint(1, 1, 1,
                          grid->getControlPoint(1, 1, 1) +
                              osg::Vec3d(extent.x(), -extent.y(), extent.z()) * 1e-4);
    return grid;
}

osg::ref_ptr<osgTrilinear::DeformationGrid> makeBarelyNonLinearMotion(const osg::BoundingBox& b,
                                                                      const osg::Matrixd& motion)
{
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = makeBarelyNonLinearGrid(b);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i)
                grid->setControlPoint(i, j, k, grid->getControlPoint(i, j, k) * motion);
    return grid;
}

osg::ref_ptr<osgTrilinear::DeformationGrid> makeRealDeformation(const osg::BoundingBox& b)
{
    namespace m = osgTrilinear::math;
    osg::Vec3d h;
    for (int a = 0; a < 3; ++a)
        h[a] = std::max(0.05 * (b._max[a] - b._min[a]), 0.05);
    const m::Box box(m::Vec3(b._min.x() - h.x(), b._min.y() - h.y(), b._min.z() - h.z()),
                     m::Vec3(b._max.x() + h.x(), b._max.y() + h.y(), b._max.z() + h.z()));
    const m::Function twist = m::twist(box, m::Axis::Z, 0.6);
    const m::Function bend = m::bend(box, m::Axis::X, 0.5);
    m::Grid grid;
    m::Grid::sample(
        m::IVec3(8, 8, 8), box, [&](const m::Vec3& p) { return bend(twist(p)); }, grid);
    osg::ref_ptr<osgTrilinear::DeformationGrid> node = new osgTrilinear::DeformationGrid;
    node->setGrid(grid);
    return node;
}

void insertDeformation(OracleScene& scene, osgTrilinear::DeformationGrid* deformation)
{
    scene.parent->replaceChild(scene.model.get(), deformation);
    deformation->addChild(scene.model.get());
}

namespace
{

unsigned int uploads()
{
    return osgTrilinear::getDeformationStatistics().uploads;
}

} // namespace

OracleOutcome runIdentityOracle(const OracleSceneBuilder& build,
                                const std::function<void(OracleScene&)>& adjustDeformed)
{
    OracleOutcome o;
    OracleScene plain = build();
    o.expected = renderOracleView(plain.root.get(), plain.view);
    OracleScene deformed = build();
    insertDeformation(deformed, makeBarelyNonLinearGrid(modelBox(deformed)).get());
    if (adjustDeformed)
        adjustDeformed(deformed);
    const unsigned int before = uploads();
    o.actual = renderOracleView(deformed.root.get(), deformed.view);
    o.gpuPathTaken = uploads() > before;
    o.difference = compareOracleRenders(o.expected, o.actual);
    return o;
}

OracleOutcome runMotionOracle(const OracleSceneBuilder& build, const osg::Matrixd& motion)
{
    OracleOutcome o;
    OracleScene plain = build();
    osg::ref_ptr<osg::MatrixTransform> moved = new osg::MatrixTransform(motion);
    plain.parent->replaceChild(plain.model.get(), moved.get());
    moved->addChild(plain.model.get());
    o.expected = renderOracleView(plain.root.get(), plain.view);
    OracleScene deformed = build();
    insertDeformation(deformed, makeBarelyNonLinearMotion(modelBox(deformed), motion).get());
    const unsigned int before = uploads();
    o.actual = renderOracleView(deformed.root.get(), deformed.view);
    o.gpuPathTaken = uploads() > before;
    o.difference = compareOracleRenders(o.expected, o.actual);
    return o;
}

OracleOutcome runBakeOracle(const OracleSceneBuilder& build)
{
    OracleOutcome o;
    OracleScene baked = build();
    osg::ref_ptr<osgTrilinear::DeformationGrid> grid = makeRealDeformation(modelBox(baked));
    insertDeformation(baked, grid.get());
    baked.parent->replaceChild(grid.get(), osgTrilinear::bakeDeformations(*grid).get());
    o.expected = renderOracleView(baked.root.get(), baked.view);
    OracleScene deformed = build();
    insertDeformation(deformed, makeRealDeformation(modelBox(deformed)).get());
    const unsigned int before = uploads();
    o.actual = renderOracleView(deformed.root.get(), deformed.view);
    o.gpuPathTaken = uploads() > before;
    o.difference = compareOracleRenders(o.expected, o.actual);
    return o;
}

OracleOutcome runPlainPair(const OracleSceneBuilder& a, const OracleSceneBuilder& b)
{
    OracleOutcome o;
    OracleScene sa = a(), sb = b();
    o.expected = renderOracleView(sa.root.get(), sa.view);
    o.actual = renderOracleView(sb.root.get(), sb.view);
    o.difference = compareOracleRenders(o.expected, o.actual);
    return o;
}

void writeOracleImages(const OracleOutcome& o, const std::string& name)
{
    if (o.expected.color)
        writeTestImage(*o.expected.color, name + "_expected");
    if (o.actual.color)
        writeTestImage(*o.actual.color, name + "_actual");
    if (o.expected.color && o.actual.color)
        if (osg::ref_ptr<osg::Image> diff = differenceImage(*o.expected.color, *o.actual.color))
            writeTestImage(*diff, name + "_diff");
}

} // namespace testsupport
