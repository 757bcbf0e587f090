// SPDX-License-Identifier: MIT
// The nodekit's side of the BlenderLattice test (tests/blender/run.sh): reads each caseN.osgt
// that scripts/blender-lattice-export.py wrote from a Blender Lattice modifier, bakes it
// (osgTrilinear's exact CPU evaluation) and compares the baked vertices, in the mesh's space,
// with Blender's own evaluated vertices (caseN.vertices), as a fraction of the diagonal of the
// lattice's box in the mesh's space; then the same for the GPU: the mesh's vertices drawn as
// points through the nodekit's vertex shader and read back (tests/support/VertexReadback.h).
// Exit status 1 when a case exceeds 1e-5 or fails to read.
#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>

#include <support/VertexReadback.h>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/NodeVisitor>
#include <osgDB/ReadFile>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{

// The first geometry below a node (the bake keeps the graph's shape).
struct FindGeometry : public osg::NodeVisitor
{
    FindGeometry() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Geode& geode) override
    {
        for (unsigned int i = 0; i < geode.getNumDrawables() && !found; ++i)
            found = geode.getDrawable(i)->asGeometry();
    }
    osg::Geometry* found = nullptr;
};

struct FindGrid : public osg::NodeVisitor
{
    FindGrid() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Transform& t) override
    {
        if (!grid)
            grid = dynamic_cast<osgTrilinear::DeformationGrid*>(&t);
        traverse(t);
    }
    osgTrilinear::DeformationGrid* grid = nullptr;
};

// The mesh's vertices as the GPU deforms them, in the mesh's space (the readback camera's eye
// space is its world space): the scene's geometry drawn as points by the readback program.
std::vector<osg::Vec3d> gpuVertices(osg::MatrixTransform& top, osg::Geometry& geometry)
{
    const osg::Array* v = geometry.getVertexArray();
    const unsigned int n = v->getNumElements();
    const int side = int(std::ceil(std::sqrt(double(n))));
    geometry.removePrimitiveSet(0, geometry.getNumPrimitiveSets());
    geometry.addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(n)));
    geometry.setCullingActive(false);
    geometry.getOrCreateStateSet()->setAttributeAndModes(
        testsupport::makeReadbackProgram(osgTrilinear::DeformationNode::PRECISE,
                                         testsupport::ReadbackValue::Position, side)
            .get());
    osg::ref_ptr<osg::Image> image;
    osg::ref_ptr<osg::Camera> camera = testsupport::makeReadbackCamera(image, side);
    camera->addChild(&top);
    osgTrilinear::RenderOptions o;
    o.width = 32;
    o.height = 32;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(o);
    std::vector<osg::Vec3d> out;
    if (!viewer->valid())
        return out;
    viewer->setSceneData(camera.get());
    viewer->renderFrame();
    viewer->renderFrame();
    const float* data = reinterpret_cast<const float*>(image->data());
    for (unsigned int i = 0; i < n; ++i)
        out.emplace_back(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: %s CASE_DIR (from tests/blender/lattice_cases.py)\n", argv[0]);
        return 2;
    }
    const std::string dir = argv[1];
    std::ifstream listing(dir + "/cases.txt");
    std::string line;
    int failures = 0, cases = 0;
    double worstOverall = 0.0;
    std::printf("%-7s %-16s %-8s %-8s %-9s %-10s %s (max |x - blender| / lattice diagonal)\n",
                "case", "interpolation", "points", "strength", "vertices", "bake", "gpu");
    while (std::getline(listing, line))
    {
        std::istringstream fields(line);
        std::string name, kind;
        int nu = 0, nv = 0, nw = 0;
        double strength = 0.0;
        fields >> name >> kind >> nu >> nv >> nw >> strength;
        if (name.empty())
            continue;
        ++cases;
        osg::ref_ptr<osg::Node> scene = osgDB::readRefNodeFile(dir + "/" + name + ".osgt");
        auto* top = dynamic_cast<osg::MatrixTransform*>(scene.get());
        FindGrid findGrid;
        if (top)
            top->accept(findGrid);
        if (!top || !findGrid.grid)
        {
            std::printf("%s: not read as a MatrixTransform above a DeformationGrid\n",
                        name.c_str());
            ++failures;
            continue;
        }
        if (findGrid.grid->getStrength() != std::min(1.0, strength) &&
            std::abs(findGrid.grid->getStrength() - strength) > 1e-6)
        {
            std::printf("%s: strength %g in the file, Blender's %g\n", name.c_str(),
                        findGrid.grid->getStrength(), strength);
            ++failures;
        }
        osg::ref_ptr<osg::Node> baked = osgTrilinear::bakeDeformations(*top);
        FindGeometry findGeometry;
        baked->accept(findGeometry);
        const osg::Vec3Array* v =
            findGeometry.found
                ? dynamic_cast<const osg::Vec3Array*>(findGeometry.found->getVertexArray())
                : nullptr;
        std::vector<osg::Vec3d> blender;
        std::ifstream in(dir + "/" + name + ".vertices");
        double x, y, z;
        while (in >> x >> y >> z)
            blender.emplace_back(x, y, z);
        if (!v || v->size() != blender.size() || blender.empty())
        {
            std::printf("%s: %zu baked vertices, %zu of Blender's\n", name.c_str(),
                        v ? v->size() : std::size_t(0), blender.size());
            ++failures;
            continue;
        }
        // The lattice's box in the mesh's space: the domain's corners through the top matrix.
        const osg::BoundingBoxd d = findGrid.grid->getDomain();
        osg::BoundingBoxd box;
        for (unsigned int c = 0; c < 8; ++c)
            box.expandBy(d.corner(c) * top->getMatrix());
        const double diag = (box._max - box._min).length();
        double worst = 0.0, worstGpu = 0.0;
        for (std::size_t i = 0; i < blender.size(); ++i)
            worst = std::max(worst, (osg::Vec3d((*v)[i]) - blender[i]).length() / diag);
        FindGeometry original;
        top->accept(original);
        const std::vector<osg::Vec3d> gpu = gpuVertices(*top, *original.found);
        if (gpu.size() != blender.size())
            worstGpu = HUGE_VAL;
        for (std::size_t i = 0; i < gpu.size() && i < blender.size(); ++i)
            worstGpu = std::max(worstGpu, (gpu[i] - blender[i]).length() / diag);
        worstOverall = std::max({worstOverall, worst, worstGpu});
        char points[32];
        std::snprintf(points, sizeof(points), "%dx%dx%d", nu, nv, nw);
        const bool ok = worst <= 1e-5 && worstGpu <= 1e-5;
        std::printf("%-7s %-16s %-8s %-8.3g %-9zu %-10.3g %.3g%s\n", name.c_str(), kind.c_str(),
                    points, strength, blender.size(), worst, worstGpu, ok ? "" : "  FAILED");
        if (!ok)
            ++failures;
    }
    std::printf("%d cases, max %.3g of the lattice's diagonal, %d failed\n", cases, worstOverall,
                failures);
    return cases > 0 && failures == 0 ? 0 : 1;
}
