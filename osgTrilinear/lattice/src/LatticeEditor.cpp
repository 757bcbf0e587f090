// SPDX-License-Identifier: MIT
#include <osgTrilinear/lattice/LatticeEditor>

#include <osg/Notify>
#include <osg/Viewport>
#include <osgViewer/View>

#include <cmath>
#include <limits>

namespace osgTrilinear
{

namespace
{

osg::Vec2d viewportSize(const osg::Camera& camera)
{
    const osg::Viewport* vp = camera.getViewport();
    return vp ? osg::Vec2d(vp->width(), vp->height()) : osg::Vec2d(1.0, 1.0);
}

// Window position (pixels from the viewport's lower left) of a world point; false behind the eye.
bool project(const osg::Camera& camera, const osg::Vec3d& world, osg::Vec2d& pixel)
{
    const osg::Matrixd vp = camera.getViewMatrix() * camera.getProjectionMatrix();
    const osg::Vec4d clip = osg::Vec4d(world, 1.0) * vp;
    if (clip.w() <= 0.0)
        return false;
    const osg::Vec2d size = viewportSize(camera);
    pixel.set((clip.x() / clip.w() + 1.0) * 0.5 * size.x(),
              (clip.y() / clip.w() + 1.0) * 0.5 * size.y());
    return true;
}

// The world ray through a window position: origin on the near plane, direction to the far.
bool ray(const osg::Camera& camera, double x, double y, osg::Vec3d& origin, osg::Vec3d& dir)
{
    osg::Matrixd inv;
    if (!inv.invert(camera.getViewMatrix() * camera.getProjectionMatrix()))
        return false;
    const osg::Vec2d size = viewportSize(camera);
    const double nx = 2.0 * x / size.x() - 1.0, ny = 2.0 * y / size.y() - 1.0;
    origin = osg::Vec3d(nx, ny, -1.0) * inv;
    dir = osg::Vec3d(nx, ny, 1.0) * inv - origin;
    return dir.normalize() > 0.0;
}

// The event's position in pixels from the lower left of the camera's viewport.
osg::Vec2d eventPixel(const osgGA::GUIEventAdapter& ea, const osg::Camera& camera)
{
    const osg::Vec2d size = viewportSize(camera);
    return osg::Vec2d((ea.getXnormalized() + 1.0) * 0.5 * size.x(),
                      (ea.getYnormalized() + 1.0) * 0.5 * size.y());
}

const osg::Vec3d axes[3] = {osg::Vec3d(1, 0, 0), osg::Vec3d(0, 1, 0), osg::Vec3d(0, 0, 1)};

} // namespace

LatticeEditor::LatticeEditor(LatticeCage* cage) : _cage(cage) {}

double LatticeEditor::falloffWeight(double distance, double radius)
{
    if (!(radius > 0.0) || distance >= radius)
        return distance <= 0.0 ? 1.0 : 0.0;
    const double t = distance / radius;
    return (1.0 - t) * (1.0 - t) * (1.0 + 2.0 * t);
}

int LatticeEditor::pick(const osg::Camera& camera, double x, double y, double radius) const
{
    if (!_cage)
        return -1;
    _cage->update();
    int best = -1;
    double bestDistance = radius;
    const std::vector<osg::Vec3d>& world = _cage->getWorldPoints();
    for (std::size_t n = 0; n < world.size(); ++n)
    {
        osg::Vec2d p;
        if (!project(camera, world[n], p))
            continue;
        const double d = (p - osg::Vec2d(x, y)).length();
        if (d <= bestDistance)
        {
            bestDistance = d;
            best = int(n);
        }
    }
    return best;
}

void LatticeEditor::applyPositions(const std::map<unsigned int, osg::Vec3d>& positions)
{
    DeformationNode* node = _cage ? _cage->getDeformation() : nullptr;
    if (!node)
        return;
    for (const auto& p : positions)
        setControlPoint(*node, p.first, p.second);
    _cage->update();
}

bool LatticeEditor::applyEdit(const std::map<unsigned int, osg::Vec3d>& positions)
{
    DeformationNode* node = _cage ? _cage->getDeformation() : nullptr;
    if (!node || positions.empty())
        return false;
    Edit edit;
    for (const auto& p : positions)
    {
        if (p.first >= node->getControlGrid().pointCount())
            return false;
        const math::Vec3& before = node->getControlGrid().points()[p.first];
        edit.points[p.first] = {osg::Vec3d(before.x, before.y, before.z), p.second};
    }
    applyPositions(positions);
    _undo.push_back(edit);
    _redo.clear();
    return true;
}

bool LatticeEditor::snapToRest()
{
    DeformationNode* node = _cage ? _cage->getDeformation() : nullptr;
    if (!node)
        return false;
    const math::Grid& grid = node->getControlGrid();
    const math::IVec3 r = grid.resolution();
    std::map<unsigned int, osg::Vec3d> rest;
    for (int k = 0; k <= r.z; ++k)
        for (int j = 0; j <= r.y; ++j)
            for (int i = 0; i <= r.x; ++i)
            {
                const unsigned int n = unsigned(grid.index(i, j, k));
                if (_cage->getSelection().empty() || _cage->getSelection().count(n))
                {
                    const math::Vec3 p = grid.latticePoint(i, j, k);
                    rest[n] = osg::Vec3d(p.x, p.y, p.z);
                }
            }
    return applyEdit(rest);
}

bool LatticeEditor::undo()
{
    if (_undo.empty())
        return false;
    std::map<unsigned int, osg::Vec3d> before;
    for (const auto& p : _undo.back().points)
        before[p.first] = p.second.first;
    applyPositions(before);
    _redo.push_back(_undo.back());
    _undo.pop_back();
    return true;
}

bool LatticeEditor::redo()
{
    if (_redo.empty())
        return false;
    std::map<unsigned int, osg::Vec3d> after;
    for (const auto& p : _redo.back().points)
        after[p.first] = p.second.second;
    applyPositions(after);
    _undo.push_back(_redo.back());
    _redo.pop_back();
    return true;
}

bool LatticeEditor::press(const osgGA::GUIEventAdapter& ea, const osg::Camera& camera)
{
    const osg::Vec2d pixel = eventPixel(ea, camera);
    const int n = pick(camera, pixel.x(), pixel.y(), _pickRadius);
    const bool ctrl = (ea.getModKeyMask() & osgGA::GUIEventAdapter::MODKEY_CTRL) != 0;
    std::set<unsigned int> selection = _cage->getSelection();
    if (n < 0)
    {
        if (!ctrl && !selection.empty())
            _cage->setSelection(std::set<unsigned int>());
        return false; // left to the camera manipulator
    }
    if (ctrl)
    {
        if (!selection.erase(unsigned(n)))
            selection.insert(unsigned(n));
    }
    else if (!selection.count(unsigned(n)))
        selection = {unsigned(n)};
    _cage->setSelection(selection);
    _cage->update();
    if (!selection.count(unsigned(n)))
        return true;

    // The points that move and their weights: the selection, and its neighbourhood.
    const std::vector<osg::Vec3d>& world = _cage->getWorldPoints();
    const std::vector<math::Vec3>& local = _cage->getDeformation()->getControlGrid().points();
    _weights.clear();
    _startWorld.clear();
    _startLocal.clear();
    for (std::size_t m = 0; m < world.size(); ++m)
    {
        double nearest = std::numeric_limits<double>::infinity();
        for (unsigned int s : selection)
            nearest = std::min(nearest, (world[m] - world[s]).length());
        const double w = selection.count(unsigned(m)) ? 1.0 : falloffWeight(nearest, _falloff);
        if (w <= 0.0)
            continue;
        _weights[unsigned(m)] = w;
        _startWorld[unsigned(m)] = world[m];
        _startLocal[unsigned(m)] = osg::Vec3d(local[m].x, local[m].y, local[m].z);
    }
    _anchor = world[unsigned(n)];
    _pressPixel = pixel;
    _dragging = true;
    _moved = false;
    return true;
}

int LatticeEditor::dragAxis(const osg::Camera& camera, double x, double y, bool shift) const
{
    int axis = int(_constraint) - 1;
    if (axis >= 0 || !shift)
        return axis;
    // The world axis whose screen direction is nearest the drag's.
    osg::Vec2d drag = osg::Vec2d(x, y) - _pressPixel, a0;
    osg::Vec3d origin, dir;
    if (drag.normalize() <= 0.0 || !project(camera, _anchor, a0) || !ray(camera, x, y, origin, dir))
        return -1;
    const double scale = 1e-3 * std::max(1.0, (_anchor - origin).length());
    double best = -1.0;
    for (int a = 0; a < 3; ++a)
    {
        osg::Vec2d a1;
        if (!project(camera, _anchor + axes[a] * scale, a1))
            continue;
        osg::Vec2d s = a1 - a0;
        if (s.normalize() > 0.0 && std::fabs(s * drag) > best)
        {
            best = std::fabs(s * drag);
            axis = a;
        }
    }
    return axis;
}

bool LatticeEditor::dragTarget(const osg::Camera& camera, double x, double y, int axis,
                               osg::Vec3d& target) const
{
    osg::Vec3d origin, dir;
    if (!ray(camera, x, y, origin, dir))
        return false;
    if (axis >= 0)
    {
        // The point of the axis line through the anchor nearest the ray.
        const osg::Vec3d& a = axes[axis];
        const osg::Vec3d w = _anchor - origin;
        const double b = a * dir, denom = 1.0 - b * b; // |a| = |dir| = 1
        if (denom < 1e-12)
            return false; // the axis points at the eye
        const double t = (b * (dir * w) - (a * w)) / denom;
        target = _anchor + a * t;
        return true;
    }
    // The plane through the anchor facing the camera.
    const osg::Matrixd inverseView = osg::Matrixd::inverse(camera.getViewMatrix());
    const osg::Vec3d normal = osg::Matrixd::transform3x3(osg::Vec3d(0.0, 0.0, 1.0), inverseView);
    const double dn = dir * normal;
    if (std::fabs(dn) < 1e-12)
        return false;
    target = origin + dir * (((_anchor - origin) * normal) / dn);
    return true;
}

bool LatticeEditor::drag(const osgGA::GUIEventAdapter& ea, const osg::Camera& camera)
{
    const osg::Vec2d pixel = eventPixel(ea, camera);
    const bool shift = (ea.getModKeyMask() & osgGA::GUIEventAdapter::MODKEY_SHIFT) != 0;
    // The displacement of the point under the cursor since the press, in the drag's constraint.
    const int axis = dragAxis(camera, pixel.x(), pixel.y(), shift);
    osg::Vec3d target, start;
    if (!dragTarget(camera, pixel.x(), pixel.y(), axis, target) ||
        !dragTarget(camera, _pressPixel.x(), _pressPixel.y(), axis, start))
        return true;
    const osg::Vec3d delta = target - start;
    const osg::NodePath& path = _cage->getPathAbove();
    std::map<unsigned int, osg::Vec3d> positions;
    for (const auto& w : _weights)
    {
        osg::Vec3d p;
        if (mapFromWorld(path, _startWorld[w.first] + delta * w.second, p))
            positions[w.first] = p;
    }
    applyPositions(positions);
    _moved = true;
    return true;
}

bool LatticeEditor::release()
{
    if (!_dragging)
        return false;
    _dragging = false;
    DeformationNode* node = _cage->getDeformation();
    if (!_moved || !node)
        return true;
    Edit edit;
    for (const auto& p : _startLocal)
    {
        const math::Vec3& now = node->getControlGrid().points()[p.first];
        edit.points[p.first] = {p.second, osg::Vec3d(now.x, now.y, now.z)};
    }
    _undo.push_back(edit);
    _redo.clear();
    return true;
}

bool LatticeEditor::key(const osgGA::GUIEventAdapter& ea, bool down)
{
    const int k = ea.getKey();
    const bool ctrl = (ea.getModKeyMask() & osgGA::GUIEventAdapter::MODKEY_CTRL) != 0;
    if (k == 'x' || k == 'y' || k == 'z' || k == 'X' || k == 'Y' || k == 'Z')
    {
        if (!ctrl)
        {
            const int axis = (k | 0x20) - 'x';
            _constraint = down ? Constraint(AXIS_X + axis) : VIEW_PLANE;
            return true;
        }
    }
    if (!down)
        return false;
    if (k == 'u' || k == 26 || (ctrl && (k == 'z' || k == 'Z')))
        return undo();
    if (k == 'U' || k == 25 || (ctrl && (k == 'y' || k == 'Y')))
        return redo();
    if (k == 'r')
        return snapToRest();
    if (k == '[' || k == ']')
    {
        const double size =
            _cage->getDeformation() ? _cage->getDeformation()->getControlGrid().size() : 1.0;
        const double r = _falloff > 0.0 ? _falloff : 0.125 * size;
        setFalloffRadius(k == ']' ? r * 2.0 : (_falloff > 0.0 ? r * 0.5 : 0.0));
        OSG_NOTICE << "osgTrilinear::LatticeEditor: falloff radius " << _falloff << std::endl;
        return true;
    }
    return false;
}

bool LatticeEditor::handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter& aa)
{
    if (!_enabled || ea.getHandled() || !_cage || !_cage->getDeformation() || !_cage->getNodeMask())
        return false;
    osgViewer::View* view = dynamic_cast<osgViewer::View*>(&aa);
    const osg::Camera* camera = view ? view->getCamera() : nullptr;
    if (!camera)
        return false;
    switch (ea.getEventType())
    {
    case osgGA::GUIEventAdapter::PUSH:
        if (ea.getButton() != osgGA::GUIEventAdapter::LEFT_MOUSE_BUTTON)
            return false;
        return press(ea, *camera);
    case osgGA::GUIEventAdapter::DRAG:
        return _dragging && drag(ea, *camera);
    case osgGA::GUIEventAdapter::RELEASE:
        return release();
    case osgGA::GUIEventAdapter::KEYDOWN:
        return key(ea, true);
    case osgGA::GUIEventAdapter::KEYUP:
        return key(ea, false);
    default:
        return false;
    }
}

} // namespace osgTrilinear
