// SPDX-License-Identifier: MIT
#include "cpu/CpuDeformation.h"

#include "Registry.h"

#include <osgTrilinear/Capabilities>

#include "cpu/SubgraphSignature.h"

#include <osg/GLExtensions>
#include <osg/Geometry>
#include <osg/MatrixTransform>
#include <osg/Notify>
#include <osg/VertexArrayState>
#include <osg/buffered_value>
#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>
#include <osgUtil/PolytopeIntersector>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <algorithm>
#include <vector>

namespace osgTrilinear
{

bool usesGpuPath(const osgUtil::CullVisitor& cv)
{
    if (getCpuDeformationForced())
        return false;
    const unsigned int contextID = cv.getState() ? cv.getState()->getContextID() : 0;
    const osg::GLExtensions* extensions = osg::GLExtensions::Get(contextID, false);
    if (!extensions)
        return false; // extensions unknown yet: draw on the CPU this once
    if (isGpuPathSupported(*extensions))
        return true;
    if (Registry::instance().firstNotice(contextID, "no GPU path"))
    {
        OSG_WARN << "osgTrilinear: the GL context " << contextID << " (OpenGL "
                 << extensions->glVersion << ", GLSL " << extensions->glslLanguageVersion
                 << ") lacks what the GPU path needs (OpenGL 3.0, GLSL 1.30, "
                 << "3D textures); non-linear deformations are applied on the CPU" << std::endl;
    }
    return false;
}

namespace
{

/** Draws a baked geometry (through the callback it had, if any); at its first draw in a context
 *  the state's vertex arrays are disabled and its buffer objects forgotten, so that every array
 *  of the geometry is set. */
class FirstDrawSetsArrays : public osg::Drawable::DrawCallback
{
public:
    explicit FirstDrawSetsArrays(const osg::Drawable::DrawCallback* next) : _next(next) {}

    void drawImplementation(osg::RenderInfo& renderInfo,
                            const osg::Drawable* drawable) const override
    {
        osg::State* state = renderInfo.getState();
        // Sized for every context at construction: a context's draw thread writes its own slot.
        int& drawn = _drawn[state->getContextID()];
        if (!drawn)
        {
            drawn = 1;
            state->disableAllVertexArrays();
            if (osg::VertexArrayState* arrays = state->getCurrentVertexArrayState())
                arrays->resetBufferObjectPointers();
        }
        if (_next.valid())
            _next->drawImplementation(renderInfo, drawable);
        else
            drawable->drawImplementation(renderInfo);
    }

private:
    osg::ref_ptr<const osg::Drawable::DrawCallback> _next;
    mutable osg::buffered_value<int> _drawn;
};

osg::ref_ptr<osg::Group> bakeRelative(const DeformationNode& node,
                                      DeformationNode::NormalMethod method, BakeOrigins* origins,
                                      const osg::Vec3d& origin)
{
    osg::ref_ptr<osg::Group> group = new osg::Group;
    osg::ref_ptr<const DeformationNode> keep = &node;
    const PointMap deform = [keep, origin](const osg::Vec3d& x)
    { return keep->deform(x) - origin; };
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        group->addChild(bakeDeformations(*node.getChild(i), deform, method, origins).get());
    return group;
}

} // namespace

osg::ref_ptr<osg::Node> bakeChildren(DeformationNode& node, DeformationNode::NormalMethod method,
                                     BakeOrigins* origins)
{
    node.getBound();
    const osg::BoundingBoxd& box = node.getDeformedBox();
    const osg::Vec3d origin = box.valid() ? box.center() : osg::Vec3d();
    osg::ref_ptr<osg::MatrixTransform> placed =
        new osg::MatrixTransform(osg::Matrixd::translate(origin));
    osg::ref_ptr<osg::Group> group = bakeRelative(node, method, origins, origin);
    placed->addChild(group.get());
    if (origins)
    {
        // Not the application's nodes: left out of the hits' node paths.
        (*origins)[placed.get()] = nullptr;
        (*origins)[group.get()] = nullptr;
    }
    return placed;
}

osg::ref_ptr<osg::Node> bakeChildrenForDrawing(DeformationNode& node,
                                               DeformationNode::NormalMethod method)
{
    BakeOrigins made;
    osg::ref_ptr<osg::Node> baked = bakeChildren(node, method, &made);
    for (const auto& entry : made)
        if (entry.second && entry.first != entry.second)
            if (osg::Geometry* g = const_cast<osg::Node*>(entry.first)->asGeometry())
                g->setDrawCallback(new FirstDrawSetsArrays(g->getDrawCallback()));
    return baked;
}

namespace
{

// Hits on the baked copy report the originals: drawable and node path.
template <class Hit> void restoreOrigins(Hit& hit, const BakeOrigins& origins)
{
    auto d = origins.find(hit.drawable.get());
    if (d == origins.end())
        return;
    hit.drawable = static_cast<osg::Drawable*>(d->second);
    osg::NodePath path;
    for (osg::Node* n : hit.nodePath)
    {
        auto o = origins.find(n);
        if (o == origins.end())
            path.push_back(n);
        else if (o->second)
            path.push_back(o->second);
    }
    hit.nodePath = path;
}

template <class Intersector>
bool restoreOrigins(osgUtil::Intersector* intersector, const BakeOrigins& origins)
{
    Intersector* typed = dynamic_cast<Intersector*>(intersector);
    if (!typed)
        return false;
    // Rebuilt rather than edited in place: the set may order by the fields that change.
    typename Intersector::Intersections& hits = typed->getIntersections();
    std::vector<typename Intersector::Intersection> all(hits.begin(), hits.end());
    hits.clear();
    for (typename Intersector::Intersection& hit : all)
    {
        restoreOrigins(hit, origins);
        hits.insert(hit);
    }
    return true;
}

} // namespace

void PickingCopy::intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv)
{
    const std::size_t signature = subgraphSignature(node);
    osg::ref_ptr<osg::Node> baked;
    std::shared_ptr<const BakeOrigins> origins;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_mutex);
        if (!_baked || _signature != signature)
        {
            auto map = std::make_shared<BakeOrigins>();
            // Relative to the deformed box's centre, as for drawing: precise far from the origin.
            _baked = bakeChildren(node, DeformationNode::INHERIT_NORMAL_METHOD, map.get());
            _origins = map;
            _signature = signature;
        }
        baked = _baked;
        origins = _origins;
    }
    baked->accept(iv);
    osgUtil::Intersector* root = iv.getIntersector();
    if (!restoreOrigins<osgUtil::LineSegmentIntersector>(root, *origins))
        restoreOrigins<osgUtil::PolytopeIntersector>(root, *origins);
}

void PickingCopy::releaseGLObjects(osg::State* state) const
{
    if (_baked)
        _baked->releaseGLObjects(state);
}

} // namespace osgTrilinear
