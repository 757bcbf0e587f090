// SPDX-License-Identifier: MIT
#include <osgTrilinear/DeformationNode>

#include <osgTrilinear/Convert>
#include <osgTrilinear/math/Bounds>

#include "cull/NonLinearImplementation.h"
#include "cull/PathStateSets.h"
#include "nodes/DeformedBounds.h"
#include <glm/gtc/matrix_transform.hpp>

#include <OpenThreads/ScopedLock>
#include <osg/ComputeBoundsVisitor>

#include <cmath>
#include <limits>
#include <osg/Notify>
#include <osgUtil/CullVisitor>
#include <osgUtil/IntersectionVisitor>

namespace osgTrilinear
{

using namespace convert;

DeformationNode::DeformationNode() : _nonLinear(std::make_shared<NonLinearImplementation>())
{
    assignGrid(math::Grid());
}

DeformationNode::DeformationNode(const DeformationNode& node, const osg::CopyOp& copyop)
    : osg::Transform(node, copyop), _grid(node._grid), _evaluationMode(node._evaluationMode),
      _normalMethod(node._normalMethod), _compositionTolerance(node._compositionTolerance),
      _maxCompositionResolution(node._maxCompositionResolution), _revision(node._revision),
      _gridRevision(node._gridRevision), _nonLinear(std::make_shared<NonLinearImplementation>()),
      _strength(node._strength), _blended(node._blended)
{
}

DeformationNode::~DeformationNode() = default;

osg::BoundingBoxd DeformationNode::getDomain() const
{
    return toOsg(_grid.domain());
}

void DeformationNode::setEvaluationMode(EvaluationMode mode)
{
    if (mode != PRECISE && mode != HARDWARE)
    {
        OSG_WARN << "osgTrilinear::DeformationNode::setEvaluationMode: unknown mode " << int(mode)
                 << ", unchanged" << std::endl;
        return;
    }
    if (mode == _evaluationMode)
        return;
    _evaluationMode = mode;
    ++_revision;
    ++_gridRevision;
}

void DeformationNode::setNormalMethod(NormalMethod method)
{
    if (method < INHERIT_NORMAL_METHOD || method > NO_NORMAL_DEFORMATION)
    {
        OSG_WARN << "osgTrilinear::DeformationNode::setNormalMethod: unknown method " << int(method)
                 << ", unchanged" << std::endl;
        return;
    }
    if (method == _normalMethod)
        return;
    _normalMethod = method;
    ++_revision;
    bumpNormalMethodEpoch();
}

void DeformationNode::assignGrid(const math::Grid& grid)
{
    _grid = grid;
    gridChanged();
}

bool DeformationNode::setStrength(double strength)
{
    if (!(strength >= 0.0 && strength <= 1.0)) // NaN too
    {
        OSG_WARN << "osgTrilinear::" << className() << "::setStrength: " << strength
                 << " is not in [0, 1]; node unchanged" << std::endl;
        return false;
    }
    if (strength == _strength)
        return true;
    _strength = strength;
    gridChanged();
    return true;
}

void DeformationNode::blend()
{
    if (_strength == 1.0)
    {
        _blended = math::Grid();
        return;
    }
    _blended = _grid;
    // A convex combination of two points in range stays in range: never refused.
    _blended.blendWithIdentity(_strength);
}

void DeformationNode::gridChanged()
{
    blend();
    recordChange();
}

void DeformationNode::recordChange()
{
    _derivedValid.store(false, std::memory_order_release);
    ++_revision;
    ++_gridRevision;
    dirtyBound();
}

bool DeformationNode::editPoint(const char* method, int i, int j, int k, const osg::Vec3d& point)
{
    if (!report(method, _grid.setPoint(i, j, k, toMath(point))))
        return false;
    if (_strength == 1.0)
    {
        gridChanged();
        return true;
    }
    // O(1) at any strength: only this point of the strength's grid changes.
    const math::Vec3 x = _grid.latticePoint(i, j, k);
    _blended.setPoint(i, j, k, x + _strength * (_grid.point(i, j, k) - x));
    recordChange();
    return true;
}

bool DeformationNode::editPoints(const char* method, const std::vector<math::Vec3>& points)
{
    if (!report(method, _grid.setPoints(points)))
        return false;
    gridChanged();
    return true;
}

bool DeformationNode::editBorderRule(const char* method, math::BorderRule rule)
{
    if (!math::isValidBorderRule(rule))
    {
        OSG_WARN << "osgTrilinear::" << className() << "::" << method << ": unknown border rule "
                 << int(rule) << " (expected 0 to 2); node unchanged" << std::endl;
        return false;
    }
    if (rule == _grid.borderRule())
        return true;
    _grid.setBorderRule(rule);
    gridChanged();
    return true;
}

bool DeformationNode::editDomain(const char* method, const osg::BoundingBoxd& domain)
{
    // A default osg::BoundingBoxd (never expanded) holds min +FLT_MAX, max -FLT_MAX: name it.
    if (domain == osg::BoundingBoxd())
        return report(method, math::Status::error("the domain box is empty (a default "
                                                  "osg::BoundingBoxd, never expanded)"));
    // The identity follows the domain, so that the order of setResolution() (which resets to
    // the identity of the domain it finds) and setDomain() does not matter.
    const bool identity = _grid.isIdentity();
    if (!report(method, _grid.setDomain(toMath(domain))))
        return false;
    if (identity)
        _grid.resetToIdentity();
    gridChanged();
    return true;
}

void DeformationNode::setCompositionTolerance(double relativeTolerance)
{
    if (!(relativeTolerance > 0.0 && relativeTolerance < 1.0))
    {
        OSG_WARN << "osgTrilinear::" << className()
                 << "::setCompositionTolerance: " << relativeTolerance
                 << " is not in (0, 1); unchanged" << std::endl;
        return;
    }
    if (relativeTolerance == _compositionTolerance)
        return;
    _compositionTolerance = relativeTolerance;
    ++_revision;
}

void DeformationNode::setMaxCompositionResolution(int cellsPerAxis)
{
    if (cellsPerAxis < 1 || cellsPerAxis > math::Grid::MaxResolutionPerAxis)
    {
        OSG_WARN << "osgTrilinear::" << className()
                 << "::setMaxCompositionResolution: " << cellsPerAxis << " is not in 1.."
                 << math::Grid::MaxResolutionPerAxis << "; unchanged" << std::endl;
        return;
    }
    if (cellsPerAxis == _maxCompositionResolution)
        return;
    _maxCompositionResolution = cellsPerAxis;
    ++_revision;
}

namespace
{
// The fitted domain of what a ComputeBoundsVisitor collected; invalid when it saw no geometry.
osg::BoundingBoxd fittedDomain(osg::ComputeBoundsVisitor& bounds)
{
    const osg::BoundingBox& b = bounds.getBoundingBox();
    if (!b.valid())
        return osg::BoundingBoxd();
    return toOsg(math::fitDomain(math::Box(math::Vec3(b.xMin(), b.yMin(), b.zMin()),
                                           math::Vec3(b.xMax(), b.yMax(), b.zMax()))));
}
} // namespace

bool DeformationNode::fitDomainToChildren()
{
    osg::ComputeBoundsVisitor bounds;
    for (unsigned int i = 0; i < getNumChildren(); ++i)
        getChild(i)->accept(bounds);
    const osg::BoundingBoxd domain = fittedDomain(bounds);
    if (!domain.valid())
    {
        OSG_WARN << "osgTrilinear::" << className() << "::fitDomainToChildren: \"" << getName()
                 << "\" has no geometry below it; domain unchanged" << std::endl;
        return false;
    }
    return editDomain("fitDomainToChildren", domain);
}

osg::BoundingBoxd computeDomain(osg::Node& subgraph)
{
    osg::ComputeBoundsVisitor bounds;
    subgraph.accept(bounds);
    return fittedDomain(bounds);
}

bool DeformationNode::editResolution(const char* method, const math::IVec3& resolution)
{
    if (!report(method, _grid.setResolution(resolution)))
        return false;
    gridChanged();
    return true;
}

bool DeformationNode::editInterpolation(const char* method, math::Interpolation kind)
{
    if (kind != math::Interpolation::Trilinear && kind != math::Interpolation::CatmullRom &&
        kind != math::Interpolation::CubicBSpline)
    {
        OSG_WARN << "osgTrilinear::" << className() << "::" << method << ": unknown interpolation "
                 << int(kind) << "; node unchanged" << std::endl;
        return false;
    }
    if (kind == _grid.interpolation())
        return true;
    _grid.setInterpolation(kind);
    gridChanged();
    return true;
}

void DeformationNode::editIdentity()
{
    _grid.resetToIdentity();
    gridChanged();
}

void DeformationNode::deriveLinearity() const
{
    // Cull threads of several cameras may ask at once; edits happen in the update phase.
    OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_derivedMutex);
    if (_derivedValid.load(std::memory_order_acquire))
        return;
    math::Mat4 affine;
    const math::Grid& grid = getGrid();
    const math::Box& d = grid.domain();
    // One cuboid is one trilinear map under every interpolation only with the linear ghosts.
    if (grid.resolution() == math::IVec3(1) &&
        (!grid.isCubic() || grid.borderRule() == math::BorderRule::Linear))
    {
        // One cuboid: linear when its non-linear coefficients vanish relative to its largest edge.
        const math::Cuboid c = grid.cell(0, 0, 0);
        _linear = c.isLinear();
        // Unit coordinates of the domain, then the cuboid's affine part.
        const math::Mat4 toUnit =
            glm::scale(math::Mat4(1.0), 1.0 / d.size()) * glm::translate(math::Mat4(1.0), -d.min);
        affine = c.affineMatrix() * toUnit;
    }
    else
    {
        _linear = grid.isAffine(math::Cuboid::DefaultLinearTolerance, &affine);
        if (!_linear)
        {
            const math::Cuboid c = grid.cell(0, 0, 0);
            const math::Vec3 cellSize = d.size() / math::Vec3(grid.resolution());
            affine = c.affineMatrix() * glm::scale(math::Mat4(1.0), 1.0 / cellSize) *
                     glm::translate(math::Mat4(1.0), -d.min);
        }
    }
    _matrix = toOsg(affine);
    _derivedValid.store(true, std::memory_order_release);
}

