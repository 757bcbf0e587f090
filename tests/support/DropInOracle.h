// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#pragma once

// The identity oracle of issue 10: a scene is rendered as plain OpenSceneGraph draws it and with
// its model below a barely non-linear DeformationGrid (the identity plus 1e-4 of the extent, so
// that the vertex-shader path is taken); the two pictures must agree. Under a real deformation
// the oracle is the CPU bake (osgTrilinear::bakeDeformations) drawn by plain OSG.
//
// Two measures, on the headless renderer (OSMesa, llvmpipe):
// - silhouette mismatch: pixels covered (depth < 1) in exactly one picture, over the pixels
//   covered in either;
// - mean colour difference: mean |a - b| of the RGB channels (0..1) over the pixels covered in
//   both.

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/headless/Headless>

#include <osg/Group>
#include <osg/Image>

#include <functional>
#include <string>

namespace testsupport
{

/** The camera and the frame loop of an oracle render. */
struct OracleView
{
    int width = 128;
    int height = 128;
    osg::Vec3d eye = osg::Vec3d(1.5, -5.5, 2.5);
    osg::Vec3d center = osg::Vec3d(0.0, 0.0, -0.2);
    osg::Vec3d up = osg::Vec3d(0.0, 0.0, 1.0);
    double zNear = 0.5;
    double zFar = 50.0;
    bool headlight = true;
    /** Near and far fitted to the scene by the cull (osgViewer's default) instead of the two
     *  above. */
    bool computeNearFar = false;
    osg::Vec4 background = osg::Vec4(0.2f, 0.2f, 0.4f, 1.0f);
    /** Frames rendered; the last is compared (the first cull may not know the GL version). */
    unsigned int frames = 3;
    /** Called once the viewer is made, before the first frame (its camera's settings, slave
     *  cameras). */
    std::function<void(osgTrilinear::HeadlessViewer&)> setup;
    /** Called before frame i, e.g. to change state after the first frames. */
    std::function<void(unsigned int)> beforeFrame;
};

/** A scene for the oracle: root is rendered; model, a child of parent, is what gets deformed. */
struct OracleScene
{
    osg::ref_ptr<osg::Group> root;
    osg::ref_ptr<osg::Group> parent;
    osg::ref_ptr<osg::Node> model;
    OracleView view;
};

/** Builds a fresh scene each call (the oracle renders several copies). */
using OracleSceneBuilder = std::function<OracleScene()>;

/** The thresholds. */
struct OracleThresholds
{
    double silhouette = 0.01; ///< fraction of covered pixels
    double meanColour = 0.02; ///< mean channel difference, 0..1
};

/** How two pictures of a scene differ. */
struct OracleDifference
{
    bool comparable = false;
    double silhouette = 1.0;
    double meanColour = 1.0;
    unsigned int coveredExpected = 0; ///< pixels the expected picture covers
    unsigned int coveredActual = 0;
    unsigned int coveredEither = 0; ///< pixels covered in either picture
    unsigned int coveredOne = 0;    ///< pixels covered in exactly one
    unsigned int coveredBoth = 0;   ///< pixels covered in both (the mean colour's pixels)

    bool within(const OracleThresholds& t = OracleThresholds()) const
    {
        return comparable && silhouette <= t.silhouette && meanColour <= t.meanColour;
    }
};

/** One render: colour (RGBA8) and depth (float) of the last frame. */
struct OracleRender
{
    osg::ref_ptr<osg::Image> color;
    osg::ref_ptr<osg::Image> depth;
    bool valid() const { return color.valid() && depth.valid(); }
};

/** The headless viewer's options of an oracle view (fixed near/far, depth captured). */
osgTrilinear::RenderOptions oracleRenderOptions(const OracleView& view);

/** Renders root with the view (a new headless viewer). */
OracleRender renderOracleView(osg::Node* root, const OracleView& view);

/** The two measures; not comparable when sizes differ or a render failed. */
OracleDifference compareOracleRenders(const OracleRender& expected, const OracleRender& actual);

/** A DeformationGrid whose domain is the box padded by half its size: the identity except one
 *  corner moved by 1e-4 of the extent (non-linear, so the GPU path is taken). */
osg::ref_ptr<osgTrilinear::DeformationGrid> makeBarelyNonLinearGrid(const osg::BoundingBox& box);

/** A clearly visible deformation of the box (a bend and a twist sampled into an 8x8x8 grid). */
osg::ref_ptr<osgTrilinear::DeformationGrid> makeRealDeformation(const osg::BoundingBox& box);

/** A DeformationGrid that is the rigid motion (rotation and translation, an OSG row-vector
 *  matrix) on the box padded by half its size, with one corner moved by 1e-4 of the extent
 *  (non-linear, so the GPU path is taken): moves the model as far as it likes while plain OSG
 *  with an osg::MatrixTransform of the same motion stays the oracle. */
osg::ref_ptr<osgTrilinear::DeformationGrid> makeBarelyNonLinearMotion(const osg::BoundingBox& box,
                                                                      const osg::Matrixd& motion);

/** The model's bounding box (ComputeBoundsVisitor). */
osg::BoundingBox modelBox(const OracleScene& scene);

/** Puts deformation between scene.parent and scene.model. */
void insertDeformation(OracleScene& scene, osgTrilinear::DeformationGrid* deformation);

/** What an oracle comparison saw. */
struct OracleOutcome
{
    OracleDifference difference;
    OracleRender expected, actual;
    bool gpuPathTaken = false; ///< a grid texture was uploaded while rendering the actual picture
};

/** Plain scene (expected) against the scene with the barely non-linear grid (actual);
 *  adjustDeformed, when given, is called on the deformed scene before it is rendered (e.g. to
 *  change its state during the frames through its view's beforeFrame). */
OracleOutcome runIdentityOracle(const OracleSceneBuilder& build,
                                const std::function<void(OracleScene&)>& adjustDeformed = nullptr);

/** The model below an osg::MatrixTransform of motion, drawn by plain OSG (expected), against
 *  the model below makeBarelyNonLinearMotion() of the same motion (actual). */
OracleOutcome runMotionOracle(const OracleSceneBuilder& build, const osg::Matrixd& motion);

/** The CPU bake of the real deformation (expected) against the GPU path (actual). */
OracleOutcome runBakeOracle(const OracleSceneBuilder& build);

/** Two plain scenes, e.g. with a feature on and off, to check that a case can fail. */
OracleOutcome runPlainPair(const OracleSceneBuilder& a, const OracleSceneBuilder& b);

/** Writes <name>_expected.png, <name>_actual.png and <name>_diff.png for a failed case. */
void writeOracleImages(const OracleOutcome& outcome, const std::string& name);

} // namespace testsupport
