// SPDX-License-Identifier: MIT
#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationNode>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LOD>
#include <osg/LightSource>
#include <osg/Notify>
#include <osg/PagedLOD>
#include <osg/observer_ptr>

#include <algorithm>

namespace osgTrilinear
{

namespace
{

// What a baked subtree's normals follow: the method, and for NO_NORMAL_DEFORMATION the linear
// transforms alone.
struct NormalState
{
    DeformationNode::NormalMethod method = DeformationNode::DIRECT;
    osg::Matrixd linear;
    BakeOrigins* origins = nullptr;
};

// Records where a baked node came from.
osg::ref_ptr<osg::Node> origin(osg::ref_ptr<osg::Node> baked, const osg::Node& original,
                               const NormalState& state)
{
    if (state.origins && baked.get() != &original)
        (*state.origins)[baked.get()] = const_cast<osg::Node*>(&original);
    return baked;
}

// The cofactor matrix applied to n: cof(J) n = det(J) J^-T n, from J's columns.
osg::Vec3d cofactorTimes(const osg::Vec3d columns[3], const osg::Vec3d& n)
{
    return (columns[1] ^ columns[2]) * n.x() + (columns[2] ^ columns[0]) * n.y() +
           (columns[0] ^ columns[1]) * n.z();
}

osg::ref_ptr<osg::Drawable> bakeDrawable(const osg::Drawable& drawable, const PointMap& map,
                                         const NormalState& normals)
{
    const osg::Geometry* source = drawable.asGeometry();
    const osg::Vec3Array* vertices =
        source ? dynamic_cast<const osg::Vec3Array*>(source->getVertexArray()) : nullptr;
    if (!vertices)
    {
        OSG_WARN << "osgTrilinear::bakeDeformations: " << drawable.className() << " \""
                 << drawable.getName() << "\" has no Vec3Array vertices; kept undeformed"
                 << std::endl;
        return const_cast<osg::Drawable*>(&drawable);
    }
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry(*source, osg::CopyOp::DEEP_COPY_ARRAYS);
    osg::Vec3Array* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
    osg::Vec3Array* n = dynamic_cast<osg::Vec3Array*>(g->getNormalArray());
    const bool perVertexNormals =
        n && n->getBinding() == osg::Array::BIND_PER_VERTEX && n->size() == v->size();
    // Central differences a small fraction of the drawable's size apart.
    const double h = 1e-5 * std::max(1e-6, double(source->getBound().radius()));
    for (std::size_t i = 0; i < v->size(); ++i)
    {
        const osg::Vec3d x((*v)[i]);
        if (perVertexNormals)
        {
            const osg::Vec3d normal((*n)[i]);
            osg::Vec3d columns[3];
            if (normals.method == DeformationNode::NO_NORMAL_DEFORMATION)
                for (int a = 0; a < 3; ++a)
                    columns[a] = osg::Vec3d(normals.linear(a, 0), normals.linear(a, 1),
                                            normals.linear(a, 2));
            else
                for (int a = 0; a < 3; ++a)
                {
                    osg::Vec3d dx;
                    dx[a] = h;
                    columns[a] = (map(x + dx) - map(x - dx)) / (2.0 * h);
                }
            osg::Vec3d result =
                normals.method == DeformationNode::DIRECT
                    ? columns[0] * normal.x() + columns[1] * normal.y() + columns[2] * normal.z()
                    : cofactorTimes(columns, normal);
            if (result.normalize() > 0.0)
                (*n)[i] = osg::Vec3(result);
        }
        (*v)[i] = osg::Vec3(map(x));
    }
    v->dirty();
    if (n)
        n->dirty();
    g->dirtyBound();
    return g;
}

osg::ref_ptr<osg::Node> bakeNode(const osg::Node& node, const PointMap& map,
                                 const NormalState& normals);

// The copy of a PagedLOD: culled in place of the original, it is the one that requests the
// children not loaded yet, and the DatabasePager merges what it loaded into it (in the update
// traversal). The loaded child goes to the original instead: kept in the copy it would be drawn
// undeformed; in the original it changes the subgraph, which is baked again with it. A child
// the original already has (another path's copy loaded it first), or whose original is gone, is
// dropped: the copy is out of date and replaced at its next cull.
class PagedCopy : public osg::PagedLOD
{
public:
    explicit PagedCopy(const osg::PagedLOD& original)
        : osg::PagedLOD(original, osg::CopyOp::SHALLOW_COPY),
          _original(const_cast<osg::PagedLOD*>(&original))
    {
    }

    bool addChild(osg::Node* child) override
    {
        osg::ref_ptr<osg::PagedLOD> original;
        if (!_original.lock(original) || original->getNumChildren() != getNumChildren())
            return false;
        return original->addChild(child);
    }

protected:
    ~PagedCopy() override = default;

