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

#include <osgTrilinear/Headless>

#include <osgDB/FileUtils>
#include <osgGA/GUIEventHandler>
#include <osgGA/TrackballManipulator>
#include <osgViewer/Viewer>
#include <osgViewer/ViewerEventHandlers>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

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
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "osgtrilinear_normals: cannot create %s\n", folder.c_str());
        return 1;
    }
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer =
        new osgTrilinear::HeadlessViewer(normals::renderOptions(normals::Layout(), width, height));
    if (!viewer->valid())
        return 1;
    viewer->setSceneData(scene.root.get());
    const std::pair<const char*, Method> variants[] = {
        {"normals_direct.png", osgTrilinear::DeformationNode::DIRECT},
        {"normals_tangent.png", osgTrilinear::DeformationNode::TANGENT_SPACE},
        {"normals_cubic.png", osgTrilinear::DeformationNode::TANGENT_SPACE}};
    const osgTrilinear::math::Grid trilinear = scene.grid->getGrid();
    osg::ref_ptr<osg::Image> images[3];
    for (int v = 0; v < 3; ++v)
    {
        const auto start = std::chrono::steady_clock::now();
        scene.grid->setNormalMethod(variants[v].second);
        if (v == 2)
        {
            const normals::Layout layout;
            osgTrilinear::math::Grid smooth;
            osgTrilinear::math::Grid::sample(
                trilinear.resolution(), trilinear.domain(), normals::bendOf(layout),
                osgTrilinear::math::Interpolation::CubicBSpline, smooth);
            scene.grid->setGrid(smooth);
        }
        const osgTrilinear::FrameCapture frame = viewer->renderFrame();
        const std::string path = folder + "/" + variants[v].first;
        if (!frame.drawn || !frame.color.valid() ||
            !osgTrilinear::writePNG(frame.color.get(), path))
        {
            std::fprintf(stderr, "osgtrilinear_normals: could not render %s\n", path.c_str());
            return 1;
        }
        images[v] = frame.color;
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::printf("wrote %s (%dx%d, %.0f ms): %s\n", path.c_str(), width, height, ms,
                    v == 2 ? "TANGENT_SPACE on the bend as a cubic B-spline grid: no seams"
                           : describe(variants[v].second));
    }
    scene.grid->setGrid(trilinear);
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
    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, width, height);
    viewer.getCamera()->setClearColor(normals::Background);
    viewer.getCamera()->setProjectionMatrixAsPerspective(normals::Fovy, double(width) / height, 1.0,
                                                         1000.0);
    osg::Vec3d eye, centre, up;
    normals::computeView(normals::Layout(), normals::Fovy, double(width) / height, eye, centre, up);
    osg::ref_ptr<osgGA::TrackballManipulator> manipulator = new osgGA::TrackballManipulator;
    manipulator->setHomePosition(eye, centre, up);
    viewer.setCameraManipulator(manipulator.get());
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.addEventHandler(new osgViewer::HelpHandler);
    viewer.addEventHandler(new NormalMethodHandler(scene.grid));
    viewer.setSceneData(scene.root.get());
    std::printf("%s ('n' cycles, 's' stats)\n", describe(scene.grid->getNormalMethod()));
    return viewer.run();
}

} // namespace

int main(int argc, char** argv)
{
    std::string folder;
    bool headless = false;
    int width = 800, height = 600;
    for (int a = 1; a < argc; ++a)
    {
        if (!std::strcmp(argv[a], "--headless") && a + 1 < argc)
        {
            headless = true;
            folder = argv[++a];
        }
        else if (!std::strcmp(argv[a], "--size") && a + 1 < argc &&
                 std::sscanf(argv[++a], "%dx%d", &width, &height) == 2 && width > 0 && height > 0)
        {
        }
        else
        {
            std::fprintf(stderr, "usage: %s [--headless <folder>] [--size WxH]\n", argv[0]);
            return 2;
        }
    }

    const normals::Scene scene = normals::createScene();
    if (headless)
        return renderHeadless(scene, folder, width, height);
    if (!std::getenv("DISPLAY"))
    {
        std::fprintf(stderr, "osgtrilinear_normals: no display; use --headless <folder>\n");
        return 1;
    }
    return runInteractive(scene, width, height);
}
