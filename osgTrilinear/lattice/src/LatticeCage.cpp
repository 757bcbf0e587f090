// SPDX-License-Identifier: MIT
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/lattice/LatticeCage>
#include <osgTrilinear/math/Inverse>

#include <osgTrilinear/Convert>

#include <osg/Camera>
#include <osg/Depth>
#include <osg/LineWidth>
#include <osg/NodeCallback>
#include <osg/Notify>
#include <osg/Point>

#include <cstdint>

namespace osgTrilinear
{

using namespace convert;

osg::NodePath computePathAbove(const osg::Node& node)
{
    const osg::NodePathList paths = node.getParentalNodePaths();
    if (paths.empty() || paths.front().empty())
        return osg::NodePath();
    osg::NodePath path = paths.front();
    path.pop_back(); // node itself
    // The world starts below the last camera, or at the last absolute transform.
    for (std::size_t n = path.size(); n-- > 0;)
    {
        if (dynamic_cast<osg::Camera*>(path[n]))
            return osg::NodePath(path.begin() + n + 1, path.end());
        const osg::Transform* t = path[n]->asTransform();
        if (t && t->getReferenceFrame() == osg::Transform::ABSOLUTE_RF &&
            !dynamic_cast<const DeformationNode*>(t))
            return osg::NodePath(path.begin() + n, path.end());
    }
    return path;
}

namespace
{

osg::Matrixd localMatrix(const osg::Transform& t)
{
    osg::Matrixd m;
    t.computeLocalToWorldMatrix(m, nullptr);
    return m;
}

} // namespace

osg::Vec3d mapToWorld(const osg::NodePath& path, const osg::Vec3d& point)
{
    osg::Vec3d p = point;
    for (std::size_t n = path.size(); n-- > 0;)
    {
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(path[n]))
            p = d->deform(p);
        else if (const osg::Transform* t = path[n]->asTransform())
            p = p * localMatrix(*t);
    }
    return p;
}

bool mapFromWorld(const osg::NodePath& path, const osg::Vec3d& world, osg::Vec3d& point)
{
    osg::Vec3d p = world;
    for (osg::Node* node : path)
    {
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(node))
        {
            const math::InverseResult r = math::inverse(d->getGrid(), toMath(p));
            if (!r.converged())
                return false;
            p = toOsg(r.local);
        }
        else if (const osg::Transform* t = node->asTransform())
        {
            osg::Matrixd inv;
            if (!inv.invert(localMatrix(*t)))
                return false;
            p = p * inv;
        }
    }
    point = p;
    return true;
}

bool setControlPoint(DeformationNode& node, unsigned int index, const osg::Vec3d& point)
{
    const math::IVec3 r = node.getControlGrid().resolution();
    if (index >= node.getControlGrid().pointCount())
    {
        OSG_WARN << "osgTrilinear::setControlPoint: index " << index << " out of range"
                 << std::endl;
        return false;
    }
    const int i = int(index % unsigned(r.x + 1));
    const int j = int((index / unsigned(r.x + 1)) % unsigned(r.y + 1));
    const int k = int(index / unsigned((r.x + 1) * (r.y + 1)));
    if (DeformationGrid* g = dynamic_cast<DeformationGrid*>(&node))
        return g->setControlPoint(i, j, k, point);
    if (TrilinearTransform* t = dynamic_cast<TrilinearTransform*>(&node))
        return t->setCorner(index, point);
    OSG_WARN << "osgTrilinear::setControlPoint: a " << node.className()
             << " has no editable control points" << std::endl;
    return false;
}

namespace
{

class CageUpdate : public osg::NodeCallback
{
public:
    void operator()(osg::Node* node, osg::NodeVisitor* nv) override
    {
        static_cast<LatticeCage*>(node)->update();
        traverse(node, nv);
    }
};

osg::Geometry* makeGeometry(GLenum mode)
{
    osg::Geometry* g = new osg::Geometry;
    g->setDataVariance(osg::Object::DYNAMIC);
    g->setUseDisplayList(false);
    g->setUseVertexBufferObjects(true);
    g->setVertexArray(new osg::Vec3Array);
    osg::Vec4Array* colors = new osg::Vec4Array;
    colors->push_back(osg::Vec4(1.0f, 1.0f, 1.0f, 1.0f));
    g->setColorArray(colors, osg::Array::BIND_OVERALL);
    g->addPrimitiveSet(new osg::DrawElementsUInt(mode));
    return g;
}

void appendKey(std::vector<double>& key, const osg::NodePath& path)
{
    for (const osg::Node* node : path)
    {
        key.push_back(double(reinterpret_cast<std::uintptr_t>(node)));
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(node))
            key.push_back(double(d->getRevision()));
        else if (const osg::Transform* t = node->asTransform())
        {
            const osg::Matrixd m = localMatrix(*t);
            key.insert(key.end(), m.ptr(), m.ptr() + 16);
        }
    }
}

} // namespace

