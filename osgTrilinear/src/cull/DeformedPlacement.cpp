// SPDX-License-Identifier: MIT
#include "cull/DeformedPlacement.h"

#include <osg/AutoTransform>
#include <osg/Billboard>
#include <osg/LOD>
#include <osg/MatrixTransform>
#include <osg/PagedLOD>
#include <osg/PositionAttitudeTransform>
#include <osg/Switch>
#include <osgUtil/CullVisitor>

#include <algorithm>
#include <typeinfo>

namespace osgTrilinear
{

namespace
{

enum Kind
{
    OTHER,
    GROUP,
    SWITCH,
    TRANSFORM,
    AUTO_TRANSFORM,
    LOD,
    PAGED_LOD,
    BILLBOARD
};

// By exact class: a subclass may traverse its own way, so it is left to the cull visitor.
Kind kindOf(const osg::Node& node)
{
    const std::type_info& t = typeid(node);
    if (t == typeid(osg::Group))
        return GROUP;
    if (t == typeid(osg::Switch))
        return SWITCH;
    if (t == typeid(osg::MatrixTransform) || t == typeid(osg::PositionAttitudeTransform))
        return TRANSFORM;
    if (t == typeid(osg::AutoTransform))
        return AUTO_TRANSFORM;
    if (t == typeid(osg::LOD))
        return LOD;
    if (t == typeid(osg::PagedLOD))
        return PAGED_LOD;
    if (t == typeid(osg::Billboard))
        return BILLBOARD;
    return OTHER;
}

class PlacedCull
{
public:
    PlacedCull(osgUtil::CullVisitor& cv, const DeformedSpace& space) : _cv(cv), _space(space) {}

    void children(osg::Group& group)
    {
        for (unsigned int i = 0; i < group.getNumChildren(); ++i)
            node(*group.getChild(i));
    }

    void node(osg::Node& node)
    {
        if (!_cv.validNodeMask(node))
            return;
        const Kind kind = kindOf(node);
        const osg::Transform* transform = node.asTransform();
        if (kind == OTHER || node.getCullCallback() ||
            (transform && transform->getReferenceFrame() != osg::Transform::RELATIVE_RF))
        {
            node.accept(_cv);
            return;
        }
        _cv.pushOntoNodePath(&node);
        if (!_cv.isCulled(node))
        {
            _cv.pushCurrentMask();
            osg::StateSet* stateSet = node.getStateSet();
            if (stateSet)
                _cv.pushStateSet(stateSet);
            cull(node, kind);
            if (stateSet)
                _cv.popStateSet();
            _cv.popCurrentMask();
        }
        _cv.popFromNodePath();
    }

private:
    bool allChildren() const
    {
        return _cv.getTraversalMode() == osg::NodeVisitor::TRAVERSE_ALL_CHILDREN;
    }

    void cull(osg::Node& node, Kind kind)
    {
        switch (kind)
        {
        case SWITCH:
        {
            osg::Switch& s = static_cast<osg::Switch&>(node);
            for (unsigned int i = 0; i < s.getNumChildren(); ++i)
                if (allChildren() || s.getValue(i))
                    this->node(*s.getChild(i));
            break;
        }
        case TRANSFORM:
        {
            osg::Transform& t = static_cast<osg::Transform&>(node);
            osg::ref_ptr<osg::RefMatrix> m = new osg::RefMatrix(*_cv.getModelViewMatrix());
            t.computeLocalToWorldMatrix(*m, &_cv);
            withMatrix(t, m.get());
            break;
        }
        case AUTO_TRANSFORM:
            autoTransform(static_cast<osg::AutoTransform&>(node));
            break;
        case LOD:
            lod(static_cast<osg::LOD&>(node));
            break;
        case PAGED_LOD:
            pagedLod(static_cast<osg::PagedLOD&>(node));
            break;
        case BILLBOARD:
            billboard(static_cast<osg::Billboard&>(node));
            break;
        default:
            children(*node.asGroup());
        }
    }

    void withMatrix(osg::Group& group, osg::RefMatrix* matrix)
    {
        _cv.pushModelViewMatrix(matrix, osg::Transform::RELATIVE_RF);
        children(group);
        _cv.popModelViewMatrix();
    }

    // Runs f with the affine map a as the cull visitor's model-view matrix.
    template <class F> void asModelView(const osg::Matrixd& a, F f)
    {
        osg::ref_ptr<osg::RefMatrix> m = new osg::RefMatrix(a);
        _cv.pushModelViewMatrix(m.get(), osg::Transform::ABSOLUTE_RF);
        f();
        _cv.popModelViewMatrix();
    }

    void autoTransform(osg::AutoTransform& at)
    {
        const osg::Matrixd& m = *_cv.getModelViewMatrix();
        osg::Matrixd local; // the AutoTransform's own matrix (relative: pre-multiplied)
        asModelView(_space.affineAt(at.getPosition(), m),
                    [&]() { at.computeLocalToWorldMatrix(local, &_cv); });
        osg::ref_ptr<osg::RefMatrix> matrix = new osg::RefMatrix(local * m);
        withMatrix(at, matrix.get());
    }

