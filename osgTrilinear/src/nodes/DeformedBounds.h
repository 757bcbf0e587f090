// SPDX-License-Identifier: MIT
// What bounds visitors see below a non-linear deformation (internal).
#pragma once

#include <osg/BoundingBox>
#include <osg/ref_ptr>

namespace osg
{
class Drawable;
class NodeVisitor;
} // namespace osg

namespace osgTrilinear
{

class DeformationNode;

/**
 * True for the visitors that frame something from the boxes of the drawables they meet, mapped
 * by the matrices of the transforms above them: osg::ComputeBoundsVisitor (ShadowMap's and
 * ShadowTexture's shadow cameras, an application's fit of the view) and the osg::CullStack
 * visitors other than osgUtil::CullVisitor and osg::CollectOccludersVisitor
 * (ViewDependentShadowMap's light-space bounds). Below a non-linear deformation those matrices
 * are the identity, and the drawables' boxes are their undeformed ones.
 */
bool readsDrawableBounds(osg::NodeVisitor& nv);

/**
 * Instead of the children's traversal: hands nv, for each drawable below node that nv's masks
 * and traversal mode reach, a drawable that holds only the deformed image of its box (in node's
 * parent space, where nv's matrix stands: the node's own matrix is the identity). Nested
 * non-linear deformations take the same step inside, so the boxes follow the whole path.
 */
void visitDeformedBounds(const DeformationNode& node, osg::NodeVisitor& nv);

/**
 * A drawable that draws nothing and holds the box of a deformation's deformed children, for a
 * render leaf beside theirs: osgShadow's techniques that frame a shadow camera from render leaves
 * (ViewDependentShadowMap's perspective shadow map, MinimalCullBoundsShadowMap and the LiSPSM
 * CB variant) read each leaf's drawable box under its model-view matrix, and the deformed
 * content's own leaves hold the undeformed boxes under the local model-view matrix.
 */
class DeformedBoundsLeaf
{
public:
    /** The drawable that holds box (in the deformation's parent space): a new one when the box
     *  changed, since a leaf of another camera may still hold the old one. Under the node's lock.
     */
    osg::ref_ptr<osg::Drawable> drawableFor(const osg::BoundingBoxd& box);

private:
    osg::BoundingBoxd _box;
    osg::ref_ptr<osg::Drawable> _drawable;
};

} // namespace osgTrilinear
