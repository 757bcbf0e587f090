// SPDX-License-Identifier: MIT
// The paper's Figure 5: the two normal methods on the same deformed, finely tessellated sheet.
// A coarse grid bends it around a cylinder with a chord per cell. DIRECT (n' = J n) shades it
// smoothly across the cell borders; TANGENT_SPACE (n' = cof(J) n, orthogonal to the deformed
// surface) shows each cell's own facet, with seams at the borders. The third panel is
// TANGENT_SPACE on the same bend sampled into a cubic B-spline grid (docs/DESIGN.md section 3a):
// C2, so no seams and no facets.
//
//   osgtrilinear_normals                      interactive ('n' cycles the normal method)
//   osgtrilinear_normals --headless <folder>  writes normals_direct.png, normals_tangent.png,
//                                             normals_cubic.png and normals_side_by_side.png
//   --size WxH                                image or window size (default 800x600)
#include "NormalsScene.h"

#include "../common/ExampleSupport.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace
{

using Method = osgTrilinear::DeformationNode::NormalMethod;

const char* describe(Method method)
{
    switch (method)
    {
    case osgTrilinear::DeformationNode::DIRECT:
        return "DIRECT: n' = J n, smooth across the cell borders";
    case osgTrilinear::DeformationNode::TANGENT_SPACE:
        return "TANGENT_SPACE: n' = cof(J) n, orthogonal, seams at the cell borders";
    default:
        return "NO_NORMAL_DEFORMATION: the sheet's own normals";
    }
}

/** The image of a and b side by side (same size and format). */
osg::ref_ptr<osg::Image> sideBySide(const osg::Image& a, const osg::Image& b)
{
    osg::ref_ptr<osg::Image> both = new osg::Image;
    both->allocateImage(a.s() + b.s(), a.t(), 1, a.getPixelFormat(), a.getDataType());
    const unsigned int rowA = a.getRowSizeInBytes(), rowB = b.getRowSizeInBytes();
    for (int y = 0; y < a.t(); ++y)
    {
        std::memcpy(both->data(0, y), a.data(0, y), rowA);
        std::memcpy(both->data(0, y) + rowA, b.data(0, y), rowB);
    }
    return both;
}

int renderHeadless(const normals::Scene& scene, const std::string& folder, int width, int height)
{
    const osgTrilinear::math::Grid trilinear = scene.grid->getGrid();
    osgTrilinear::DeformationGrid* grid = scene.grid;
    auto method = [grid](Method m) { return [grid, m]() { grid->setNormalMethod(m); }; };
    // The third panel: TANGENT_SPACE on the same bend as a cubic B-spline grid.
    auto cubic = [grid, trilinear]()
    {
        osgTrilinear::math::Grid smooth;
        osgTrilinear::math::Grid::sample(trilinear.resolution(), trilinear.domain(),
                                         normals::bendOf(normals::Layout()),
                                         osgTrilinear::math::Interpolation::CubicBSpline, smooth);
        grid->setNormalMethod(osgTrilinear::DeformationNode::TANGENT_SPACE);
        grid->setGrid(smooth);
    };
    const std::vector<examples::Variant> variants = {
        {"normals_direct.png", scene.root.get(), method(osgTrilinear::DeformationNode::DIRECT),
         describe(osgTrilinear::DeformationNode::DIRECT)},
        {"normals_tangent.png", scene.root.get(),
         method(osgTrilinear::DeformationNode::TANGENT_SPACE),
         describe(osgTrilinear::DeformationNode::TANGENT_SPACE)},
        {"normals_cubic.png", scene.root.get(), cubic,
         "TANGENT_SPACE on the bend as a cubic B-spline grid: no seams"}};
    std::vector<osg::ref_ptr<osg::Image>> images;
    const int status = examples::renderVariants(
        "osgtrilinear_normals", normals::renderOptions(normals::Layout(), width, height), folder,
        variants, &images);
    scene.grid->setGrid(trilinear);
    if (status != 0)
        return status;
    const std::string path = folder + "/normals_side_by_side.png";
    if (!osgTrilinear::writePNG(sideBySide(*sideBySide(*images[0], *images[1]), *images[2]).get(),
                                path))
        return 1;
    std::printf("wrote %s (direct, tangent space, tangent space on a B-spline grid)\n",
                path.c_str());
    return 0;
}

/** 'n' cycles DIRECT, TANGENT_SPACE and NO_NORMAL_DEFORMATION. */
class NormalMethodHandler : public osgGA::GUIEventHandler
{
public:
    explicit NormalMethodHandler(osgTrilinear::DeformationGrid* grid) : _grid(grid) {}

    bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override
    {
        if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN || ea.getKey() != 'n')
            return false;
        const Method next =
            _grid->getNormalMethod() == osgTrilinear::DeformationNode::DIRECT
                ? osgTrilinear::DeformationNode::TANGENT_SPACE
            : _grid->getNormalMethod() == osgTrilinear::DeformationNode::TANGENT_SPACE
                ? osgTrilinear::DeformationNode::NO_NORMAL_DEFORMATION
                : osgTrilinear::DeformationNode::DIRECT;
        _grid->setNormalMethod(next);
        std::printf("%s\n", describe(next));
        return true;
    }

    void getUsage(osg::ApplicationUsage& usage) const override
    {
        usage.addKeyboardMouseBinding("n", "Cycle the normal method (direct, tangent space, off)");
    }

private:
    osg::ref_ptr<osgTrilinear::DeformationGrid> _grid;
};

int runInteractive(const normals::Scene& scene, int width, int height)
{
    examples::Window window{width, height, normals::Fovy, 1.0, 1000.0, normals::Background, {}};
    normals::computeView(normals::Layout(), normals::Fovy, double(width) / height, window.home.eye,
                         window.home.centre, window.home.up);
    const std::string message =
        std::string(describe(scene.grid->getNormalMethod())) + " ('n' cycles, 's' stats)";
    return examples::runViewer(scene.root.get(), window, new NormalMethodHandler(scene.grid),
                               message.c_str());
}

} // namespace

int main(int argc, char** argv)
{
    examples::Arguments args;
    if (!examples::parseArguments(argc, argv, args))
        return 2;
    const normals::Scene scene = normals::createScene();
    if (args.headless)
        return renderHeadless(scene, args.folder, args.width, args.height);
    if (!examples::hasDisplay("osgtrilinear_normals"))
        return 1;
    return runInteractive(scene, args.width, args.height);
}