    // The range OSG's LOD::traverse computes, at the deformed centre.
    float requiredRange(const osg::LOD& lod)
    {
        const osg::Matrixd& m = *_cv.getModelViewMatrix();
        const osg::Matrixd undeformed = _space.undeformed(m);
        osg::Matrixd toLocal;
        toLocal.invert(undeformed);
        // The deformed centre in the LOD's frame (by its linear transforms).
        const osg::Vec3d centre = _space.toEye(lod.getCenter(), m) * toLocal;
        if (lod.getRangeMode() == osg::LOD::DISTANCE_FROM_EYE_POINT)
            return float((centre - _space.referenceViewPoint * toLocal).length() *
                         _cv.getLODScale());
        if (_cv.getLODScale() > 0.0f)
        {
            float pixels = 0.0f;
            asModelView(
                undeformed, [&]()
                { pixels = _cv.clampedPixelSize(osg::Vec3(centre), lod.getBound().radius()); });
            return pixels / _cv.getLODScale();
        }
        float range = 0.0f; // as OSG: the highest resolution
        for (const osg::LOD::MinMaxPair& r : lod.getRangeList())
            range = std::max(range, r.first);
        return range;
    }

    void lod(osg::LOD& lod)
    {
        const unsigned int n =
            std::min(lod.getNumChildren(), static_cast<unsigned int>(lod.getNumRanges()));
        if (allChildren())
        {
            children(lod);
            return;
        }
        const float range = requiredRange(lod);
        for (unsigned int i = 0; i < n; ++i)
            if (lod.getMinRange(i) <= range && range < lod.getMaxRange(i))
                node(*lod.getChild(i));
    }

    void pagedLod(osg::PagedLOD& lod);
    void billboard(osg::Billboard& billboard);

    osgUtil::CullVisitor& _cv;
    const DeformedSpace& _space;
};

// PagedLOD::traverse (TRAVERSE_ACTIVE_CHILDREN) with the deformed range: time stamps of the
// children drawn, the last loaded child while the next is missing, and its database request.
void PlacedCull::pagedLod(osg::PagedLOD& lod)
{
    if (allChildren())
    {
        children(lod);
        return;
    }
    const osg::FrameStamp* fs = _cv.getFrameStamp();
    const double time = fs ? fs->getReferenceTime() : 0.0;
    const unsigned int frame = fs ? fs->getFrameNumber() : 0;
    if (fs)
        lod.setFrameNumberOfLastTraversal(frame);
    const float range = requiredRange(lod);
    int last = -1;
    bool needToLoad = false;
    for (unsigned int i = 0; i < lod.getNumRanges(); ++i)
    {
        if (!(lod.getMinRange(i) <= range && range < lod.getMaxRange(i)))
            continue;
        if (i < lod.getNumChildren())
        {
            lod.setTimeStamp(i, time);
            lod.setFrameNumber(i, frame);
            node(*lod.getChild(i));
            last = int(i);
        }
        else
            needToLoad = true;
    }
    if (!needToLoad)
        return;
    const unsigned int n = lod.getNumChildren();
    if (n > 0 && int(n) - 1 != last)
    {
        lod.setTimeStamp(n - 1, time);
        lod.setFrameNumber(n - 1, frame);
        node(*lod.getChild(n - 1));
    }
    if (lod.getDisableExternalChildrenPaging() || !_cv.getDatabaseRequestHandler() ||
        n >= lod.getNumFileNames() || n >= lod.getNumRanges())
        return;
    float priority = (lod.getMaxRange(n) - range) / (lod.getMaxRange(n) - lod.getMinRange(n));
    if (lod.getRangeMode() == osg::LOD::PIXEL_SIZE_ON_SCREEN)
        priority = -priority;
    priority = lod.getPriorityOffset(n) + priority * lod.getPriorityScale(n);
    _cv.getDatabaseRequestHandler()->requestNodeFile(
        lod.getDatabasePath() + lod.getFileName(n), _cv.getNodePath(), priority, fs,
        lod.getDatabaseRequest(n), lod.getDatabaseOptions());
}

// CullVisitor::apply(Billboard&), each drawable's matrix computed with the deformation's local
// affine map at its position as the model-view matrix.
void PlacedCull::billboard(osg::Billboard& billboard)
{
    const osg::Matrixd& m = *_cv.getModelViewMatrix();
    for (unsigned int i = 0; i < billboard.getNumDrawables(); ++i)
    {
        const osg::Vec3& pos = billboard.getPosition(i);
        osg::Drawable* drawable = billboard.getDrawable(i);
        if (osg::Callback* cb = drawable->getCullCallback())
        {
            osg::DrawableCullCallback* dcb = cb->asDrawableCullCallback();
            if (dcb && dcb->cull(&_cv, drawable, &_cv.getRenderInfo()))
                continue;
        }
        const osg::Matrixd affine = _space.affineAt(pos, m);
        osg::Matrixd placed = affine;
        asModelView(affine, [&]() { billboard.computeMatrix(placed, _cv.getEyeLocal(), pos); });
        osg::ref_ptr<osg::RefMatrix> matrix =
            new osg::RefMatrix(placed * osg::Matrixd::inverse(affine) * m);
        const float depth = float(-_space.toEye(pos, m).z());
        osg::StateSet* stateSet = drawable->getStateSet();
        if (stateSet)
            _cv.pushStateSet(stateSet);
        _cv.addDrawableAndDepth(drawable, matrix.get(), depth);
        if (stateSet)
            _cv.popStateSet();
    }
}

} // namespace

void cullChildrenPlaced(osg::Group& node, osgUtil::CullVisitor& cv, const DeformedSpace& space)
{
    PlacedCull(cv, space).children(node);
}

} // namespace osgTrilinear
