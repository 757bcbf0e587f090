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

} // namespace osgTrilinear
