// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The paper's Figure 8 in spirit: an animated, skinned figure (built here with osgAnimation, or
// the first RigGeometry of an osgAnimation model file) with a chain of spheres attached along
// its back by anchors on the skinned mesh: a plain DeformationGrid driven by an
// osgTrilinear::UpdateAttachment, its update callback (FigureScene.h builds the figure's, which
// the tests share). Without a display (or with --headless <folder>) five animation frames, 0.6 s
// of animation apart, go to PNGs, the camera framing the model (or figure); with a display the
// viewer opens.
//
//   osgtrilinear_attach [--headless <folder>] [--size WxH] [model.osgt]
#include "FigureScene.h"

#include "../common/ExampleSupport.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/UpdateAttachment>

#include <osg/ComputeBoundsVisitor>
#include <osgAnimation/AnimationManagerBase>
#include <osgAnimation/BasicAnimationManager>
#include <osgDB/ReadFile>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{

/** Poses the built figure from the frame's simulation time (a model file animates itself, from
 *  the same time): the headless frames choose it, so that they do not depend on the render
 *  speed. */
class PoseCallback : public osg::NodeCallback
{
public:
    explicit PoseCallback(const figure::Figure& f) : _figure(f) {}
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        _figure.pose(nv->getFrameStamp() ? nv->getFrameStamp()->getSimulationTime() : 0.0);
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
    // A plain grid driven by the anchors (its update callback).
    osg::ref_ptr<osgTrilinear::UpdateAttachment> driver = new osgTrilinear::UpdateAttachment;
    driver->setHost(find.rig.get());
    driver->setAnchors(osgTrilinear::placement::alongPolyline(*find.rig, back, 8));
    const int spheres = 8;
    const double length = 0.6 * h, w = length / spheres;
    driver->setThickness(w);
    driver->setWidth(w);
    osg::ref_ptr<osgTrilinear::DeformationGrid> a = new osgTrilinear::DeformationGrid;
    a->setUpdateCallback(driver.get());
    a->setDomain(osg::BoundingBoxd(0.0, -0.5 * w, 0.0, length, 0.5 * w, w));
    a->addChild(figure::makeChain(spheres, length).get());
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(model.get());
    root->addChild(a.get()); // after the model: the skeleton has updated when the anchors read it
    return root;
}

/** A view of the model from the front right, a little above (z up): the bound's sphere with a
 *  margin fills the vertical field of view. */
examples::View frameModel(const osg::Node& model, double fovyDegrees)
{
    const osg::BoundingSphere bound = model.getBound();
    const double radius = bound.valid() && bound.radius() > 0.0 ? bound.radius() : 1.0;
    const double distance = 1.15 * radius / std::sin(osg::DegreesToRadians(0.5 * fovyDegrees));
    osg::Vec3d direction(9.0, -5.0, 1.0);
    direction.normalize();
    const osg::Vec3d centre = bound.valid() ? osg::Vec3d(bound.center()) : osg::Vec3d();
    return examples::View{centre + direction * distance, centre, osg::Vec3d(0.0, 0.0, 1.0)};
}

int renderHeadless(osg::Group* scene, const std::string& folder, int width, int height)
{
    osgTrilinear::RenderOptions options;
    options.width = width;
    options.height = height;
    // The model (the scene's first child): the chain's grid has its place only after the first
    // update, and its bound before that (its domain at the origin) would widen the view.
    options.viewMatrix = frameModel(*scene->getChild(0), options.fovy).matrix();
    std::vector<examples::Variant> frames;
    for (int i = 0; i < 5; ++i)
    {
        frames.emplace_back("attach_" + std::to_string(i) + ".png", scene);
        frames.back().time = 0.6 * i; // 0.6 s of animation between frames
    }
    return examples::renderVariants("osgtrilinear_attach", options, folder, frames);
}

} // namespace

int main(int argc, char** argv)
{
    examples::Arguments args;
    args.width = 640;
    args.height = 480;
    std::string file;
    const examples::ExtraOption model = [&file](int, char** argv, int& a)
    {
        if (argv[a][0] == '-')
            return false;
        file = argv[a];
        return true;
    };
    if (!examples::parseArguments(argc, argv, args, model, "[model]"))
        return 2;

    osg::ref_ptr<osg::Group> scene;
    if (!file.empty())
        scene = sceneFromFile(file);
    else
    {
        figure::Options o;
        o.updateAttachment = true;
        const figure::Figure f = figure::makeFigure(o);
        f.root->addUpdateCallback(new PoseCallback(f));
        scene = f.root;
    }
    if (!scene)
        return 1;

    // Without a display the frames go to the working folder.
    if (!args.headless && !std::getenv("DISPLAY"))
    {
        args.headless = true;
        args.folder = ".";
    }
    if (args.headless)
        return renderHeadless(scene.get(), args.folder, args.width, args.height);
    // The trackball's own home on the animated figure.
    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, args.width, args.height);
    viewer.setCameraManipulator(new osgGA::TrackballManipulator);
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.setSceneData(scene.get());
    return viewer.run();
}
