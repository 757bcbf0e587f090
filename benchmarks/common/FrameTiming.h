// SPDX-License-Identifier: MIT
// Frame timing on the headless renderer, shared by the frame and cull benchmarks: one timed
// frame, the variants of a scene (the children of an osg::Switch) with their samples, and
// interleaved rounds over them.
#pragma once

#include <osgTrilinear/headless/Headless>

#include <osg/BoundingSphere>
#include <osg/Switch>

#include <string>
#include <vector>

namespace benchsupport
{

/** One frame: wall clock of renderFrame() and what osgViewer's camera stats say of it. */
struct FrameSample
{
    double wallMs = 0.0; ///< renderFrame(): update, cull, draw and glFinish
    double cullMs = 0.0; ///< camera stats "Cull traversal time taken"
    double drawMs = 0.0; ///< camera stats "Draw traversal time taken"
    double drawables = 0.0;
    double vertices = 0.0;
    unsigned int compositions = 0; ///< DeformationStatistics during the frame
    unsigned int uploads = 0;
    bool ok = false; ///< the frame was drawn
};

/** One variant of a scene: a row of a benchmark's table. */
struct Variant
{
    std::string key;
    std::string description;
    std::vector<double> wall, cull, draw; ///< the timed frames
    double drawables = -1.0;
    bool countsDiffer = false; ///< the drawable count changed between timed frames
    FrameSample first;         ///< the very first frame it was shown (a warm-up frame)
    bool hasFirst = false;
    unsigned int timedCompositions = 0, timedUploads = 0; ///< summed over the timed frames

    void add(const FrameSample& s);
};

/** Frames per second of the median timed frame; 0 when none. */
double fpsOf(const Variant& v);

/** Turns on the camera stats renderTimed() reads. */
void enableStats(osgTrilinear::HeadlessViewer& viewer);

/** Renders one frame and times it. The deformation statistics are read before and after, not
 *  reset, so a caller can still sum them over many frames. */
FrameSample renderTimed(osgTrilinear::HeadlessViewer& viewer);

/** Shows child index of the switch, renders warmup frames (the variant's first frame recorded)
 *  and then frames timed frames into the variant; false when a frame was not drawn. */
bool runVariant(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw, unsigned int index,
                Variant& variant, int warmup, int frames);

/** rounds rounds over all variants (child i of the switch is variant i), the order rotated
 *  each round so that no variant always follows the same one; false when a frame was not
 *  drawn. */
bool runRounds(osgTrilinear::HeadlessViewer& viewer, osg::Switch* sw,
               std::vector<Variant>& variants, int rounds, int warmup, int frames);

/** Workaround: the nodekit's shared default programs are not reachable from the scene graph,
 *  so closing a viewer's context does not release them; the next context (which gets the same
 *  context ID) would then use the dead context's program handles ("invalid value" per draw and
 *  fixed-function rendering). Release them for the viewer's context before it goes. */
void releaseDefaultPrograms(osgTrilinear::HeadlessViewer& viewer);

/** Options for a width x height frame of bound with a fixed near/far around it (the minimal
 *  shader's group computes none), no colour read-back (the final draw callback does glFinish()
 *  instead), seen from view or, without one, from the home position of bound. */
osgTrilinear::RenderOptions fixedNearFarOptions(int width, int height,
                                                const osg::BoundingSphere& bound,
                                                const osg::Matrixd* view = nullptr);

/** The projection of fixed options (their field of view, aspect and near/far). */
osg::Matrixd projectionOf(const osgTrilinear::RenderOptions& o);

} // namespace benchsupport
