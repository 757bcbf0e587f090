// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/UpdateAttachment>

#include <osgTrilinear/math/Grid>
#include <osgTrilinear/math/Types>

#include <osg/Notify>

#include <cmath>
#include <string>

namespace osgTrilinear
{

UpdateAttachment::UpdateAttachment() = default;

UpdateAttachment::UpdateAttachment(const UpdateAttachment& driver, const osg::CopyOp& copyop)
    : osg::Object(driver, copyop), osg::Callback(driver, copyop), osg::NodeCallback(driver, copyop),
      _anchors(driver._anchors), _columns(driver._columns), _rows(driver._rows),
      _thickness(driver._thickness), _offset(driver._offset), _width(driver._width),
      _followHostTransforms(driver._followHostTransforms)
{
    if (copyop.getCopyFlags() & osg::CopyOp::DEEP_COPY_OBJECTS)
        for (osg::ref_ptr<Anchor>& a : _anchors)
            a = new Anchor(*a, copyop);
    _frames.assign(_anchors.size(), AnchorFrame());
    _warned.assign(_anchors.size(), false);
    _everValid.assign(_anchors.size(), false);
    setHost(driver.getHost());
}

void UpdateAttachment::setHost(osg::Geometry* host)
{
    _host = host ? new AttachmentHost(host) : nullptr;
    propertiesChanged();
}

void UpdateAttachment::setAnchors(unsigned int columns, unsigned int rows,
                                  const std::vector<osg::ref_ptr<Anchor>>& anchors)
{
    if (columns == 0 || rows == 0 || std::size_t(columns) * rows != anchors.size())
    {
        OSG_WARN << "osgTrilinear::UpdateAttachment::setAnchors: " << anchors.size()
                 << " anchors do not make a " << columns << " x " << rows << " array, ignored"
                 << std::endl;
        return;
    }
    for (const osg::ref_ptr<Anchor>& a : anchors)
        if (!a)
        {
            OSG_WARN << "osgTrilinear::UpdateAttachment::setAnchors: a null anchor, ignored"
                     << std::endl;
            return;
        }
    // The grid's caps, checked here: the lattice is only written to the grid at the refresh.
    const math::Status status = math::Grid::checkResolution(
        math::IVec3(columns > 1 ? int(columns) - 1 : 1, rows > 1 ? int(rows) - 1 : 1, 1));
    if (!status.ok())
    {
        OSG_WARN << "osgTrilinear::UpdateAttachment::setAnchors: " << columns << " x " << rows
                 << " anchors: " << status.message() << ", ignored" << std::endl;
        return;
    }
    _anchors = anchors;
    _columns = columns;
    _rows = rows;
    _frames.assign(anchors.size(), AnchorFrame());
    _warned.assign(anchors.size(), false);
    _everValid.assign(anchors.size(), false);
    propertiesChanged();
}

Anchor* UpdateAttachment::getAnchor(unsigned int column, unsigned int row) const
{
    if (column >= _columns || row >= _rows)
        return nullptr;
    return _anchors[column + _columns * row].get();
}

osg::Vec3i UpdateAttachment::getLatticeResolution() const
{
    if (_anchors.empty())
        return osg::Vec3i(0, 0, 0);
    return osg::Vec3i(_columns > 1 ? int(_columns) - 1 : 1, _rows > 1 ? int(_rows) - 1 : 1, 1);
}

namespace
{
// Finite and within the coordinate range the grids accept.
bool inRange(double d)
{
    return std::isfinite(d) && std::abs(d) <= math::MaxCoordinate;
}
} // namespace

void UpdateAttachment::setThickness(double thickness)
{
    if (!inRange(thickness) || thickness == 0.0)
    {
        OSG_WARN << "osgTrilinear::UpdateAttachment::setThickness: " << thickness
                 << " is zero, not finite or beyond +-1e30, ignored" << std::endl;
        return;
    }
    _thickness = thickness;
    propertiesChanged();
}

void UpdateAttachment::setOffset(double offset)
{
    if (!inRange(offset))
    {
        OSG_WARN << "osgTrilinear::UpdateAttachment::setOffset: " << offset
                 << " is not finite or beyond +-1e30, ignored" << std::endl;
        return;
    }
    _offset = offset;
    propertiesChanged();
}

void UpdateAttachment::setWidth(double width)
{
    if (!inRange(width) || !(width > 0.0))
    {
        OSG_WARN << "osgTrilinear::UpdateAttachment::setWidth: " << width
                 << " is not positive or beyond 1e30, ignored" << std::endl;
        return;
    }
    _width = width;
    propertiesChanged();
}

void UpdateAttachment::setFollowHostTransforms(bool follow)
{
    _followHostTransforms = follow;
    propertiesChanged();
}

void UpdateAttachment::propertiesChanged()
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

const char* UpdateAttachment::gridName() const
{
    const DeformationGrid* grid = _grid.get();
    return grid ? grid->getName().c_str() : "";
}

bool UpdateAttachment::takeGrid(DeformationGrid& grid)
{
    if (_grid.get() == &grid)
        return true;
    // The per-grid state (frames, the last matrix, the revision written) is one grid's: a second
    // grid is refused rather than rebuilt in turn with the other's state every frame.
    if (_grid.valid())
    {
        if (!_warnedShared)
            OSG_WARN << "osgTrilinear::UpdateAttachment \"" << getName() << "\": grid \""
                     << grid.getName() << "\" is not the grid \"" << gridName()
                     << "\" this driver drives, left as it is (one driver per grid: clone it, or "
                        "copy the grid with osg::CopyOp::DEEP_COPY_CALLBACKS)"
                     << std::endl;
        _warnedShared = true;
        return false;
    }
    _grid = &grid;
    _dirty = true;
    _warnedShared = false;
    _warnedLate.store(false, std::memory_order_relaxed);
    return true;
}

bool UpdateAttachment::hostToParent(const DeformationGrid& grid, osg::NodeVisitor* nv,
                                    osg::Matrixd& matrix) const
{
    matrix.makeIdentity();
    if (!_followHostTransforms)
        return true;
    osg::NodePath parentPath;
    if (nv)
        parentPath = nv->getNodePath();
    else
    {
        const osg::NodePathList paths = grid.getParentalNodePaths();
        if (!paths.empty())
            parentPath = paths.front();
    }
    if (!parentPath.empty() && parentPath.back() == &grid)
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

bool UpdateAttachment::refresh(DeformationGrid& grid, osg::NodeVisitor* nv)
{
    if (!takeGrid(grid) || !_host || _anchors.empty())
        return false;
    osg::Matrixd toParent;
    if (!hostToParent(grid, nv, toParent))
        return false;
    // An edit of the grid from elsewhere is overwritten, as the anchors own the grid.
    const bool edited = grid.getGridRevision() != _writtenRevision;
    if (!_dirty && !edited && toParent == _lastToParent && !_host->changed())
        return false;
    if (!_host->positions(_positions))
        return false;
    rebuild(grid, toParent);
    _lastToParent = toParent;
    _dirty = false;
    return true;
}

void UpdateAttachment::rebuild(DeformationGrid& grid, const osg::Matrixd& toParent)
{
    // Frames are built from the vertices in the parent space, so that a scaling between host and
    // grid keeps the frames orthonormal and the thickness in parent units.
    const std::vector<osg::Vec3d>& positions = _positions;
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
            OSG_WARN << "osgTrilinear::UpdateAttachment: grid \"" << grid.getName() << "\": anchor "
                     << n << " (vertices " << a.getVertex(0) << ", " << a.getVertex(1) << ", "
                     << a.getVertex(2) << "): " << AnchorFrame::statusName(f.status)
                     << "; its last valid frame is kept" << std::endl;
            _warned[n] = true;
        }
        // Never valid yet: the position with the default axes (finite whatever the triangle).
        if (!_everValid[n] && f.status != AnchorFrame::INVALID_VERTEX)
            _frames[n].origin = f.origin;
        _frames[n].status = f.status;
    }