LatticeCage::LatticeCage()
{
    setUpGeometry();
}

LatticeCage::LatticeCage(DeformationNode* node) : _node(node)
{
    setUpGeometry();
}

LatticeCage::LatticeCage(const LatticeCage& cage, const osg::CopyOp& copyop)
    : osg::Group(cage, copyop), _node(cage._node), _pointStyle(cage._pointStyle),
      _pointSize(cage._pointSize), _boxSize(cage._boxSize), _showRest(cage._showRest),
      _onTop(cage._onTop), _edgeColor(cage._edgeColor), _pointColor(cage._pointColor),
      _selectedColor(cage._selectedColor), _restColor(cage._restColor), _selection(cage._selection)
{
    removeChildren(0, getNumChildren());
    setUpGeometry();
}

LatticeCage::~LatticeCage() = default;

void LatticeCage::setUpGeometry()
{
    _edges = makeGeometry(GL_LINES);
    _points = makeGeometry(GL_POINTS);
    _rest = makeGeometry(GL_LINES);
    _points->setColorArray(new osg::Vec4Array, osg::Array::BIND_PER_VERTEX);
    addChild(_edges.get());
    addChild(_points.get());
    addChild(_rest.get());
    osg::StateSet* ss = getOrCreateStateSet();
    ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
    ss->setAttribute(new osg::LineWidth(1.5f));
    setUpdateCallback(new CageUpdate);
    settingsChanged();
}

void LatticeCage::setDeformation(DeformationNode* node)
{
    _node = node;
    settingsChanged();
}

void LatticeCage::setPointStyle(PointStyle style)
{
    _pointStyle = style;
    settingsChanged();
}

void LatticeCage::setPointSize(float pixels)
{
    _pointSize = pixels;
    settingsChanged();
}

void LatticeCage::setBoxSize(double size)
{
    _boxSize = size;
    settingsChanged();
}

void LatticeCage::setShowRestDomain(bool show)
{
    _showRest = show;
    settingsChanged();
}

void LatticeCage::setDrawOnTop(bool onTop)
{
    _onTop = onTop;
    settingsChanged();
}

void LatticeCage::setEdgeColor(const osg::Vec4& color)
{
    _edgeColor = color;
    settingsChanged();
}

void LatticeCage::setPointColor(const osg::Vec4& color)
{
    _pointColor = color;
    settingsChanged();
}

void LatticeCage::setSelectedColor(const osg::Vec4& color)
{
    _selectedColor = color;
    settingsChanged();
}

void LatticeCage::setRestColor(const osg::Vec4& color)
{
    _restColor = color;
    settingsChanged();
}

void LatticeCage::setSelection(const std::set<unsigned int>& selection)
{
    _selection = selection;
    settingsChanged();
}

std::vector<double> LatticeCage::computeKey(osg::NodePath& above, osg::Matrixd& toCage) const
{
    std::vector<double> key;
    key.push_back(double(_settings));
    osg::ref_ptr<DeformationNode> node;
    if (!_node.lock(node))
        return key;
    key.push_back(double(reinterpret_cast<std::uintptr_t>(node.get())));
    key.push_back(double(node->getRevision()));
    above = computePathAbove(*node);
    appendKey(key, above);
    // The cage's own frame: the matrices above it.
    const osg::NodePath cagePath = computePathAbove(*this);
    appendKey(key, cagePath);
    toCage.makeIdentity();
    osg::Matrixd toWorld;
    for (std::size_t n = cagePath.size(); n-- > 0;)
        if (const osg::Transform* t = cagePath[n]->asTransform())
            toWorld.postMult(localMatrix(*t));
    if (!toCage.invert(toWorld))
        toCage.makeIdentity();
    return key;
}

bool LatticeCage::update()
{
    osg::NodePath above;
    osg::Matrixd toCage;
    std::vector<double> key = computeKey(above, toCage);
    if (key == _key)
        return false;
    _key.swap(key);
    rebuild(above, toCage);
    ++_rebuilds;
    return true;
}

namespace
{

// Lines between neighbouring lattice nodes along x, y and z (indices x fastest).
void latticeEdges(const math::IVec3& r, osg::DrawElementsUInt& lines)
{
    const unsigned int sx = unsigned(r.x + 1), sy = unsigned(r.y + 1);
    for (int k = 0; k <= r.z; ++k)
        for (int j = 0; j <= r.y; ++j)
            for (int i = 0; i <= r.x; ++i)
            {
                const unsigned int n = unsigned(i) + sx * (unsigned(j) + sy * unsigned(k));
                const unsigned int step[3] = {1u, sx, sx * sy};
                const bool more[3] = {i < r.x, j < r.y, k < r.z};
                for (int a = 0; a < 3; ++a)
                    if (more[a])
                    {
                        lines.push_back(n);
                        lines.push_back(n + step[a]);
                    }
            }
}

void setColor(osg::Geometry& g, const osg::Vec4& color)
{
    osg::Vec4Array* c = static_cast<osg::Vec4Array*>(g.getColorArray());
    (*c)[0] = color;
    c->dirty();
}

void finish(osg::Geometry& g)
{
    g.getVertexArray()->dirty();
    g.getPrimitiveSet(0)->dirty();
    if (g.getColorArray())
        g.getColorArray()->dirty();
    g.dirtyBound();
}

} // namespace