bool DeformationNode::report(const char* method, const math::Status& status) const
{
    if (!status)
        OSG_WARN << "osgTrilinear::" << className() << "::" << method << ": " << status.message()
                 << "; node unchanged" << std::endl;
    return status.ok();
}

osg::BoundingBoxd DeformationNode::computeDeformedBound(const osg::BoundingBoxd& local) const
{
    if (!local.valid())
        return osg::BoundingBoxd();
    if (isLinear())
    {
        osg::BoundingBoxd b;
        for (unsigned int i = 0; i < 8; ++i)
            b.expandBy(local.corner(i) * _matrix);
        return b;
    }
    const math::Box b = math::imageBounds(getGrid(), toMath(local));
    return b.isEmpty() ? osg::BoundingBoxd() : toOsg(b);
}

osg::Vec3d DeformationNode::deform(const osg::Vec3d& local) const
{
    return toOsg(getGrid().evaluate(toMath(local)));
}

bool DeformationNode::computeLocalToWorldMatrix(osg::Matrix& matrix, osg::NodeVisitor*) const
{
    if (!isLinear())
        return true; // the deformation itself is applied by the vertex shader
    if (_referenceFrame == RELATIVE_RF)
        matrix.preMult(_matrix);
    else
        matrix = _matrix;
    return true;
}

