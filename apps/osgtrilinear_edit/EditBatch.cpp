// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include "EditBatch.h"

#include <osgTrilinear/lattice/LatticeCage>
#include <osgTrilinear/lattice/UpdateLattice>

#include <osgAnimation/Animation>
#include <osgAnimation/Channel>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace edit
{

namespace
{

std::vector<std::string> splitCommas(const std::string& s)
{
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(s);
    while (std::getline(in, part, ','))
        parts.push_back(part);
    if (!s.empty() && s.back() == ',')
        parts.emplace_back();
    return parts;
}

bool toDouble(const std::string& s, double& value)
{
    char* end = nullptr;
    value = std::strtod(s.c_str(), &end);
    return !s.empty() && end && *end == '\0' && std::isfinite(value);
}

bool toIndex(const std::string& s, int& value)
{
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || !end || *end != '\0' || v < 0 || v > 1000000)
        return false;
    value = int(v);
    return true;
}

} // namespace

osgTrilinear::UpdateLattice* poseCallback(osgTrilinear::DeformationNode& node, std::string& error)
{
    if (auto* cb = dynamic_cast<osgTrilinear::UpdateLattice*>(node.getUpdateCallback()))
        return cb;
    if (node.getUpdateCallback())
    {
        error = "the lattice has another update callback than osgTrilinear::UpdateLattice";
        return nullptr;
    }
    osgTrilinear::UpdateLattice* cb =
        new osgTrilinear::UpdateLattice(node.getName().empty() ? "lattice" : node.getName());
    node.setUpdateCallback(cb);
    return cb;
}

bool parseEdit(const std::string& kind, const std::string& arguments, Edit& edit,
               std::string& error)
{
    const std::vector<std::string> a = splitCommas(arguments);
    if (kind == "pose")
    {
        edit.kind = Edit::POSE;
        if (a.size() != 2 || a[0].empty() || !toDouble(a[1], edit.time))
        {
            error = "pose '" + arguments + "': expected name,time (seconds)";
            return false;
        }
        edit.name = a[0];
        return true;
    }
    if (kind != "move" && kind != "set")
    {
        error = "unknown edit '" + kind + "' (move, set or pose)";
        return false;
    }
    edit.kind = kind == "move" ? Edit::MOVE : Edit::SET;
    const char* what = kind == "move" ? "i,j,k,dx,dy,dz" : "i,j,k,x,y,z";
    if (a.size() != 6 || !toIndex(a[0], edit.i) || !toIndex(a[1], edit.j) ||
        !toIndex(a[2], edit.k) || !toDouble(a[3], edit.x) || !toDouble(a[4], edit.y) ||
        !toDouble(a[5], edit.z))
    {
        error =
            kind + " '" + arguments + "': expected " + what + " (indices from 0, finite numbers)";
        return false;
    }
    return true;
}

bool readEdits(const std::string& file, std::vector<Edit>& edits, std::string& error)
{
    std::ifstream in(file);
    if (!in)
    {
        error = "could not read the edits file '" + file + "'";
        return false;
    }
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
    {
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::string kind, arguments, extra;
        if (!(words >> kind))
            continue;
        words >> arguments;
        Edit edit;
        if ((words >> extra) || !parseEdit(kind, arguments, edit, error))
        {
            if (!extra.empty())
                error = "unexpected '" + extra + "' (no spaces inside the arguments)";
            error = file + ":" + std::to_string(n) + ": " + error;
            return false;
        }
        edits.push_back(edit);
    }
    return true;
}

bool takeEdits(int& argc, char** argv, std::vector<Edit>& edits, std::string& error)
{
    int kept = 1;
    for (int a = 1; a < argc; ++a)
    {
        const std::string option = argv[a];
        const bool isEdit = option == "--move" || option == "--set" || option == "--pose";
        if (!isEdit && option != "--edits")
        {
            argv[kept++] = argv[a];
            continue;
        }
        if (a + 1 >= argc)
        {
            error = option + " needs an argument";
            return false;
        }
        const std::string value = argv[++a];
        if (option == "--edits")
        {
            if (!readEdits(value, edits, error))
                return false;
            continue;
        }
        Edit edit;
        if (!parseEdit(option.substr(2), value, edit, error))
            return false;
        edits.push_back(edit);
    }
    argc = kept;
    argv[argc] = nullptr;
    return true;
}