    osg::observer_ptr<osg::PagedLOD> _original;
};

void bakeChildren(const osg::Group& from, osg::Group& to, const PointMap& map,
                  const NormalState& normals)
{
    for (unsigned int i = 0; i < from.getNumChildren(); ++i)
        to.addChild(bakeNode(*from.getChild(i), map, normals).get());
}

// A plain group carrying the node's name, masks and StateSet (shared).
osg::ref_ptr<osg::Group> groupLike(const osg::Node& node)
{
    osg::ref_ptr<osg::Group> g = new osg::Group;
    g->setName(node.getName());
    g->setNodeMask(node.getNodeMask());
    g->setStateSet(const_cast<osg::StateSet*>(node.getStateSet()));
    return g;
}

osg::ref_ptr<osg::Node> bakeNode(const osg::Node& node, const PointMap& map,
                                 const NormalState& normals)
{
    if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(&node))
    {
        osg::ref_ptr<osg::Group> g = groupLike(node);
        osg::ref_ptr<const DeformationNode> keep = d;
        NormalState below = normals;
        if (d->getNormalMethod() != DeformationNode::INHERIT_NORMAL_METHOD)
            below.method = d->getNormalMethod();
        if (d->isLinear())
            below.linear = d->getLinearMatrix() * normals.linear;
        bakeChildren(
            *d, *g, [map, keep](const osg::Vec3d& x) { return map(keep->deform(x)); }, below);
        return g;
    }
    if (const osg::Transform* t = node.asTransform())
    {
        osg::Matrixd m;
        t->computeLocalToWorldMatrix(m, nullptr);
        osg::ref_ptr<osg::Group> g = groupLike(node);
        NormalState below = normals;
        below.linear = m * normals.linear;
        bakeChildren(
            *t, *g, [map, m](const osg::Vec3d& x) { return map(x * m); }, below);
        return g;
    }
    if (const osg::LightSource* source = dynamic_cast<const osg::LightSource*>(&node))
        if (source->getLight() && source->getReferenceFrame() == osg::LightSource::RELATIVE_RF)
        {
            // The light goes where the deformation puts it: its position mapped, its direction by
            // the Jacobian there (at the frame's origin for a directional light).
            osg::ref_ptr<osg::LightSource> ls =
                static_cast<osg::LightSource*>(source->clone(osg::CopyOp::SHALLOW_COPY));
            ls->removeChildren(0, ls->getNumChildren());
            osg::ref_ptr<osg::Light> light = new osg::Light(*source->getLight());
            const osg::Vec4& p = light->getPosition();
            const osg::Vec3d at =
                p.w() != 0.0f ? osg::Vec3d(p.x(), p.y(), p.z()) / p.w() : osg::Vec3d();
            const double h = 1e-4 * std::max(1.0, at.length());
            osg::Vec3d columns[3];
            for (int a = 0; a < 3; ++a)
            {
                osg::Vec3d dx;
                dx[a] = h;
                columns[a] = (map(at + dx) - map(at - dx)) / (2.0 * h);
            }
            const auto times = [&columns](const osg::Vec3d& v)
            { return columns[0] * v.x() + columns[1] * v.y() + columns[2] * v.z(); };
            if (p.w() != 0.0f)
                light->setPosition(osg::Vec4(osg::Vec3(map(at)), 1.0f));
            else
            {
                osg::Vec3d d = times(osg::Vec3d(p.x(), p.y(), p.z()));
                d.normalize();
                light->setPosition(osg::Vec4(osg::Vec3(d), 0.0f));
            }
            light->setDirection(osg::Vec3(times(osg::Vec3d(light->getDirection()))));
            ls->setLight(light.get());
            bakeChildren(*source, *ls, map, normals);
            return ls;
        }
    if (const osg::Geode* geode = node.asGeode())
    {
        osg::ref_ptr<osg::Geode> g = new osg::Geode(*geode, osg::CopyOp::SHALLOW_COPY);
        g->removeDrawables(0, g->getNumDrawables());
        for (unsigned int i = 0; i < geode->getNumDrawables(); ++i)
            g->addDrawable(static_cast<osg::Drawable*>(
                origin(bakeDrawable(*geode->getDrawable(i), map, normals).get(),
                       *geode->getDrawable(i), normals)
                    .get()));
        return g;
    }
    if (const osg::Group* group = node.asGroup())
    {
        // Keeps the group's kind (Switch, LOD, ...) and settings; only the children change.
        // Replaced in place: removing and adding them again would reset a Switch's values and an
        // LOD's ranges to their defaults (every child on, ranges from 0).
        const osg::PagedLOD* paged = dynamic_cast<const osg::PagedLOD*>(group);
        osg::ref_ptr<osg::Group> g =
            paged ? new PagedCopy(*paged)
                  : static_cast<osg::Group*>(group->clone(osg::CopyOp::SHALLOW_COPY));
        for (unsigned int i = 0; i < group->getNumChildren(); ++i)
            g->setChild(i, bakeNode(*group->getChild(i), map, normals).get());
        // A LOD chooses by the distance of its deformed centre (as the GPU path does).
        if (osg::LOD* lod = dynamic_cast<osg::LOD*>(g.get()))
            lod->setCenter(
                osg::Vec3(map(osg::Vec3d(static_cast<const osg::LOD*>(group)->getCenter()))));
        return g;
    }
    if (const osg::Drawable* drawable = node.asDrawable())
        return origin(bakeDrawable(*drawable, map, normals).get(), *drawable, normals);
    return const_cast<osg::Node*>(&node);
}

} // namespace

osg::ref_ptr<osg::Node> bakeDeformations(const osg::Node& node, const PointMap& map,
                                         DeformationNode::NormalMethod method, BakeOrigins* origins)
{
    NormalState normals;
    normals.origins = origins;
    if (method != DeformationNode::INHERIT_NORMAL_METHOD)
        normals.method = method;
    return bakeNode(node, map, normals);
}

osg::ref_ptr<osg::Node> bakeDeformations(const osg::Node& node)
{
    return bakeDeformations(node, [](const osg::Vec3d& x) { return x; });
}

} // namespace osgTrilinear