bool DeformationNode::computeWorldToLocalMatrix(osg::Matrix& matrix, osg::NodeVisitor*) const
{
    if (!isLinear())
        return true;
    osg::Matrixd inverse;
    if (!inverse.invert(_matrix))
        return false;
    if (_referenceFrame == RELATIVE_RF)
        matrix.postMult(inverse);
    else
        matrix = inverse;
    return true;
}

namespace
{

// The children's bounding box in local space, where non-linear deformations below contribute
// their deformed boxes (their matrices are the identity).
class LocalBoundsVisitor : public osg::ComputeBoundsVisitor
{
public:
    // The box is float: it is gathered relative to origin (small values wherever the content
    // lies), the matrices are double.
    explicit LocalBoundsVisitor(const osg::Vec3d& origin)
    {
        osg::Matrix toOrigin = osg::Matrix::translate(-origin);
        pushMatrix(toOrigin);
    }

    void apply(osg::Transform& transform) override
    {
        DeformationNode* d = dynamic_cast<DeformationNode*>(&transform);
        if (!d || d->isLinear())
        {
            osg::ComputeBoundsVisitor::apply(transform);
            return;
        }
        d->getBound();
        const osg::BoundingBoxd& b = d->getDeformedBox();
        if (!b.valid())
            return;
        for (unsigned int i = 0; i < 8; ++i)
            _bb.expandBy(osg::Vec3(b.corner(i) * getMatrixStack().back()));
    }
};

} // namespace

