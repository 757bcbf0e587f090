#include "cpu/CpuDeformation.h"

#include <osgTrilinear/Capabilities>

#include "cpu/SubgraphSignature.h"

#include <osg/GLExtensions>
#include <osg/MatrixTransform>
#include <osg/Notify>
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
    static OpenThreads::Mutex mutex;
    static std::vector<unsigned int> warned;
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(mutex);
    if (std::find(warned.begin(), warned.end(), contextID) == warned.end())
    {
        warned.push_back(contextID);
        OSG_WARN << "osgTrilinear: the GL context " << contextID << " (OpenGL "
                 << extensions->glVersion << ", GLSL " << extensions->glslLanguageVersion
                 << ") lacks what the GPU path needs (OpenGL 3.0, GLSL 1.30, "
                 << "3D textures); non-linear deformations are applied on the CPU" << std::endl;
    }
    return false;
}

namespace
{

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

OpenThreads::Mutex& pickingMutex()
{
    static OpenThreads::Mutex mutex;
    return mutex;
}

} // namespace

void PickingCopy::intersect(DeformationNode& node, osgUtil::IntersectionVisitor& iv)
{
    const std::size_t signature = subgraphSignature(node);
    osg::ref_ptr<osg::Node> baked;
    std::shared_ptr<const BakeOrigins> origins;
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(pickingMutex());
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
