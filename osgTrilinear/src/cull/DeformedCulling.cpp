// SPDX-License-Identifier: MIT
#include "cull/DeformedCulling.h"

#include <osgUtil/CullVisitor>

namespace osgTrilinear
{

DeformedCulling::DeformedCulling(DeformationNode& node, osgUtil::CullVisitor& cv, bool outermost)
{
    if (!outermost)
        return;
    _cv = &cv;
    const osg::CullSettings::ComputeNearFarMode mode = cv.getComputeNearFarMode();
    if (mode != osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR)
    {
        node.getBound();
        const osg::BoundingBoxd& box = node.getDeformedBox();
        if (box.valid())
        {
            // The box relative to its centre (small in float far from the origin), the centre
            // in the double-precision matrix.
            const osg::Vec3d c = box.center();
            cv.updateCalculatedNearFar(osg::Matrixd::translate(c) * *cv.getModelViewMatrix(),
                                       osg::BoundingBox(box._min - c, box._max - c));
        }
    }
    osg::CullingSet& projection = cv.getProjectionCullingStack().back();
    _savedMask = projection.getCullingMask();
    _savedNearFarMode = int(mode);
    projection.setCullingMask(0);
    cv.setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
}

DeformedCulling::~DeformedCulling()
{
    if (!_cv)
        return;
    _cv->setComputeNearFarMode(osg::CullSettings::ComputeNearFarMode(_savedNearFarMode));
    _cv->getProjectionCullingStack().back().setCullingMask(_savedMask);
}

bool DeformedStateFrustums::needed(osgUtil::CullVisitor& cv, bool outermost)
{
    return outermost && !cv.getCurrentCullingSet().getStateFrustumList().empty();
}

DeformedStateFrustums::DeformedStateFrustums(DeformationNode& node, osgUtil::CullVisitor& cv)
    : _cv(&cv)
{
    osg::CullingSet& current = cv.getCurrentCullingSet();
    const osg::BoundingSphere& bound = node.getBound();
    for (osg::CullingSet::StateFrustumPair& sf : current.getStateFrustumList())
        if (sf.first.valid() && sf.second.contains(bound))
        {
            cv.pushStateSet(sf.first.get());
            ++_pushed;
        }
    // (Swapped out and back: their polytopes' mask stacks stay as the visitor left them.)
    _current.swap(current.getStateFrustumList());
    _projection.swap(cv.getProjectionCullingStack().back().getStateFrustumList());
}

DeformedStateFrustums::~DeformedStateFrustums()
{
    _cv->getCurrentCullingSet().getStateFrustumList().swap(_current);
    _cv->getProjectionCullingStack().back().getStateFrustumList().swap(_projection);
    for (unsigned int i = 0; i < _pushed; ++i)
        _cv->popStateSet();
}

} // namespace osgTrilinear