osg::BoundingSphere DeformationNode::computeBound() const
{
    _deformedBox.init();
    if (isLinear())
    {
        const osg::BoundingSphere bs = osg::Transform::computeBound();
        if (bs.valid())
            _deformedBox.expandBy(bs);
        return bs;
    }
    const osg::Vec3d origin = toOsg(_grid.domain().center());
    LocalBoundsVisitor children(origin);
    for (const osg::ref_ptr<osg::Node>& child : _children)
    {
        // Computing the children's own bounds marks them valid, so that a later change below
        // (which dirties upwards only through valid bounds) reaches this node.
        child->getBound();
        child->accept(children);
    }
    const osg::BoundingBox& local = children.getBoundingBox();
    if (!local.valid())
        return osg::BoundingSphere();
    // Rounding the relative points to float may have moved them by an ulp: pad by that.
    osg::Vec3d pad;
    for (int a = 0; a < 3; ++a)
        pad[a] = 4.0 * std::numeric_limits<float>::epsilon() *
                 std::max(std::abs(double(local._min[a])), std::abs(double(local._max[a])));
    _deformedBox = computeDeformedBound(osg::BoundingBoxd(osg::Vec3d(local._min) + origin - pad,
                                                          osg::Vec3d(local._max) + origin + pad));
    if (!_deformedBox.valid())
        return osg::BoundingSphere();
    // The sphere is float: far from the origin its centre moves when rounded, so the radius grows
    // by that much and the sphere still holds the box (culling must not lose deformed content).
    const osg::Vec3 centre(_deformedBox.center());
    const double rounding = (osg::Vec3d(centre) - _deformedBox.center()).length();
    return osg::BoundingSphere(centre, float(_deformedBox.radius() + rounding) * (1.0f + 1e-6f));
}

void DeformationNode::accept(osg::NodeVisitor& nv)
{
    if (!nv.validNodeMask(*this))
        return;
    nv.pushOntoNodePath(this);
    osgUtil::CullVisitor* cv = nv.getVisitorType() == osg::NodeVisitor::CULL_VISITOR && !isLinear()
                                   ? nv.asCullVisitor()
                                   : nullptr;
    if (cv && _nonLinear->usesGpu(*cv))
    {
        // What CullVisitor::apply(osg::Transform&) does, less its model-view push: the
        // deformation pushes the one its subgraph needs (NonLinearImplementation::cull).
        if (!cv->isCulled(*this))
        {
            cv->pushCurrentMask();
            if (getStateSet())
                cv->pushStateSet(getStateSet());
            if (osg::Callback* callback = getCullCallback())
                callback->run(this, cv);
            else
                _nonLinear->cull(*this, *cv, true);
            if (getStateSet())
                cv->popStateSet();
            cv->popCurrentMask();
        }
    }
    else
        nv.apply(*this);
    nv.popFromNodePath();
}

void DeformationNode::traverse(osg::NodeVisitor& nv)
{
    if (nv.getVisitorType() == osg::NodeVisitor::CULL_VISITOR && !isLinear())
    {
        if (osgUtil::CullVisitor* cv = nv.asCullVisitor())
        {
            _nonLinear->cull(*this, *cv);
            return;
        }
    }
    if (nv.getVisitorType() == osg::NodeVisitor::INTERSECTION_VISITOR && !isLinear())
    {
        // Picking meets the deformed geometry (a CPU-deformed copy of the subgraph).
        if (osgUtil::IntersectionVisitor* iv = dynamic_cast<osgUtil::IntersectionVisitor*>(&nv))
        {
            _nonLinear->intersect(*this, *iv);
            return;
        }
    }
    if (!isLinear() && readsDrawableBounds(nv))
    {
        // Shadow cameras and fits of the view frame the deformed boxes, not the undeformed ones
        // under an identity matrix.
        visitDeformedBounds(*this, nv);
        return;
    }
    osg::Transform::traverse(nv);
}

void DeformationNode::dirtySubgraphState()
{
    _nonLinear->dirtySubgraphState();
}

void DeformationNode::resizeGLObjectBuffers(unsigned int maxSize)
{
    osg::Transform::resizeGLObjectBuffers(maxSize);
    _nonLinear->resizeGLObjectBuffers(maxSize);
}

void DeformationNode::releaseGLObjects(osg::State* state) const
{
    osg::Transform::releaseGLObjects(state);
    _nonLinear->releaseGLObjects(state);
}

} // namespace osgTrilinear
