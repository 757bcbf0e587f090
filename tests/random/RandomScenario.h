// SPDX-License-Identifier: MIT
// The randomized differential test of whole graphs (issue 24): a scenario is a list of
// operations, drawn from one seed, that builds a random DAG of OpenSceneGraph groups and
// osgTrilinear deformations and then edits it frame after frame. Every operation carries its
// own seed, from which its parameters are drawn when it runs, so that a scenario with some
// operations removed (the shrinker's step) still runs the others exactly as before; an
// operation whose nodes are gone, or that would make a cycle, does nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace randomgraph
{

/** What a node operation makes. */
enum class NodeKind
{
    Group,
    Matrix,       ///< osg::MatrixTransform, a rotation, uniform scale and translation
    LinearCuboid, ///< TrilinearTransform whose corners are an affine image of its domain
    BentCuboid,   ///< TrilinearTransform with non-linear corners
    Grid,         ///< DeformationGrid (trilinear, Catmull-Rom or B-spline, 1..4 cells an axis)
    Switch,
    Lod,             ///< osg::LOD whose children are either always or never in range
    Geode,           ///< a leaf: a sphere or a square, with colours and texture coordinates
    Attachment,      ///< osgTrilinear::Attachment on a small skinned figure of its own (a Rig host)
    PagedLod,        ///< a leaf: osg::PagedLOD whose one child is a file (a Geode) the test wrote
    TwistGrid,       ///< DeformationGrid turning its content about one of its axes by 2.2 to 3.1
                     ///< radians, the angle varying along that axis, over a small sphere of its own
                     ///< off the axis: content far from its own box
    MorphAttachment, ///< DeformationGrid driven by an osgTrilinear::UpdateAttachment on an
                     ///< osgAnimation::MorphGeometry host of its own
};

enum class OpType
{
    MakeNode,      ///< a: unused; kind, seed
    Link,          ///< a parent (-1: the root), b child
    Reshape,       ///< a deformation: new control points or corners from seed
    MovePoint,     ///< a grid or cuboid: one control point moved
    SetDomain,     ///< a deformation: a new domain (control points kept)
    SetResolution, ///< a grid: new resolution (identity), then resampled or not
    SetInterpolation,
    SetMode,         ///< a deformation: PRECISE or HARDWARE
    SetNormalMethod, ///< every deformation: DIRECT (some INHERIT) or TANGENT_SPACE
    SetMatrix,       ///< a matrix transform: a new matrix
    Reparent,        ///< b leaves all its parents and goes below a
    AddChild,        ///< b below a as well (a shared child)
    RemoveChild,     ///< b leaves one of its parents
    Toggle,          ///< a switch or LOD: one child's value flipped
    CastsNoShadow,   ///< a: a node whose mask loses (seed odd) or regains the shadow casting bit
    SetStrength,     ///< a deformation: a strength in [0.2, 1] (one in four: 1) from seed
    SetBorderRule,   ///< a grid: LINEAR, CLAMPED or ZERO ghost points from seed
    Pose, ///< an attachment: its host figure posed at a time drawn from seed, or its morph's
          ///< weights drawn from seed
};

struct Op
{
    int id = 0; ///< its index in the generated scenario; nodes are named by their MakeNode's id
    OpType type = OpType::MakeNode;
    int frame = -1; ///< -1: the build, before the first frame
    int a = -1;     ///< node (id of its MakeNode op), -1 the root where a parent is meant
    int b = -1;
    NodeKind kind = NodeKind::Group;
    std::uint32_t seed = 0;
};

/** How the three pictures of a scenario draw the graph: as it is, below an
 *  osgShadow::ShadowedScene over a floor, lit by the frame's directional light (the technique
 *  of the pass: ViewDependentShadowMap or ShadowMap), or by a render-to-texture camera whose
 *  texture is shown over the whole picture. */
enum class Pass
{
    Plain,
    ViewDependentShadowMap,
    ShadowMap,
    RenderToTexture,
};

struct Scenario
{
    std::uint32_t seed = 0;
    int frames = 0;
    std::vector<Op> ops;
    Pass pass = Pass::Plain;
};

/** The scenario of a seed: 4 to 14 nodes, 3 to 8 frames of edits. Attachments and PagedLODs
 *  come from a second random stream of the seed, twist grids and morph-hosted attachments from
 *  a third, the deformer controls (strengths, border rules) from a fourth, their operations
 *  after all others: the operations of the other kinds and their ids are those of the generator
 *  before them (the regression cases name operations by id). The pass comes from a stream of
 *  its own: two seeds in five plain, one in five through each shadow technique, one drawn to a
 *  texture. */
Scenario generateScenario(std::uint32_t seed);

/** The scenario with only the operations whose id is in keep. */
Scenario keepOps(const Scenario& s, const std::vector<int>& keep);

/** One line per operation, for failure messages and the regression cases. */
std::string describe(const Scenario& s);

const char* name(OpType t);
const char* name(NodeKind k);
const char* name(Pass p);

} // namespace randomgraph
