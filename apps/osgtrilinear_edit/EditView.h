// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The headless picture of osgtrilinear_edit: where the camera looks from (--view) and how the
// cages are drawn (--cage). With the model, the cages are depth-tested against it (hidden
// lines), so that a lattice seen edge-on (a twist seen down its axis, 32 layers of lines) hides
// no more of the model than the cage's parts in front of it.
#pragma once

#include <osgTrilinear/lattice/LatticeCage>

#include <osg/Matrixd>

#include <optional>
#include <string>
#include <vector>

namespace edit
{

enum class CageMode
{
    ON,  ///< the model and the parts of the cages that are not behind it
    OFF, ///< the model alone
    ONLY ///< the cages alone
};

/** "on", "off" or "only"; false for anything else. */
bool parseCageMode(const std::string& name, CageMode& mode);

/**
 * The view of --view: "home" (osgviewer's start: from -y, z up), "x", "-x", "y", "-y", "z", "-z"
 * (the eye on that side of the scene, looking at its centre; z up, y up for the z views) or "iso"
 * (from +x -y +z). At the distance of osgviewer's home, so the scene's bounding sphere fits.
 * False for another name.
 */
bool viewMatrix(const std::string& name, const osg::BoundingSphere& bound,
                const osg::Matrixd& projection, osg::Matrixd& view);

/** The names viewMatrix() takes, for messages and the usage. */
const char* viewNames();

/**
 * The picture's scene for mode: model (below a group that pushes its polygons back by a polygon
 * offset, so that cage lines and points on its surface win the depth test) and cages, depth-
 * tested against each other; or one of them alone (the cages drawn on top, as in the viewer).
 * The model itself is not changed (it is saved as it is).
 */
osg::ref_ptr<osg::Group> pictureScene(osg::Node* model, osg::Group* cageGroup,
                                      const std::vector<osgTrilinear::LatticeCage*>& cages,
                                      CageMode mode);

} // namespace edit
