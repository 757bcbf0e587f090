// SPDX-License-Identifier: MIT
#include "nodes/DeformedBounds.h"

#include <osgTrilinear/DeformationNode>

#include <osg/CollectOccludersVisitor>
#include <osg/ComputeBoundsVisitor>
#include <osg/CullStack>
#include <osg/Drawable>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <typeinfo>
#include <vector>

namespace osgTrilinear
{

namespace
{

// The boxes of the drawables below a deformation, each in the deformation's local space, met
// with the masks and traversal mode of the visitor the deformation answers.
class DrawableBoxes : public osg::ComputeBoundsVisitor
{
public:
    explicit DrawableBoxes(const osg::NodeVisitor& like)
        : osg::ComputeBoundsVisitor(like.getTraversalMode())
    {
        setTraversalMask(like.getTraversalMask());
        setNodeMaskOverride(like.getNodeMaskOverride());
    }

    void apply(osg::Drawable& drawable) override
    {
        const osg::BoundingBox& bb = drawable.getBoundingBox();
        if (!bb.valid())
            return;
        osg::BoundingBoxd box;
        for (unsigned int i = 0; i < 8; ++i)
            box.expandBy(_matrixStack.empty() ? osg::Vec3d(bb.corner(i))
                                              : osg::Vec3d(bb.corner(i)) * _matrixStack.back());
        boxes.push_back(box);
    }

    std::vector<osg::BoundingBoxd> boxes;
};

// A drawable that draws nothing and holds a box: what a bounds visitor reads of a deformed one.
class DeformedBox : public osg::Drawable
{
public:
    DeformedBox()
    {
        setUseDisplayList(false);
        setUseVertexBufferObjects(false);
    }
    DeformedBox(const DeformedBox& box, const osg::CopyOp& copyop) : osg::Drawable(box, copyop) {}
    META_Object(osgTrilinear, DeformedBox);

    // The float box holds the double one: each side moved outwards by its rounding.
    void hold(const osg::BoundingBoxd& box)
    {
        osg::BoundingBox b;
        for (int a = 0; a < 3; ++a)
        {
            const double pad = 4.0 * std::numeric_limits<float>::epsilon() *
                               std::max(std::abs(box._min[a]), std::abs(box._max[a]));
            b._min[a] = float(box._min[a] - pad);
            b._max[a] = float(box._max[a] + pad);
        }
        setInitialBound(b);
        getBoundingBox(); // computed now: cull threads only read it
    }

    osg::BoundingBox computeBoundingBox() const override { return osg::BoundingBox(); }

protected:
    ~DeformedBox() override = default;
};

} // namespace

osg::ref_ptr<osg::Drawable> DeformedBoundsLeaf::drawableFor(const osg::BoundingBoxd& box)
{
    if (!_drawable || box._min != _box._min || box._max != _box._max)
    {
        osg::ref_ptr<DeformedBox> held = new DeformedBox;
        held->hold(box);
        _drawable = held;
        _box = box;
    }
    return _drawable;
}

bool readsDrawableBounds(osg::NodeVisitor& nv)
{
    // Every visitor that walks the deformations asks, the nodekit's own state walks once per
    // node and frame: the last class found to be neither kind is known without a cast (two
    // failed casts cost about 300 instructions). What the casts find depends on the class alone.
    static std::atomic<const std::type_info*> neitherKind{nullptr};
    const std::type_info* cls = &typeid(nv);
    if (cls == neitherKind.load(std::memory_order_relaxed))
        return false;
    if (dynamic_cast<osg::ComputeBoundsVisitor*>(&nv))
        return true;
    if (!dynamic_cast<osg::CullStack*>(&nv))
    {
        neitherKind.store(cls, std::memory_order_relaxed);
        return false;
    }
    return nv.getVisitorType() != osg::NodeVisitor::CULL_VISITOR &&
           !dynamic_cast<osg::CollectOccludersVisitor*>(&nv);
}

void visitDeformedBounds(const DeformationNode& node, osg::NodeVisitor& nv)
{
    DrawableBoxes local(nv);
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        const_cast<osg::Node*>(node.getChild(i))->accept(local);
    if (local.boxes.empty())
        return;
    osg::ref_ptr<DeformedBox> proxy = new DeformedBox;
    for (const osg::BoundingBoxd& box : local.boxes)
    {
        const osg::BoundingBoxd deformed = node.computeDeformedBound(box);
        if (!deformed.valid())
            continue;
        proxy->hold(deformed);
        proxy->accept(nv);
    }
}

} // namespace osgTrilinear
