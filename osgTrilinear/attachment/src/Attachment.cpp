/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/Attachment>

#include <osgTrilinear/math/Types>

#include <osg/Notify>

#include <cmath>

namespace osgTrilinear
{

Attachment::Attachment()
{
    // The update visitor only enters nodes that ask for it: the grid is refreshed there.
    setNumChildrenRequiringUpdateTraversal(getNumChildrenRequiringUpdateTraversal() + 1);
}

Attachment::Attachment(const Attachment& node, const osg::CopyOp& copyop)
    : DeformationGrid(node, copyop), _anchors(node._anchors), _columns(node._columns),
      _rows(node._rows), _thickness(node._thickness), _offset(node._offset), _width(node._width),
      _followHostTransforms(node._followHostTransforms)
{
    setNumChildrenRequiringUpdateTraversal(getNumChildrenRequiringUpdateTraversal() + 1);
    if (copyop.getCopyFlags() & osg::CopyOp::DEEP_COPY_OBJECTS)
        for (osg::ref_ptr<Anchor>& a : _anchors)
            a = new Anchor(*a, copyop);
    setHost(node.getHost());
}

void Attachment::setHost(osg::Geometry* host)
{
    _host = host ? new AttachmentHost(host) : nullptr;
    propertiesChanged();
}

void Attachment::setAnchors(unsigned int columns, unsigned int rows,
                            const std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    if (columns == 0 || rows == 0 || std::size_t(columns) * rows != anchors.size())
    {
        OSG_WARN << "osgTrilinear::Attachment::setAnchors: " << anchors.size()
                 << " anchors do not make a " << columns << " x " << rows << " array, ignored"
                 << std::endl;
        return;
    }
    for (const osg::ref_ptr<Anchor>& a : anchors)
        if (!a)
        {
            OSG_WARN << "osgTrilinear::Attachment::setAnchors: a null anchor, ignored" << std::endl;
            return;
        }
    const osg::Vec3i res(columns > 1 ? int(columns) - 1 : 1, rows > 1 ? int(rows) - 1 : 1, 1);
    if (res != getResolution())
    {
        DeformationGrid::setResolution(res.x(), res.y(), res.z());
        if (getResolution() != res)
            return; // refused (past the grid's caps), already warned
    }
    _anchors = anchors;
    _columns = columns;
    _rows = rows;
    _frames.assign(anchors.size(), AnchorFrame());
    _warned.assign(anchors.size(), false);
    _everValid.assign(anchors.size(), false);
    propertiesChanged();
}

Anchor* Attachment::getAnchor(unsigned int column, unsigned int row) const
{
    if (column >= _columns || row >= _rows)
        return nullptr;
    return _anchors[column + _columns * row].get();
}

namespace
{
// Finite and within the coordinate range the grids accept.
bool inRange(double d)
{
    return std::isfinite(d) && std::abs(d) <= math::MaxCoordinate;
}
} // namespace

void Attachment::setThickness(double thickness)
{
    if (!inRange(thickness) || thickness == 0.0)
    {
        OSG_WARN << "osgTrilinear::Attachment::setThickness: " << thickness
                 << " is zero, not finite or beyond +-1e30, ignored" << std::endl;
        return;
    }
    _thickness = thickness;
    propertiesChanged();
}

void Attachment::setOffset(double offset)
{
    if (!inRange(offset))
    {
        OSG_WARN << "osgTrilinear::Attachment::setOffset: " << offset
                 << " is not finite or beyond +-1e30, ignored" << std::endl;
        return;
    }
    _offset = offset;
    propertiesChanged();
}

void Attachment::setWidth(double width)
{
    if (!inRange(width) || !(width > 0.0))
    {
        OSG_WARN << "osgTrilinear::Attachment::setWidth: " << width
                 << " is not positive or beyond 1e30, ignored" << std::endl;
        return;
    }
    _width = width;
    propertiesChanged();
}

void Attachment::setFollowHostTransforms(bool follow)
{
    _followHostTransforms = follow;
    propertiesChanged();
}

void Attachment::propertiesChanged()
{
    _dirty = true;
    if (!_host)
        return;
    std::vector<unsigned int> vertices;
    vertices.reserve(_anchors.size() * 3);
    for (const osg::ref_ptr<Anchor>& a : _anchors)
        for (unsigned int v = 0; v < 3; ++v)
            vertices.push_back(a->getVertex(v));
    _host->setVertices(vertices);
}

bool Attachment::hostToParent(osg::NodeVisitor* nv, osg::Matrixd& matrix) const
{
    matrix.makeIdentity();
    if (!_followHostTransforms)
        return true;
    osg::NodePath parentPath;
    if (nv)
        parentPath = nv->getNodePath();
    else
    {
        const osg::NodePathList paths = getParentalNodePaths();
        if (!paths.empty())
            parentPath = paths.front();
    }
    if (!parentPath.empty() && parentPath.back() == this)
        parentPath.pop_back();
    osg::Matrixd hostWorld;
    const osg::NodePathList hostPaths = _host->getGeometry()->getParentalNodePaths();
    if (!hostPaths.empty())
        hostWorld = osg::computeLocalToWorld(hostPaths.front());
    const osg::Matrixd parentWorld = osg::computeLocalToWorld(parentPath);
    osg::Matrixd inverse;
    if (!inverse.invert(parentWorld))
        return false;
    matrix = hostWorld * inverse;
    return true;
}

bool Attachment::refresh(osg::NodeVisitor* nv)
{
    if (!_host || _anchors.empty())
        return false;
    osg::Matrixd toParent;
    if (!hostToParent(nv, toParent))
        return false;
    if (!_dirty && toParent == _lastToParent && !_host->changed())
        return false;
    if (!_host->positions(_positions))
        return false;
    rebuild(_positions, toParent);
    _lastToParent = toParent;
    _dirty = false;
    return true;
}

void Attachment::rebuild(const std::vector<osg::Vec3d>& positions, const osg::Matrixd& toParent)
{
    // Frames are built from the vertices in the parent space, so that a scaling between host and
    // attachment keeps the frames orthonormal and the thickness in parent units.
    for (std::size_t n = 0; n < _anchors.size(); ++n)
    {
        const Anchor& a = *_anchors[n];
        const AnchorFrame f =
            a.computeFrame(positions[3 * n] * toParent, positions[3 * n + 1] * toParent,
                           positions[3 * n + 2] * toParent);
        if (f.valid())
        {
            _frames[n] = f;
            _warned[n] = false;
            _everValid[n] = true;
            continue;
        }
        if (!_warned[n])
        {
            OSG_WARN << "osgTrilinear::Attachment \"" << getName() << "\": anchor " << n
                     << " (vertices " << a.getVertex(0) << ", " << a.getVertex(1) << ", "
                     << a.getVertex(2) << "): " << AnchorFrame::statusName(f.status)
                     << "; its last valid frame is kept" << std::endl;
            _warned[n] = true;
        }
        // Never valid yet: the position with the default axes (finite whatever the triangle).
        if (!_everValid[n] && f.status != AnchorFrame::INVALID_VERTEX)
            _frames[n].origin = f.origin;
        _frames[n].status = f.status;
    }

    const osg::Vec3i res = getResolution();
    std::vector<osg::Vec3d> points(std::size_t(res.x() + 1) * (res.y() + 1) * (res.z() + 1));
    for (int k = 0; k <= res.z(); ++k)
        for (int j = 0; j <= res.y(); ++j)
            for (int i = 0; i <= res.x(); ++i)
            {
                const unsigned int column = _columns > 1 ? unsigned(i) : 0u;
                const unsigned int row = _rows > 1 ? unsigned(j) : 0u;
                const AnchorFrame& f = _frames[column + _columns * row];
                const double along = _columns > 1 ? 0.0 : (i - 0.5) * _width;
                const double across = _rows > 1 ? 0.0 : (j - 0.5) * _width;
                points[i + (res.x() + 1) * (j + (res.y() + 1) * k)] =
                    f.origin + f.tangent * along + f.bitangent * across +
                    f.normal * (_offset + k * _thickness);
            }
    DeformationGrid::setControlPoints(points);
    ++_rebuildCount;
}

void Attachment::traverse(osg::NodeVisitor& nv)
{
    if (nv.getVisitorType() == osg::NodeVisitor::UPDATE_VISITOR)
        refresh(&nv);
    DeformationGrid::traverse(nv);
}

void Attachment::accept(osg::NodeVisitor& nv)
{
    // The host's cheap change test (read only): true here means the host moved on after the
    // refresh of this frame's update traversal.
    if (nv.getVisitorType() == osg::NodeVisitor::CULL_VISITOR && _host.valid() &&
        _rebuildCount > 0 && !_warnedLate.load(std::memory_order_relaxed) && _host->changed() &&
        !_warnedLate.exchange(true))
        OSG_WARN << "osgTrilinear::Attachment: \"" << getName() << "\": the host \""
                 << (getHost() ? getHost()->getName() : std::string())
                 << "\" changed after this attachment's update, so it follows the host a frame "
                    "late; place the attachment after its host in the scene graph (or call "
                    "refresh() after the update traversal)"
                 << std::endl;
    DeformationGrid::accept(nv);
}

namespace
{
void refuseGridEdit(const Attachment& a, const char* method)
{
    OSG_WARN << "osgTrilinear::Attachment::" << method << ": \"" << a.getName()
             << "\" takes its grid from its anchors (setAnchors(), setThickness(), setOffset(), "
                "setWidth()); refused"
             << std::endl;
}
} // namespace

void Attachment::setResolution(int, int, int)
{
    refuseGridEdit(*this, "setResolution");
}

void Attachment::setResolution(const osg::Vec3i&)
{
    refuseGridEdit(*this, "setResolution");
}

void Attachment::setControlPoint(int, int, int, const osg::Vec3d&)
{
    refuseGridEdit(*this, "setControlPoint");
}

void Attachment::setControlPoints(const std::vector<osg::Vec3d>&)
{
    refuseGridEdit(*this, "setControlPoints");
}

void Attachment::setGrid(const math::Grid&)
{
    refuseGridEdit(*this, "setGrid");
}

void Attachment::resetToIdentity()
{
    refuseGridEdit(*this, "resetToIdentity");
}

} // namespace osgTrilinear
