// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// UpdateLattice: the named lattice poses. The weight channels are osgAnimation's (an
// Animation's FloatLinearChannels in the BasicAnimationManager), written by OSG's wrappers.

// osg::Object is a virtual base of the callback: the wrappers must cast dynamically (as
// OpenSceneGraph's own osgAnimation wrappers do).
#undef OBJECT_CAST
#define OBJECT_CAST dynamic_cast

#include <osgTrilinear/lattice/UpdateLattice>
#include <osgTrilinear/math/Grid>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

#include <algorithm>

namespace
{

using osgTrilinear::UpdateLattice;
namespace ser = osgTrilinear::serializers;

bool checkPoses(const UpdateLattice& cb)
{
    return !cb.getPoses().empty();
}

// Counts are bounded (poses by 4096, points by math::Grid::MaxControlPoints, names by
// MaxNameLength bytes) before any allocation.
const unsigned int MaxNameLength = 4096;

bool readPoses(osgDB::InputStream& is, UpdateLattice& cb)
{
    const char* where = "UpdateLattice::Poses";
    if (ser::failedBefore(is))
        return false;
    const unsigned int count = is.readSize();
    if (ser::failedBefore(is))
        return false;
    if (count > 4096)
        return ser::fail(is, where, std::to_string(count) + " poses (at most 4096)");
    std::vector<UpdateLattice::Pose> poses(count);
    ser::BracketedList list(is);
    for (UpdateLattice::Pose& pose : poses)
    {
        // Each pose is a "Pose" property (an element of its own in .osgx); files written before
        // it have the name first.
        ser::matchTextKeyword(is, "Pose");
        if (!ser::readBoundedString(is, where, pose.name, MaxNameLength))
            return false;
        const unsigned int points = is.readSize();
        if (ser::failedBefore(is))
            return false;
        if (points > osgTrilinear::math::Grid::MaxControlPoints)
            return ser::fail(is, where, std::to_string(points) + " points in a pose");
        // Grown as the points are read: memory follows the bytes in the file, not the count.
        pose.points.reserve(std::min(points, 4096u));
        ser::BracketedList poseList(is);
        for (unsigned int i = 0; i < points; ++i)
        {
            osg::Vec3d p;
            if (!ser::readFinite(is, where, p))
                return false;
            pose.points.push_back(p);
        }
        if (!poseList.close())
            return false;
    }
    if (!list.close())
        return false;
    cb.setPoses(poses);
    return true;
}

bool writePoses(osgDB::OutputStream& os, const UpdateLattice& cb)
{
    os.writeSize(static_cast<unsigned int>(cb.getPoses().size()));
    os << os.BEGIN_BRACKET << std::endl;
    for (const UpdateLattice::Pose& pose : cb.getPoses())
    {
        // (A bracket inside a list opens on a property line: .osgx makes the property an element
        // and the bracket's end closes it.)
        os << os.PROPERTY("Pose");
        os.writeWrappedString(pose.name);
        os.writeSize(static_cast<unsigned int>(pose.points.size()));
        os << os.BEGIN_BRACKET << std::endl;
        for (const osg::Vec3d& p : pose.points)
        {
            ser::writeVec3d(os, p);
            os << std::endl;
        }
        os << os.END_BRACKET << std::endl;
    }
    os << os.END_BRACKET << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_UpdateLattice,
                               new osgTrilinear::UpdateLattice, osgTrilinear::UpdateLattice,
                               "osg::Object osg::Callback osg::NodeCallback "
                               "osgTrilinear::UpdateLattice")
{
    // Version 0 of the osgTrilinear domain.
    ADD_USER_SERIALIZER(Poses);
}
