// SPDX-License-Identifier: MIT
#include <osgTrilinear/Intersection>

#include <osg/Geometry>

namespace osgTrilinear
{

bool computeUndeformedPoint(const osgUtil::LineSegmentIntersector::Intersection& hit,
                            osg::Vec3d& local)
{
    const osg::Geometry* g = hit.drawable.valid() ? hit.drawable->asGeometry() : nullptr;
    const osg::Vec3Array* v =
        g ? dynamic_cast<const osg::Vec3Array*>(g->getVertexArray()) : nullptr;
    if (!v || hit.indexList.empty() || hit.indexList.size() != hit.ratioList.size())
        return false;
    osg::Vec3d p;
    for (std::size_t i = 0; i < hit.indexList.size(); ++i)
    {
        if (hit.indexList[i] >= v->size())
            return false;
        p += osg::Vec3d((*v)[hit.indexList[i]]) * hit.ratioList[i];
    }
    local = p;
    return true;
}

} // namespace osgTrilinear
