/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The paper's Figure 8 in spirit: an animated, skinned figure (built here with osgAnimation, or
// the first RigGeometry of an osgAnimation model file) with a chain of spheres attached along
// its back by an osgTrilinear::Attachment. Without a display (or with --headless <folder>) five
// animation frames go to PNGs; with a display the viewer opens.
//
//   osgtrilinear_attach [--headless <folder>] [--size WxH] [model.osgt]
#include "FigureScene.h"

#include <osgTrilinear/Headless>

#include <osg/ComputeBoundsVisitor>
#include <osgAnimation/AnimationManagerBase>
#include <osgAnimation/BasicAnimationManager>
#include <osgDB/ReadFile>
#include <osgGA/TrackballManipulator>
#include <osgViewer/ViewerEventHandlers>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{

// The animation time of the headless frames (>= 0), so that the PNGs do not depend on the render
// speed; the viewer's simulation time otherwise.
double headlessTime = -1.0;

/** Poses the built figure from the frame's simulation time (a model file animates itself). */
class PoseCallback : public osg::NodeCallback
{
public:
    explicit PoseCallback(const figure::Figure& f) : _figure(f) {}
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        const double t = nv->getFrameStamp() ? nv->getFrameStamp()->getSimulationTime() : 0.0;
        _figure.pose(headlessTime >= 0.0 ? headlessTime : t);
        traverse(node, nv);
    }

private:
    figure::Figure _figure;
};

struct FindRig : public osg::NodeVisitor
{
    FindRig() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Drawable& d) override
    {
        if (!rig)
            rig = dynamic_cast<osgAnimation::RigGeometry*>(&d);
    }
    void apply(osg::Node& n) override
    {
        if (!manager)
            manager = dynamic_cast<osgAnimation::BasicAnimationManager*>(n.getUpdateCallback());
        traverse(n);
    }
    osg::ref_ptr<osgAnimation::RigGeometry> rig;
    osg::ref_ptr<osgAnimation::BasicAnimationManager> manager;
};

/** A model file's first RigGeometry with a chain along the back (-y) of its bounding box. */
osg::ref_ptr<osg::Group> sceneFromFile(const std::string& file)
{
    osg::ref_ptr<osg::Node> model = osgDB::readRefNodeFile(file);
    if (!model)
        return nullptr;
    FindRig find;
    model->accept(find);
    if (!find.rig)
    {
        std::fprintf(stderr, "%s has no osgAnimation::RigGeometry\n", file.c_str());
        return nullptr;
    }
    if (find.manager && !find.manager->getAnimationList().empty())
        find.manager->playAnimation(find.manager->getAnimationList().front().get());
    osg::ComputeBoundsVisitor bounds;
    model->accept(bounds);
    const osg::BoundingBox& b = bounds.getBoundingBox();
    const double h = b.zMax() - b.zMin();
    const std::vector<osg::Vec3d> back = {
        osg::Vec3d(b.center().x(), b.yMin() - 0.1 * h, b.zMin() + 0.2 * h),
        osg::Vec3d(b.center().x(), b.yMin() - 0.1 * h, b.zMax() - 0.2 * h)};
    osg::ref_ptr<osgTrilinear::Attachment> a = new osgTrilinear::Attachment;
    a->setHost(find.rig.get());
    a->setAnchors(osgTrilinear::placement::alongPolyline(*find.rig, back, 8));
    const int spheres = 8;
    const double length = 0.6 * h, w = length / spheres;
    a->setThickness(w);
    a->setWidth(w);
    a->setDomain(osg::BoundingBoxd(0.0, -0.5 * w, 0.0, length, 0.5 * w, w));
    a->addChild(figure::makeChain(spheres, length).get());
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(model.get());
    root->addChild(a.get()); // after the model: the skeleton has updated when the anchors read it
    return root;
}

int renderHeadless(osg::Node* scene, const std::string& folder, int width, int height)
{
    osgTrilinear::RenderOptions options;
    options.width = width;
    options.height = height;
    options.viewMatrix = osg::Matrixd::lookAt(osg::Vec3d(9.0, -5.0, 3.0), osg::Vec3d(0, 0, 2.0),
                                              osg::Vec3d(0, 0, 1));
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
        return 1;
    viewer->setSceneData(scene);
    if (!options.viewMatrix)
        viewer->home();
    for (int i = 0; i < 5; ++i)
    {
        headlessTime = 0.6 * i; // 0.6 s of animation between frames
        const osgTrilinear::FrameCapture frame = viewer->renderFrame();
        const std::string path = folder + "/attach_" + std::to_string(i) + ".png";
        if (!frame.drawn || !frame.color || !osgTrilinear::writePNG(frame.color.get(), path))
        {
            std::fprintf(stderr, "could not write %s\n", path.c_str());
            return 1;
        }
        std::printf("wrote %s\n", path.c_str());
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    std::string folder, file;
    int width = 640, height = 480;
    for (int a = 1; a < argc; ++a)
    {
        if (!std::strcmp(argv[a], "--headless") && a + 1 < argc)
            folder = argv[++a];
        else if (!std::strcmp(argv[a], "--size") && a + 1 < argc &&
                 std::sscanf(argv[++a], "%dx%d", &width, &height) == 2 && width > 0 && height > 0)
            continue;
        else if (argv[a][0] != '-')
            file = argv[a];
        else
        {
            std::fprintf(stderr, "usage: %s [--headless <folder>] [--size WxH] [model]\n", argv[0]);
            return 2;
        }
    }

    osg::ref_ptr<osg::Group> scene;
    if (!file.empty())
        scene = sceneFromFile(file);
    else
    {
        const figure::Figure f = figure::makeFigure(figure::Options());
        f.root->addUpdateCallback(new PoseCallback(f));
        scene = f.root;
    }
    if (!scene)
        return 1;

    if (folder.empty() && !std::getenv("DISPLAY"))
        folder = ".";
    if (!folder.empty())
        return renderHeadless(scene.get(), folder, width, height);

    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, width, height);
    viewer.setCameraManipulator(new osgGA::TrackballManipulator);
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.setSceneData(scene.get());
    return viewer.run();
}
