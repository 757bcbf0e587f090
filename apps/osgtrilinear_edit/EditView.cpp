// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "EditView.h"

#include <osgTrilinear/headless/Headless>

#include <osg/Depth>
#include <osg/PolygonOffset>

namespace edit
{

bool parseCageMode(const std::string& name, CageMode& mode)
{
    if (name == "on")
        mode = CageMode::ON;
    else if (name == "off")
        mode = CageMode::OFF;
    else if (name == "only")
        mode = CageMode::ONLY;
    else
        return false;
    return true;
}

const char* viewNames()
{
    return "home, x, -x, y, -y, z, -z or iso";
}

bool viewMatrix(const std::string& name, const osg::BoundingSphere& bound,
                const osg::Matrixd& projection, osg::Matrixd& view)
{
    const osg::Matrixd home =
        osgTrilinear::HeadlessViewer::computeHomeViewMatrix(bound, projection);
    if (name == "home")
    {
        view = home;
        return true;
    }
    // The eye's side of the scene and the up direction.
    osg::Vec3d side, up(0.0, 0.0, 1.0);
    if (name == "x" || name == "-x")
        side.x() = name[0] == '-' ? -1.0 : 1.0;
    else if (name == "y" || name == "-y")
        side.y() = name[0] == '-' ? -1.0 : 1.0;
    else if (name == "z" || name == "-z")
    {
        side.z() = name[0] == '-' ? -1.0 : 1.0;
        up = osg::Vec3d(0.0, 1.0, 0.0);
    }
    else if (name == "iso")
        side = osg::Vec3d(1.0, -1.0, 1.0) / std::sqrt(3.0);
    else
        return false;
    // The distance of osgviewer's home: the eye of the home view lies on -y of the centre.
    const osg::Vec3d center = bound.center();
    const osg::Vec3d homeEye = osg::Vec3d() * osg::Matrixd::inverse(home);
    const double distance = (homeEye - center).length();
    view = osg::Matrixd::lookAt(center + side * distance, center, up);
    return true;
}

osg::ref_ptr<osg::Group> pictureScene(osg::Node* model, osg::Group* cageGroup,
                                      const std::vector<osgTrilinear::LatticeCage*>& cages,
                                      CageMode mode)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    if (mode != CageMode::ONLY)
    {
        osg::ref_ptr<osg::Group> pushedBack = new osg::Group;
        pushedBack->getOrCreateStateSet()->setAttributeAndModes(new osg::PolygonOffset(1.0f, 4.0f));
        pushedBack->addChild(model);
        root->addChild(pushedBack.get());
    }
    if (mode != CageMode::OFF)
        root->addChild(cageGroup);
    for (osgTrilinear::LatticeCage* cage : cages)
    {
        cage->setDrawOnTop(mode == CageMode::ONLY);
        // A point drawn after the lines that meet it at the same depth still shows.
        if (mode == CageMode::ON)
            cage->getPointGeometry()->getOrCreateStateSet()->setAttribute(
                new osg::Depth(osg::Depth::LEQUAL));
    }
    return root;
}

} // namespace edit
