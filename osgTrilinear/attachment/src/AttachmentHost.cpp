// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/attachment/AttachmentHost>

#include <osg/Notify>
#include <osgAnimation/Bone>
#include <osgAnimation/BoneMapVisitor>
#include <osgAnimation/MorphGeometry>
#include <osgAnimation/RigGeometry>
#include <osgAnimation/RigTransformHardware>
#include <osgAnimation/Skeleton>

#include <cmath>
#include <map>

namespace osgTrilinear
{

namespace
{

AttachmentHost::Kind kindOf(const osg::Geometry* g)
{
    if (!g)
        return AttachmentHost::NONE;
    if (const auto* rig = dynamic_cast<const osgAnimation::RigGeometry*>(g))
        return dynamic_cast<const osgAnimation::RigTransformHardware*>(
                   rig->getRigTransformImplementation())
                   ? AttachmentHost::RIG_HARDWARE
                   : AttachmentHost::RIG_SOFTWARE;
    if (dynamic_cast<const osgAnimation::MorphGeometry*>(g))
        return AttachmentHost::MORPH_GEOMETRY;
    return AttachmentHost::GEOMETRY;
}

const osg::Vec3Array* vec3Array(const osg::Array* a)
{
    return dynamic_cast<const osg::Vec3Array*>(a);
}

osgAnimation::Skeleton* findSkeleton(osgAnimation::RigGeometry& rig)
{
    if (rig.getSkeleton())
        return rig.getSkeleton();
    if (rig.getNumParents() == 0)
        return nullptr;
    osgAnimation::RigGeometry::FindNearestParentSkeleton finder;
    rig.getParent(0)->accept(finder);
    return finder._root.get();
}

// The morph of one vertex as osgAnimation's MorphTransformSoftware computes it.
osg::Vec3d morphVertex(const osgAnimation::MorphGeometry& m, const osg::Vec3Array& source,
                       unsigned int v)
{
    const osgAnimation::MorphGeometry::MorphTargetList& targets = m.getMorphTargetList();
    osg::Vec3d p(source[v]);
    if (m.getMethod() == osgAnimation::MorphGeometry::NORMALIZED)
    {
        double sum = 0.0;
        for (const auto& t : targets)
            sum += t.getWeight();
        p *= 1.0 - sum;
    }
    for (const auto& t : targets)
    {
        const osg::Vec3Array* tv =
            t.getGeometry() ? vec3Array(t.getGeometry()->getVertexArray()) : nullptr;
        if (t.getWeight() != 0.0f && tv && v < tv->size())
            p += osg::Vec3d((*tv)[v]) * double(t.getWeight());
    }
    return p;
}

const osg::Vec3Array* morphSource(const osgAnimation::MorphGeometry& m)
{
    if (m.getVertexSource())
        return m.getVertexSource();
    return vec3Array(m.getVertexArray());
}

} // namespace

const char* AttachmentHost::kindName(Kind kind)
{
    switch (kind)
    {
    case NONE:
        return "none";
    case GEOMETRY:
        return "osg::Geometry";
    case MORPH_GEOMETRY:
        return "osgAnimation::MorphGeometry";
    case RIG_SOFTWARE:
        return "osgAnimation::RigGeometry (software skinning)";
    case RIG_HARDWARE:
        return "osgAnimation::RigGeometry (hardware skinning)";
    }
    return "unknown";
}

AttachmentHost::AttachmentHost(osg::Geometry* geometry) : _geometry(geometry)
{
    _kind = kindOf(geometry);
}

const osg::Vec3Array* AttachmentHost::restVertices() const
{
    if (!_geometry)
        return nullptr;
    switch (_kind)
    {
    case MORPH_GEOMETRY:
        return morphSource(static_cast<const osgAnimation::MorphGeometry&>(*_geometry));
    case RIG_SOFTWARE:
    case RIG_HARDWARE:
    {
        const auto& rig = static_cast<const osgAnimation::RigGeometry&>(*_geometry);
        if (rig.getSourceGeometry())
            return vec3Array(rig.getSourceGeometry()->getVertexArray());
        return vec3Array(rig.getVertexArray());
    }
    default:
        return vec3Array(_geometry->getVertexArray());
    }
}

unsigned int AttachmentHost::getNumVertices() const
{
    const osg::Vec3Array* v = restVertices();
    return v ? static_cast<unsigned int>(v->size()) : 0u;
}

void AttachmentHost::setVertices(const std::vector<unsigned int>& indices)
{
    _indices = indices;
    _recorded = false;
    _rigPrepared = false;
}

// The bones of the rig and the normalised influences of the chosen vertices (weights at or
// below 1e-4 are dropped, as RigTransformSoftware does).
bool AttachmentHost::prepareRig() const
{
    if (_rigPrepared)
        return true;
    auto& rig = static_cast<osgAnimation::RigGeometry&>(*_geometry);
    osgAnimation::Skeleton* skeleton = findSkeleton(rig);
    const osgAnimation::VertexInfluenceMap* map = rig.getInfluenceMap();
    if (!skeleton || !map)
        return false;
    osgAnimation::BoneMapVisitor visitor;
    skeleton->accept(visitor);
    const osgAnimation::BoneMap& boneMap = visitor.getBoneMap();

    std::map<unsigned int, std::vector<std::size_t>> slots; // vertex -> entries of _indices
    for (std::size_t n = 0; n < _indices.size(); ++n)
        slots[_indices[n]].push_back(n);
    _bones.clear();
    _influences.assign(_indices.size(), {});
    for (const auto& entry : *map)
    {
        auto bone = boneMap.find(entry.first);
        if (bone == boneMap.end())
            continue;
        int slot = -1;
        for (const osgAnimation::VertexIndexWeight& iw : entry.second)
        {
            auto s = slots.find(iw.first);
            if (s == slots.end() || !(std::fabs(iw.second) > 1e-4f))
                continue;
            if (slot < 0)
            {
                slot = static_cast<int>(_bones.size());
                _bones.push_back(bone->second.get());
            }
            for (std::size_t n : s->second)
                _influences[n].push_back({static_cast<unsigned int>(slot), double(iw.second)});
        }
    }
    for (std::vector<Influence>& list : _influences)
    {
        double sum = 0.0;
        for (const Influence& i : list)
            sum += i.weight;
        if (std::fabs(sum) > 1e-4)
            for (Influence& i : list)
                i.weight /= sum;
    }
    _rigPrepared = true;
    _recorded = false;
    return true;
}

// dst = src * (S * sum_b w_b (invBind_b * M_b) * S^-1), S the skeleton-to-geometry matrix, as in
// both RigTransformSoftware and RigTransformHardware's shader.
bool AttachmentHost::skin(const std::vector<unsigned int>& indices,
                          std::vector<osg::Vec3d>& out) const
{
    const auto& rig = static_cast<const osgAnimation::RigGeometry&>(*_geometry);
    const osg::Vec3Array* rest = restVertices();
    if (!rest)
        return false;
    std::vector<osg::Matrixd> boneMatrices(_bones.size());
    for (std::size_t b = 0; b < _bones.size(); ++b)
    {
        osg::ref_ptr<osgAnimation::Bone> bone;
        if (!_bones[b].lock(bone))
            return false;
        boneMatrices[b] =
            bone->getInvBindMatrixInSkeletonSpace() * bone->getMatrixInSkeletonSpace();
    }
    // osgAnimation's naming: "transform" and its inverse, applied around the bone sum.
    const osg::Matrixd& transform = rig.getMatrixFromSkeletonToGeometry();
    const osg::Matrixd& invTransform = rig.getInvMatrixFromSkeletonToGeometry();
    out.resize(indices.size());
    for (std::size_t n = 0; n < indices.size(); ++n)
    {
        if (indices[n] >= rest->size())
            return false;
        const osg::Vec3d src((*rest)[indices[n]]);
        const std::vector<Influence>& list = _influences[n];
        if (list.empty())
        {
            out[n] = src; // no bone: RigTransformSoftware leaves the vertex as it is
            continue;
        }
        osg::Matrixd sum;
        double* s = sum.ptr();
        for (int e = 0; e < 16; ++e)
            s[e] = 0.0;
        for (const Influence& i : list)
        {
            const double* m = boneMatrices[i.bone].ptr();
            for (int e = 0; e < 16; ++e)
                s[e] += m[e] * i.weight;
        }
        s[15] = 1.0;
        out[n] = src * (transform * sum * invTransform);
    }
    return true;
}

void AttachmentHost::recordState(std::vector<osg::Matrixd>* matrices) const
{
    _recorded = true;
    _array = _geometry ? _geometry->getVertexArray() : nullptr;
    _arrayModified = _array ? _array->getModifiedCount() : 0u;
    _weights.clear();
    _targetModified.clear();
    if (_kind == MORPH_GEOMETRY)
    {
        const auto& m = static_cast<const osgAnimation::MorphGeometry&>(*_geometry);
        const osg::Vec3Array* src = morphSource(m);
        _targetModified.push_back(src ? src->getModifiedCount() : 0u);
        for (const auto& t : m.getMorphTargetList())
        {
            _weights.push_back(t.getWeight());
            const osg::Array* a = t.getGeometry() ? t.getGeometry()->getVertexArray() : nullptr;
            _targetModified.push_back(a ? a->getModifiedCount() : 0u);
        }
    }
    if (_kind == RIG_SOFTWARE || _kind == RIG_HARDWARE)
    {
        if (matrices)
            _boneMatrices.swap(*matrices);
        else
        {
            _boneMatrices.clear();
            const auto& rig = static_cast<const osgAnimation::RigGeometry&>(*_geometry);
            _boneMatrices.push_back(rig.getMatrixFromSkeletonToGeometry());
            for (const auto& b : _bones)
            {
                osg::ref_ptr<osgAnimation::Bone> bone;
                _boneMatrices.push_back(b.lock(bone) ? bone->getMatrixInSkeletonSpace()
                                                     : osg::Matrixd());
            }
        }
    }
}

bool AttachmentHost::stateDiffers() const
{
    switch (_kind)
    {
    case NONE:
        return false;
    case GEOMETRY:
    {
        const osg::Array* a = _geometry->getVertexArray();
        return a != _array || (a && a->getModifiedCount() != _arrayModified);
    }
    case MORPH_GEOMETRY:
    {
        const auto& m = static_cast<const osgAnimation::MorphGeometry&>(*_geometry);
        const auto& targets = m.getMorphTargetList();
        if (targets.size() != _weights.size())
            return true;
        const osg::Vec3Array* src = morphSource(m);
        if ((src ? src->getModifiedCount() : 0u) != _targetModified[0])
            return true;
        for (std::size_t t = 0; t < targets.size(); ++t)
        {
            const osg::Array* a =
                targets[t].getGeometry() ? targets[t].getGeometry()->getVertexArray() : nullptr;
            if (targets[t].getWeight() != _weights[t] ||
                (a ? a->getModifiedCount() : 0u) != _targetModified[t + 1])
                return true;
        }
        return false;
    }
    case RIG_SOFTWARE:
    case RIG_HARDWARE:
    {
        // The rig's own arrays are rewritten every frame by osgAnimation: compare the bones.
        if (!_rigPrepared || _boneMatrices.size() != _bones.size() + 1)
            return true;
        const auto& rig = static_cast<const osgAnimation::RigGeometry&>(*_geometry);
        if (rig.getMatrixFromSkeletonToGeometry() != _boneMatrices[0])
            return true;
        for (std::size_t b = 0; b < _bones.size(); ++b)
        {
            osg::ref_ptr<osgAnimation::Bone> bone;
            if (!_bones[b].lock(bone) || bone->getMatrixInSkeletonSpace() != _boneMatrices[b + 1])
                return true;
        }
        return false;
    }
    }
    return true;
}

bool AttachmentHost::changed() const
{
    if (kindOf(_geometry.get()) != _kind)
        return true;
    return !_recorded || stateDiffers();
}

bool AttachmentHost::positions(std::vector<osg::Vec3d>& out)
{
    const Kind kind = kindOf(_geometry.get());
    if (kind != _kind)
    {
        _kind = kind;
        _recorded = false;
        _rigPrepared = false;
    }
    std::vector<osg::Vec3d> result(_indices.size());
    switch (_kind)
    {
    case NONE:
        return false;
    case GEOMETRY:
    {
        const osg::Vec3Array* v = vec3Array(_geometry->getVertexArray());
        if (!v)
            return false;
        for (std::size_t n = 0; n < _indices.size(); ++n)
        {
            if (_indices[n] >= v->size())
                return false;
            result[n] = osg::Vec3d((*v)[_indices[n]]);
        }
        break;
    }
    case MORPH_GEOMETRY:
    {
        const auto& m = static_cast<const osgAnimation::MorphGeometry&>(*_geometry);
        const osg::Vec3Array* src = morphSource(m);
        if (!src)
            return false;
        for (std::size_t n = 0; n < _indices.size(); ++n)
        {
            if (_indices[n] >= src->size())
                return false;
            result[n] = morphVertex(m, *src, _indices[n]);
        }
        break;
    }
    case RIG_SOFTWARE:
    case RIG_HARDWARE:
        if (!prepareRig() || !skin(_indices, result))
            return false;
        break;
    }
    out.swap(result);
    recordState();
    return true;
}

bool AttachmentHost::allPositions(std::vector<osg::Vec3d>& out) const
{
    const osg::Vec3Array* rest = restVertices();
    if (!rest)
        return false;
    std::vector<unsigned int> all(rest->size());
    for (std::size_t n = 0; n < all.size(); ++n)
        all[n] = static_cast<unsigned int>(n);
    // A scratch host over every vertex, so that this one's chosen vertices and state stay.
    osg::ref_ptr<AttachmentHost> scratch = new AttachmentHost(_geometry.get());
    scratch->setVertices(all);
    if (scratch->positions(out))
        return true;
    // A rig before its skeleton is found: the rest pose.
    if (_kind != RIG_SOFTWARE && _kind != RIG_HARDWARE)
        return false;
    out.resize(rest->size());
    for (std::size_t n = 0; n < rest->size(); ++n)
        out[n] = osg::Vec3d((*rest)[n]);
    return true;
}

bool AttachmentHost::placementPositions(std::vector<osg::Vec3d>& out) const
{
    if (_kind != RIG_SOFTWARE && _kind != RIG_HARDWARE)
        return allPositions(out);
    const osg::Vec3Array* rest = restVertices();
    if (!rest)
        return false;
    out.assign(rest->begin(), rest->end());
    return true;
}

} // namespace osgTrilinear
