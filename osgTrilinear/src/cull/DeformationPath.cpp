// SPDX-License-Identifier: MIT
#include "cull/DeformationPath.h"

#include <cstring>

#include "cull/PathStateSets.h"

namespace osgTrilinear
{

DeformationPath::DeformationPath(const osg::NodePath& path, const void* cullView)
    : _path(path), _cullView(cullView)
{
    counters::countPaths(1);
    // (By name: the nodekit does not link osgShadow.)
    for (const osg::Node* n : path)
        if (std::strcmp(n->libraryName(), "osgShadow") == 0 &&
            std::strcmp(n->className(), "ShadowedScene") == 0)
            _belowShadowedScene = true;
}

DeformationPath::~DeformationPath()
{
    counters::countPaths(-1);
}

void DeformationPath::moveTo(const math::Vec3& origin)
{
    _domainOrigin = origin;
    _toLocalOrigin = new osg::RefMatrix(osg::Matrixd::translate(-origin.x, -origin.y, -origin.z));
}

std::shared_ptr<DeformationPath> DeformationPath::becomeOutermost(bool moved)
{
    if (!_parent && _composedOnce && !moved)
        return nullptr;
    _kind = NO_INNER;
    _nested = PushedPair<Nested>();
    _composedOnce = true;
    ++_innerVersion;
    return std::move(_parent);
}

std::shared_ptr<DeformationPath>
DeformationPath::setInnerInputs(const std::shared_ptr<DeformationPath>& parent,
                                unsigned int ownRevision, const osg::Matrixd& between)
{
    if (!_parent)
        _views.clear();
    std::shared_ptr<DeformationPath> previous = std::move(_parent);
    _parent = parent;
    _parentInnerVersion = parent->_innerVersion;
    _ownRevision = ownRevision;
    _between = between;
    _composedOnce = true;
    return previous;
}

void DeformationPath::setInnerStage(math::Grid&& inner, double error, bool capped)
{
    _inner = std::move(inner);
    _error = error;
    _capped = capped;
    _kind = _inner.resolution() == math::IVec3(1) ? INNER_CUBOID : INNER_GRID;
    ++_innerVersion; // bound into the StateSets as they are pushed
}

osg::Uniform& DeformationPath::innerCuboid(osg::Uniform* (*make)())
{
    if (!_cuboid)
        _cuboid = make();
    return *_cuboid;
}

GridTexture& DeformationPath::innerGridTexture()
{
    if (!_innerTexture)
        _innerTexture.reset(new GridTexture("osgTrilinear_inner_"));
    return *_innerTexture;
}

void DeformationPath::resolveNormalMethod()
{
    _normalMethodStamp = normalMethodEpoch();
    _normalMethod = int(osgTrilinear::resolveNormalMethod(_path));
}

template <typename F> void DeformationPath::forEachGLObjectHolder(F f) const
{
    if (_innerTexture && _innerTexture->valid())
        f(*_innerTexture->getTexture());
    _nested.forEach(
        [&f](const Nested& n)
        {
            if (n.stateSet)
                f(*n.stateSet);
        });
    for (const auto& v : _views)
        v.second.slots.forEach(
            [&f](const ViewSlot& s)
            {
                if (s.stateSet)
                    f(*s.stateSet);
            });
    if (_baked)
        f(*_baked);
}

void DeformationPath::resizeGLObjectBuffers(unsigned int maxSize)
{
    forEachGLObjectHolder([maxSize](osg::Object& o) { o.resizeGLObjectBuffers(maxSize); });
}

void DeformationPath::releaseGLObjects(osg::State* state) const
{
    forEachGLObjectHolder([state](const osg::Object& o) { o.releaseGLObjects(state); });
}

} // namespace osgTrilinear
