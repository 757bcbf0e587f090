// SPDX-License-Identifier: MIT
// Positional state below a non-linear deformation (lights, clip planes): placed at its deformed
// position (internal).
#pragma once

#include <osgTrilinear/math/Grid>

#include <osg/Matrixd>
#include <osg/Vec3d>

#include <cstddef>

namespace osgUtil
{
class CullVisitor;
class RenderStage;
class StateGraph;
} // namespace osgUtil

namespace osg
{
class StateSet;
}

namespace osgTrilinear
{

/** Where the cull of a deformation's subgraph starts adding positional state. */
struct PositionalStateMark
{
    osgUtil::RenderStage* stage = nullptr;
    std::size_t first = 0;
};

/** Marks the render stage's positional state before the subgraph is culled. */
PositionalStateMark markPositionalState(osgUtil::CullVisitor& cv);

/**
 * Places the lights and clip planes that the subgraph's cull added since mark (osg::LightSource,
 * osg::ClipNode below the deformation, RELATIVE_RF) where the deformation puts them: the
 * matrix they are applied with becomes their own matrix followed by the local affine map of grid
 * at the light's position (the frame's origin for directional lights and clip planes). grid is
 * the outermost deformation's own grid (then the model-view matrix at it follows) or, for a
 * nested path, its inner stage (its local space -> the outermost deformation's local space): such
 * entries wait for the outermost deformation to place them the rest of the way. domainOrigin: the
 * translation the cull pushed below the node (its grid's domain centre, for precision).
 */
void deformPositionalState(const PositionalStateMark& mark, osgUtil::CullVisitor& cv,
                           const math::Grid& grid, bool outermost,
                           const osg::Matrixd& outerModelView, const osg::Vec3d& domainOrigin);

/**
 * The modes of the osg::TexGenNodes culled into the render stage so far (positional texture
 * state, applied for the whole stage), as the default program's per-unit TexGen mode defines on
 * an outermost deformation's StateSet: without them a unit with texture generation on and no
 * TexGen in a StateSet is taken as EYE_LINEAR (which needs no define). Units where a StateSet
 * reaching the deformation
 * (reaching: the state graph node above it) has a TexGen of its own are left alone, as are
 * StateSets below with one (their defines are nearer the drawables).
 */
void defineTexGenNodeModes(osgUtil::CullVisitor& cv, const osgUtil::StateGraph* reaching,
                           osg::StateSet& stateSet);

} // namespace osgTrilinear
