// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// DeformationGrid: the domain box, the resolution and the control points (x fastest).
//
// The interpolation (added after version 0) lives in the version-0 property Resolution, so that
// the binary layout holds (see DeformationNode.cpp and plugins/README.md): binary, the first
// integer is nx | (interpolation << 16) (version-0 files hold nx alone: TRILINEAR); ASCII/XML,
// the first word is nx, followed by ':' and the interpolation's name when that is not
// TRILINEAR (e.g. "Resolution 8:CUBIC_BSPLINE 4 1").

#include <osgTrilinear/DeformationGrid>

#include "SerializerUtil.h"

#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

#include <OpenThreads/Mutex>
#include <OpenThreads/ScopedLock>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <vector>

namespace
{

using osgTrilinear::DeformationGrid;
namespace math = osgTrilinear::math;
namespace ser = osgTrilinear::serializers;

std::size_t pointCount(const osg::Vec3i& r)
{
    return std::size_t(r.x() + 1) * std::size_t(r.y() + 1) * std::size_t(r.z() + 1);
}

std::string resolutionText(const osg::Vec3i& r)
{
    return std::to_string(r.x()) + "x" + std::to_string(r.y()) + "x" + std::to_string(r.z());
}

// Read before Resolution: setResolution() resets the points to the identity of the domain.
bool checkDomain(const DeformationGrid& node)
{
    return !ser::isUnitCube(node.getDomain());
}

bool readDomain(osgDB::InputStream& is, DeformationGrid& node)
{
    if (ser::failedBefore(is))
        return false;
    osg::BoundingBoxd domain;
    if (!ser::readDomain(is, "DeformationGrid::Domain", domain))
        return false;
    if (!node.setDomain(domain))
        return ser::fail(is, "DeformationGrid::Domain", "the node refused the domain");
    return true;
}

bool writeDomain(osgDB::OutputStream& os, const DeformationGrid& node)
{
    ser::writeDomain(os, node.getDomain());
    return true;
}

bool checkResolution(const DeformationGrid& node)
{
    return node.getResolution() != osg::Vec3i(1, 1, 1) ||
           node.getInterpolation() != DeformationGrid::TRILINEAR;
}

const char* const InterpolationNames[3] = {"TRILINEAR", "CATMULL_ROM", "CUBIC_BSPLINE"};

// ASCII/XML: "nx" or "nx:NAME"; sets nx and kind, or fails the stream.
bool parseFirstWord(osgDB::InputStream& is, const std::string& word, int& nx, int& kind)
{
    const char* where = "DeformationGrid::Resolution";
    const std::size_t colon = word.find(':');
    const std::string number = word.substr(0, colon);
    errno = 0;
    char* end = nullptr;
    const long value = std::strtol(number.c_str(), &end, 10);
    if (number.empty() || *end != '\0' || errno != 0 || value < -65536 || value > 65536)
        return ser::fail(is, where, "'" + number + "' is not a resolution");
    nx = int(value);
    if (colon == std::string::npos)
        return true;
    const std::string name = word.substr(colon + 1);
    kind = -1;
    for (int m = 0; m < 3; ++m)
        if (name == InterpolationNames[m])
            kind = m;
    if (kind < 0)
        return ser::fail(is, where,
                         "unknown interpolation '" + name +
                             "' (expected TRILINEAR, CATMULL_ROM or CUBIC_BSPLINE)");
    return true;
}

// A resolution read but not yet applied: a grid other than 1x1x1 takes its resolution together
// with its ControlPoints, so that a file whose points are missing (a 2x832x1024 grid: 2.5
// million identity points) is refused before anything is allocated. One per reading thread
// (the pager reads on its own); Resolution and ControlPoints are read one after the other.
struct PendingResolution
{
    const osgDB::InputStream* stream = nullptr;
    const DeformationGrid* node = nullptr;
    osg::Vec3i cells;
    int kind = DeformationGrid::TRILINEAR;

    bool of(const osgDB::InputStream& is, const DeformationGrid& n) const
    {
        return stream == &is && node == &n;
    }
};

// The resolutions pending, one per stream being read (the pager reads on a thread of its own).
// A list under a lock, not a thread_local: a plugin's thread-local storage outlives its dlclose()
// in LeakSanitizer's view of the threads, whose exit-time scan then crashes on it.
class PendingResolutions
{
public:
    /** Forgets what is pending on the stream, then keeps p (when it names a stream). */
    void set(const osgDB::InputStream& is, const PendingResolution& p)
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_mutex);
        _list.erase(std::remove_if(_list.begin(), _list.end(),
                                   [&is](const PendingResolution& q) { return q.stream == &is; }),
                    _list.end());
        if (p.stream)
            _list.push_back(p);
    }

    /** Takes what is pending for this node of this stream; false when nothing is. */
    bool take(const osgDB::InputStream& is, const DeformationGrid& node, PendingResolution& out)
    {
        OpenThreads::ScopedLock<OpenThreads::Mutex> lock(_mutex);
        for (auto it = _list.begin(); it != _list.end(); ++it)
            if (it->of(is, node))
            {
                out = *it;
                _list.erase(it);
                return true;
            }
        return false;
    }

private:
    OpenThreads::Mutex _mutex;
    std::vector<PendingResolution> _list;
};

PendingResolutions& pendingResolutions()
{
    static PendingResolutions* pending = new PendingResolutions; // (read during static teardown)
    return *pending;
}

