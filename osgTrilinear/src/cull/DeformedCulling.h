// SPDX-License-Identifier: MIT
// Culling and near/far below an outermost non-linear deformation (internal).
#pragma once

#include <osgTrilinear/DeformationNode>

#include <osg/CullingSet>

namespace osgUtil
{
class CullVisitor;
}

namespace osgTrilinear
{

/**
 * While it lives, below an outermost deformation: the near and far planes come from the node's
 * deformed bound (computed here, once), and culling and near/far computation are off for the
 * subgraph, whose model-view matrices do not reach eye space (the shader deforms later). The
 * node itself was culled against its deformed bound. Restores both on destruction. Does nothing
 * for a nested deformation.
 */
class DeformedCulling
{
public:
    DeformedCulling(DeformationNode& node, osgUtil::CullVisitor& cv, bool outermost);
    ~DeformedCulling();
    DeformedCulling(const DeformedCulling&) = delete;
    DeformedCulling& operator=(const DeformedCulling&) = delete;

private:
    osgUtil::CullVisitor* _cv = nullptr;
    osg::CullingSet::Mask _savedMask = 0;
    int _savedNearFarMode = 0;
};

/**
 * While it lives, below an outermost deformation on the GPU path: the StateSets that the cull
 * visitor applies to the drawables inside a state frustum (osg::CullingSet's state frustums:
 * osgSim::OverlayNode's overlay texture and its texture generation) are pushed above the node's
 * own when its deformed bound meets their frustum, and taken out of the culling sets below, where
 * the visitor would test the drawables' undeformed boxes (and the nodekit, which mirrors the state
 * above a deformation into its program, would not see them). Restores both on destruction.
 */
class DeformedStateFrustums
{
public:
    /** Whether there are state frustums to handle for a deformation (outermost: no deformation
     *  above it in this cull); constructed only then. */
    static bool needed(osgUtil::CullVisitor& cv, bool outermost);
    DeformedStateFrustums(DeformationNode& node, osgUtil::CullVisitor& cv);
    ~DeformedStateFrustums();
    DeformedStateFrustums(const DeformedStateFrustums&) = delete;
    DeformedStateFrustums& operator=(const DeformedStateFrustums&) = delete;

private:
    osgUtil::CullVisitor* _cv;
    osg::CullingSet::StateFrustumList _current, _projection;
    unsigned int _pushed = 0;
};

} // namespace osgTrilinear