    const osg::Vec3i res = getLatticeResolution();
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
    if (grid.getResolution() != res)
        grid.setResolution(res);
    grid.setControlPoints(points);
    _writtenRevision = grid.getGridRevision();
    ++_rebuildCount;
}

void UpdateAttachment::checkLateHost(const DeformationGrid& grid) const
{
    // The host's cheap change test (read only): true here means the host moved on after the
    // refresh of this frame's update traversal.
    if (_grid.get() != &grid || !_host.valid() || _rebuildCount == 0 ||
        _warnedLate.load(std::memory_order_relaxed) || !_host->changed() ||
        _warnedLate.exchange(true))
        return;
    OSG_WARN << "osgTrilinear::UpdateAttachment: grid \"" << grid.getName() << "\": the host \""
             << (getHost() ? getHost()->getName() : std::string())
             << "\" changed after the grid's update, so the grid follows the host a frame late; "
                "place the grid after its host in the scene graph (or call refresh() after the "
                "update traversal)"
             << std::endl;
}

void UpdateAttachment::addLateHostCheck(DeformationGrid& grid)
{
    // One check per grid: one read from a file (no driver yet) or copied with the grid (its
    // driver drives another grid) is taken over.
    for (osg::Callback* cb = grid.getCullCallback(); cb; cb = cb->getNestedCallback())
        if (LateHostCheck* check = dynamic_cast<LateHostCheck*>(cb))
            if (!check->getDriver() || check->getDriver() == this ||
                check->getDriver()->getGrid() != &grid)
            {
                check->setDriver(this);
                return;
            }
    grid.addCullCallback(new LateHostCheck(this));
}

void UpdateAttachment::operator()(osg::Node* node, osg::NodeVisitor* nv)
{
    DeformationGrid* grid = dynamic_cast<DeformationGrid*>(node);
    if (!grid)
    {
        if (!_warnedNotGrid)
            OSG_WARN << "osgTrilinear::UpdateAttachment \"" << getName() << "\": set on a "
                     << (node ? node->className() : "null node")
                     << ", which is not an osgTrilinear::DeformationGrid; nothing is driven"
                     << std::endl;
        _warnedNotGrid = true;
    }
    else if (nv && nv->getVisitorType() == osg::NodeVisitor::UPDATE_VISITOR)
    {
        const bool newGrid = _grid.get() != grid;
        refresh(*grid, nv);
        if (newGrid && _grid.get() == grid)
            addLateHostCheck(*grid);
    }
    traverse(node, nv);
}

void LateHostCheck::operator()(osg::Node* node, osg::NodeVisitor* nv)
{
    osg::ref_ptr<const UpdateAttachment> driver;
    if (_driver.lock(driver))
        if (const DeformationGrid* grid = dynamic_cast<const DeformationGrid*>(node))
            driver->checkLateHost(*grid);
    traverse(node, nv);
}

} // namespace osgTrilinear
