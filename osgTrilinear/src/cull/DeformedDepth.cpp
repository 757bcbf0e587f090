// SPDX-License-Identifier: MIT
#include "cull/DeformedDepth.h"

#include <osgTrilinear/Convert>

#include "cull/PathCache.h"

#include <osgUtil/CullVisitor>
#include <osgUtil/RenderStage>

#include <functional>

namespace osgTrilinear
{

namespace
{

bool sortsByDepth(const osgUtil::RenderBin& bin)
{
    switch (bin.getSortMode())
    {
    case osgUtil::RenderBin::SORT_FRONT_TO_BACK:
    case osgUtil::RenderBin::SORT_BACK_TO_FRONT:
    case osgUtil::RenderBin::SORT_BY_STATE_THEN_FRONT_TO_BACK:
        return true;
    default:
        return bin.getSortCallback() != nullptr; // it may read the depths
    }
}

void forEachBin(const osgUtil::RenderBin& bin,
                const std::function<void(const osgUtil::RenderBin&)>& f)
{
    f(bin);
    for (const auto& child : bin.getRenderBinList())
        forEachBin(*child.second, f);
}

class NestedMark : public osg::Referenced
{
public:
    explicit NestedMark(const std::shared_ptr<DeformationPath>& path) : path(path) {}
    std::weak_ptr<DeformationPath> path;
};

// The space of the leaves of sg: through the innermost nested deformation above it, else the
// outermost's; false when sg is not below root.
bool spaceOf(const osgUtil::StateGraph* sg, const osgUtil::StateGraph& root, DeformedSpace& space)
{
    std::shared_ptr<DeformationPath> nested;
    for (; sg; sg = sg->_parent)
    {
        if (sg == &root)
        {
            if (nested)
            {
                space.inner = &nested->inner();
                space.origin = convert::toOsg(nested->domainOrigin());
            }
            return true;
        }
        if (!nested && sg->getStateSet())
            if (const NestedMark* m =
                    dynamic_cast<const NestedMark*>(sg->getStateSet()->getUserData()))
                nested = m->path.lock();
    }
    return false;
}

} // namespace

DepthSortMark markDepthSorted(osgUtil::CullVisitor& cv)
{
    DepthSortMark mark;
    mark.stage = cv.getCurrentRenderStage();
    if (mark.stage)
        forEachBin(*mark.stage,
                   [&mark](const osgUtil::RenderBin& bin)
                   {
                       if (sortsByDepth(bin))
                           mark.bins.emplace_back(&bin, bin.getStateGraphList().size());
                   });
    return mark;
}

void markNestedStateSet(osg::StateSet& stateSet, const std::shared_ptr<DeformationPath>& path)
{
    // A nested StateSet belongs to one path for its whole life (DeformationPath::nested()).
    stateSet.setUserData(new NestedMark(path));
}

void deformDepths(const DepthSortMark& mark, osgUtil::CullVisitor& cv,
                  const osgUtil::StateGraph& root, const DeformedSpace& space)
{
    if (!mark.stage || mark.stage != cv.getCurrentRenderStage())
        return;
    forEachBin(*mark.stage,
               [&](const osgUtil::RenderBin& bin)
               {
                   if (!sortsByDepth(bin))
                       return;
                   std::size_t first = 0; // a bin made during the subgraph's cull: all of it
                   for (const auto& b : mark.bins)
                       if (b.first == &bin)
                           first = b.second;
                   const osgUtil::RenderBin::StateGraphList& list = bin.getStateGraphList();
                   for (std::size_t i = first; i < list.size(); ++i)
                   {
                       DeformedSpace leafSpace = space;
                       if (!spaceOf(list[i], root, leafSpace))
                           continue;
                       const DeformedSpace* s = &leafSpace;
                       for (const osg::ref_ptr<osgUtil::RenderLeaf>& leaf : list[i]->_leaves)
                       {
                           const osg::BoundingBox& bb = leaf->getDrawable()->getBoundingBox();
                           if (bb.valid() && leaf->_modelview.valid())
                               leaf->_depth = float(-s->toEye(bb.center(), *leaf->_modelview).z());
                       }
                   }
               });
}

} // namespace osgTrilinear