// The resolution is checked against math::Grid's caps before anything is allocated.
bool readResolution(osgDB::InputStream& is, DeformationGrid& node)
{
    if (ser::failedBefore(is))
        return false;
    int nx = 0, ny = 0, nz = 0, kind = DeformationGrid::TRILINEAR;
    if (is.isBinary())
    {
        is >> nx;
        if (nx >= 0)
        {
            kind = (nx >> 16) & 0x7fff;
            nx &= 0xffff;
        }
    }
    else
    {
        std::string word;
        is >> word;
        if (ser::failedBefore(is) || !parseFirstWord(is, word, nx, kind))
            return false;
    }
    is >> ny >> nz;
    if (ser::failedBefore(is))
        return false;
    const math::Status s = math::Grid::checkResolution(math::IVec3(nx, ny, nz));
    if (!s)
        return ser::fail(is, "DeformationGrid::Resolution", s.message());
    if (kind < DeformationGrid::TRILINEAR || kind > DeformationGrid::CUBIC_BSPLINE)
        return ser::fail(is, "DeformationGrid::Resolution",
                         "unknown interpolation " + std::to_string(kind) + " (expected 0 to 2)");
    if (osg::Vec3i(nx, ny, nz) != osg::Vec3i(1, 1, 1))
    {
        pendingResolutions().set(is, PendingResolution{&is, &node, osg::Vec3i(nx, ny, nz), kind});
        return true;
    }
    pendingResolutions().set(is, PendingResolution());
    if (!node.setResolution(nx, ny, nz) ||
        !node.setInterpolation(DeformationGrid::Interpolation(kind)))
        return ser::fail(is, "DeformationGrid::Resolution", "the node refused the resolution");
    return true;
}

// After the whole node: a resolution still pending had no ControlPoints.
struct RefuseGridWithoutPoints : public osgDB::FinishedObjectReadCallback
{
    void objectRead(osgDB::InputStream& is, osg::Object& object) override
    {
        const DeformationGrid* node = dynamic_cast<const DeformationGrid*>(&object);
        PendingResolution pending;
        if (!node || !pendingResolutions().take(is, *node, pending))
            return;
        const osg::Vec3i cells = pending.cells;
        if (!ser::failedBefore(is))
            ser::fail(is, "DeformationGrid::ControlPoints",
                      "resolution " + resolutionText(cells) + " without its control points");
    }
};

bool writeResolution(osgDB::OutputStream& os, const DeformationGrid& node)
{
    const osg::Vec3i r = node.getResolution();
    const int kind = int(node.getInterpolation());
    if (os.isBinary())
        os << (r.x() | (kind << 16));
    else if (kind != DeformationGrid::TRILINEAR)
        os << std::to_string(r.x()) + ":" + InterpolationNames[kind];
    else
        os << r.x();
    os << r.y() << r.z() << std::endl;
    return true;
}

// Always written: the identity depends on the domain and the resolution.
bool checkControlPoints(const DeformationGrid&)
{
    return true;
}

// The count must be the resolution's (already read), so it is bounded by
// math::Grid::MaxControlPoints before the vector is sized.
bool readControlPoints(osgDB::InputStream& is, DeformationGrid& node)
{
    if (ser::failedBefore(is))
        return false;
    const char* where = "DeformationGrid::ControlPoints";
    const unsigned int count = is.readSize();
    if (ser::failedBefore(is))
        return false;
    PendingResolution pending;
    const bool isPending = pendingResolutions().take(is, node, pending);
    const osg::Vec3i res = isPending ? pending.cells : node.getResolution();
    const int kind = isPending ? pending.kind : int(node.getInterpolation());
    const std::size_t expected = pointCount(res);
    if (count != expected)
        return ser::fail(is, where,
                         std::to_string(count) + " points in the file, resolution " +
                             resolutionText(res) + " needs " + std::to_string(expected));
    ser::BracketedList list(is);
    // Grown as the points are read: memory follows the bytes in the file, not the count.
    std::vector<osg::Vec3d> points;
    points.reserve(std::min<std::size_t>(expected, 4096));
    for (std::size_t i = 0; i < expected; ++i)
    {
        osg::Vec3d p;
        if (!ser::readFinite(is, where, p))
            return false;
        points.push_back(p);
    }
    if (!list.close())
        return false;
    if (!node.setResolution(res) || !node.setInterpolation(DeformationGrid::Interpolation(kind)) ||
        !node.setControlPoints(points))
        return ser::fail(is, where, "the node refused the resolution or the points");
    return true;
}

bool writeControlPoints(osgDB::OutputStream& os, const DeformationGrid& node)
{
    const std::vector<osg::Vec3d> points = node.getControlPoints();
    os.writeSize(static_cast<unsigned int>(points.size()));
    os << os.BEGIN_BRACKET << std::endl;
    for (const osg::Vec3d& p : points)
    {
        ser::writeVec3d(os, p);
        os << std::endl;
    }
    os << os.END_BRACKET << std::endl;
    return true;
}

} // namespace

REGISTER_CUSTOM_OBJECT_WRAPPER(osgTrilinear, osgTrilinear_DeformationGrid,
                               new osgTrilinear::DeformationGrid, osgTrilinear::DeformationGrid,
                               "osg::Object osg::Node osg::Group osg::Transform "
                               "osgTrilinear::DeformationNode osgTrilinear::DeformationGrid "
                               "osgTrilinear::DeformationNodeSettings")
{
    // Version 0 of the osgTrilinear domain (see DeformationNode.cpp).
    ADD_USER_SERIALIZER(Domain);
    ADD_USER_SERIALIZER(Resolution);
    ADD_USER_SERIALIZER(ControlPoints);
    wrapper->addFinishedObjectReadCallback(new RefuseGridWithoutPoints);
}
