// SPDX-License-Identifier: MIT
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/lattice/UpdateLattice>

#include <osg/Notify>
#include <osgAnimation/Channel>

namespace osgTrilinear
{

UpdateLattice::UpdateLattice(const std::string& name)
{
    setName(name);
}

UpdateLattice::UpdateLattice(const UpdateLattice& cb, const osg::CopyOp& copyop)
    : osg::Object(cb, copyop), osg::Callback(cb, copyop),
      osgAnimation::AnimationUpdateCallback<osg::NodeCallback>(cb, copyop), _poses(cb._poses)
{
}

void UpdateLattice::addPose(const std::string& name, const std::vector<osg::Vec3d>& points)
{
    for (Pose& p : _poses)
        if (p.name == name)
        {
            p.points = points;
            return;
        }
    _poses.push_back(Pose{name, points});
}

void UpdateLattice::recordPose(const std::string& name, const DeformationNode& node)
{
    std::vector<osg::Vec3d> points;
    for (const math::Vec3& p : node.getControlGrid().points())
        points.emplace_back(p.x, p.y, p.z);
    addPose(name, points);
}

osgAnimation::FloatTarget* UpdateLattice::weightTarget(const std::string& pose)
{
    osg::ref_ptr<osgAnimation::FloatTarget>& t = _weights[pose];
    if (!t)
        t = new osgAnimation::FloatTarget(0.0f);
    return t.get();
}

void UpdateLattice::setWeight(const std::string& pose, float weight)
{
    weightTarget(pose)->setValue(weight);
}

float UpdateLattice::getWeight(const std::string& pose) const
{
    const auto it = _weights.find(pose);
    return it == _weights.end() ? 0.0f : it->second->getValue();
}

bool UpdateLattice::link(osgAnimation::Channel* channel)
{
    for (const Pose& p : _poses)
        if (p.name == channel->getName())
            return channel->setTarget(weightTarget(p.name));
    OSG_WARN << "osgTrilinear::UpdateLattice '" << getName() << "': no pose named '"
             << channel->getName() << "' for the channel" << std::endl;
    return false;
}

bool UpdateLattice::blend(const DeformationNode& node, std::vector<osg::Vec3d>& points) const
{
    const math::Grid& grid = node.getControlGrid();
    const math::IVec3 r = grid.resolution();
    points.clear();
    for (int k = 0; k <= r.z; ++k)
        for (int j = 0; j <= r.y; ++j)
            for (int i = 0; i <= r.x; ++i)
            {
                const math::Vec3 p = grid.latticePoint(i, j, k);
                points.emplace_back(p.x, p.y, p.z);
            }
    const Pose* single = nullptr;
    unsigned int nonZero = 0;
    for (const Pose& pose : _poses)
    {
        if (pose.points.size() != points.size())
            return false;
        const float w = getWeight(pose.name);
        if (w != 0.0f && ++nonZero == 1 && w == 1.0f)
            single = &pose;
    }
    if (nonZero == 1 && single)
    {
        points = single->points; // bit for bit
        return true;
    }
    const std::vector<osg::Vec3d> rest = points;
    for (const Pose& pose : _poses)
    {
        const double w = getWeight(pose.name);
        if (w != 0.0)
            for (std::size_t n = 0; n < points.size(); ++n)
                points[n] += (pose.points[n] - rest[n]) * w;
    }
    return true;
}

void UpdateLattice::operator()(osg::Node* node, osg::NodeVisitor* nv)
{
    DeformationNode* d = dynamic_cast<DeformationNode*>(node);
    if (d && !_weights.empty())
    {
        std::vector<float> weights;
        for (const Pose& pose : _poses)
            weights.push_back(getWeight(pose.name));
        std::vector<osg::Vec3d> points;
        if (weights != _applied && blend(*d, points))
        {
            if (DeformationGrid* g = dynamic_cast<DeformationGrid*>(d))
                g->setControlPoints(points);
            else if (TrilinearTransform* t = dynamic_cast<TrilinearTransform*>(d))
                t->setCorners(points.data());
            _applied = weights;
        }
    }
    traverse(node, nv);
}

PlayingAnimationManager::PlayingAnimationManager(const PlayingAnimationManager& m,
                                                 const osg::CopyOp& copyop)
    : osg::Object(m, copyop), osg::Callback(m, copyop), osgAnimation::BasicAnimationManager(m,
                                                                                            copyop)
{
}

void PlayingAnimationManager::operator()(osg::Node* node, osg::NodeVisitor* nv)
{
    // The first update links and sets the start time; the animations play from there.
    osgAnimation::BasicAnimationManager::operator()(node, nv);
    if (!_started && nv && nv->getFrameStamp())
    {
        _started = true;
        for (const osg::ref_ptr<osgAnimation::Animation>& a : getAnimationList())
            playAnimation(a.get());
    }
}

} // namespace osgTrilinear