namespace
{

// The weight channel of one pose: 1 at its own time, 0 at the other poses' times.
osgAnimation::FloatLinearChannel* weightChannel(const std::string& target, std::size_t pose,
                                                const std::vector<Edit>& poses)
{
    osgAnimation::FloatLinearChannel* c = new osgAnimation::FloatLinearChannel;
    c->setName(poses[pose].name);
    c->setTargetName(target);
    osgAnimation::FloatKeyframeContainer* keys =
        c->getOrCreateSampler()->getOrCreateKeyframeContainer();
    for (std::size_t p = 0; p < poses.size(); ++p)
        keys->push_back(osgAnimation::FloatKeyframe(poses[p].time, p == pose ? 1.0f : 0.0f));
    return c;
}

} // namespace

osg::ref_ptr<osg::Node> applyEdits(osg::Node* scene, osgTrilinear::DeformationNode& node,
                                   const std::vector<Edit>& edits, std::string& error)
{
    const osgTrilinear::math::IVec3 r = node.getControlGrid().resolution();
    std::vector<Edit> poses;
    osg::ref_ptr<osgTrilinear::UpdateLattice> cb =
        dynamic_cast<osgTrilinear::UpdateLattice*>(node.getUpdateCallback());
    for (const Edit& e : edits)
    {
        if (e.kind == Edit::POSE)
        {
            if (!poses.empty() && e.time <= poses.back().time)
            {
                error = "pose '" + e.name + "' at " + std::to_string(e.time) +
                        " s: the times of the poses must increase";
                return nullptr;
            }
            for (const Edit& p : poses)
                if (p.name == e.name)
                {
                    error = "pose '" + e.name + "' recorded twice";
                    return nullptr;
                }
            if (!cb && !(cb = poseCallback(node, error)))
                return nullptr;
            cb->recordPose(e.name, node);
            poses.push_back(e);
            continue;
        }
        if (e.i > r.x || e.j > r.y || e.k > r.z)
        {
            error = "point " + std::to_string(e.i) + "," + std::to_string(e.j) + "," +
                    std::to_string(e.k) + " is outside the lattice (indices up to " +
                    std::to_string(r.x) + "," + std::to_string(r.y) + "," + std::to_string(r.z) +
                    ")";
            return nullptr;
        }
        const osgTrilinear::math::Vec3& p = node.getControlGrid().point(e.i, e.j, e.k);
        const osg::Vec3d d(e.x, e.y, e.z);
        const osg::Vec3d point = e.kind == Edit::SET ? d : osg::Vec3d(p.x, p.y, p.z) + d;
        const unsigned int index =
            unsigned(node.getControlGrid().index(e.i, e.j, e.k)); // x fastest, as setControlPoint()
        if (!osgTrilinear::setControlPoint(node, index, point))
        {
            error = "could not set point " + std::to_string(index) + " of '" + node.getName() +
                    "' (a " + node.className() + ")";
            return nullptr;
        }
    }
    if (poses.empty())
        return scene;

    osg::ref_ptr<osgAnimation::Animation> animation = new osgAnimation::Animation;
    animation->setName("edit");
    animation->setPlayMode(osgAnimation::Animation::ONCE);
    for (std::size_t p = 0; p < poses.size(); ++p)
        animation->addChannel(weightChannel(cb->getName(), p, poses));
    osg::ref_ptr<osgTrilinear::PlayingAnimationManager> manager =
        new osgTrilinear::PlayingAnimationManager;
    manager->registerAnimation(animation.get());
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->setName("animated");
    root->addChild(scene);
    root->setUpdateCallback(manager.get());
    return root;
}

} // namespace edit