void LatticeCage::rebuild(const osg::NodePath& above, const osg::Matrixd& toCage)
{
    _pathAbove = above;
    _world.clear();
    osg::ref_ptr<DeformationNode> node;
    _node.lock(node);
    if (node)
        for (const math::Vec3& p : node->getControlGrid().points())
            _world.push_back(mapToWorld(above, toOsg(p)));

    osg::Vec3Array* v = static_cast<osg::Vec3Array*>(_edges->getVertexArray());
    osg::DrawElementsUInt* lines = static_cast<osg::DrawElementsUInt*>(_edges->getPrimitiveSet(0));
    v->clear();
    lines->clear();
    for (const osg::Vec3d& w : _world)
        v->push_back(osg::Vec3(w * toCage));
    if (node)
        latticeEdges(node->getControlGrid().resolution(), *lines);
    setColor(*_edges, _edgeColor);
    finish(*_edges);

    rebuildPoints(toCage);
    rebuildRest(toCage);

    osg::StateSet* ss = getOrCreateStateSet();
    ss->setAttribute(new osg::Point(_pointSize));
    if (_onTop)
    {
        ss->setAttribute(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
        ss->setRenderBinDetails(1000, "RenderBin");
        // The points over the lines that meet them.
        _points->getOrCreateStateSet()->setRenderBinDetails(1001, "RenderBin");
    }
    else
    {
        ss->removeAttribute(osg::StateAttribute::DEPTH);
        ss->setRenderBinToInherit();
        _points->getOrCreateStateSet()->setRenderBinToInherit();
    }
    dirtyBound();
}

void LatticeCage::rebuildPoints(const osg::Matrixd& toCage)
{
    osg::Vec3Array* v = static_cast<osg::Vec3Array*>(_points->getVertexArray());
    osg::Vec4Array* c = static_cast<osg::Vec4Array*>(_points->getColorArray());
    osg::DrawElementsUInt* prim = static_cast<osg::DrawElementsUInt*>(_points->getPrimitiveSet(0));
    v->clear();
    c->clear();
    prim->clear();
    osg::BoundingBoxd box;
    for (const osg::Vec3d& w : _world)
        box.expandBy(w);
    const double size = _boxSize > 0.0 ? _boxSize : 0.02 * (box.valid() ? box.radius() * 2.0 : 1.0);
    prim->setMode(_pointStyle == BOXES ? GL_TRIANGLES : GL_POINTS);
    static const unsigned int faces[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                           2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    for (std::size_t n = 0; n < _world.size(); ++n)
    {
        const osg::Vec4 color = _selection.count(unsigned(n)) ? _selectedColor : _pointColor;
        if (_pointStyle == POINTS)
        {
            prim->push_back(unsigned(v->size()));
            v->push_back(osg::Vec3(_world[n] * toCage));
            c->push_back(color);
            continue;
        }
        const unsigned int base = unsigned(v->size());
        for (unsigned int corner = 0; corner < 8; ++corner)
        {
            const osg::Vec3d offset((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5,
                                    (corner & 4) ? 0.5 : -0.5);
            v->push_back(osg::Vec3((_world[n] + offset * size) * toCage));
            c->push_back(color);
        }
        for (unsigned int f : faces)
            prim->push_back(base + f);
    }
    finish(*_points);
}

void LatticeCage::rebuildRest(const osg::Matrixd& toCage)
{
    osg::Vec3Array* v = static_cast<osg::Vec3Array*>(_rest->getVertexArray());
    osg::DrawElementsUInt* lines = static_cast<osg::DrawElementsUInt*>(_rest->getPrimitiveSet(0));
    v->clear();
    lines->clear();
    osg::ref_ptr<DeformationNode> node;
    if (_showRest && _node.lock(node))
    {
        // At rest the domain is its own image in the parent space.
        const osg::BoundingBoxd d = node->getDomain();
        for (unsigned int corner = 0; corner < 8; ++corner)
            v->push_back(osg::Vec3(mapToWorld(_pathAbove, d.corner(corner)) * toCage));
        latticeEdges(math::IVec3(1, 1, 1), *lines);
    }
    setColor(*_rest, _restColor);
    finish(*_rest);
}

} // namespace osgTrilinear
