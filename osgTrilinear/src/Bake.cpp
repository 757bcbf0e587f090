#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationNode>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Notify>

namespace osgTrilinear
{

namespace
{

osg::ref_ptr<osg::Drawable> bakeDrawable(const osg::Drawable& drawable, const PointMap& map)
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
            osg::Vec3d jn;
            for (int a = 0; a < 3; ++a)
            {
                osg::Vec3d dx;
                dx[a] = h;
                jn += (map(x + dx) - map(x - dx)) * (normal[a] / (2.0 * h));
            }
            if (jn.normalize() > 0.0)
                (*n)[i] = osg::Vec3(jn);
        }
        (*v)[i] = osg::Vec3(map(x));
    }
    v->dirty();
    if (n)
        n->dirty();
    g->dirtyBound();
    return g;
}

osg::ref_ptr<osg::Node> bakeNode(const osg::Node& node, const PointMap& map);

void bakeChildren(const osg::Group& from, osg::Group& to, const PointMap& map)
{
    for (unsigned int i = 0; i < from.getNumChildren(); ++i)
        to.addChild(bakeNode(*from.getChild(i), map).get());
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

osg::ref_ptr<osg::Node> bakeNode(const osg::Node& node, const PointMap& map)
{
    if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(&node))
    {
        osg::ref_ptr<osg::Group> g = groupLike(node);
        osg::ref_ptr<const DeformationNode> keep = d;
        bakeChildren(*d, *g, [map, keep](const osg::Vec3d& x) { return map(keep->deform(x)); });
        return g;
    }
    if (const osg::Transform* t = node.asTransform())
    {
        osg::Matrixd m;
        t->computeLocalToWorldMatrix(m, nullptr);
        osg::ref_ptr<osg::Group> g = groupLike(node);
        bakeChildren(*t, *g, [map, m](const osg::Vec3d& x) { return map(x * m); });
        return g;
    }
    if (const osg::Geode* geode = node.asGeode())
    {
        osg::ref_ptr<osg::Geode> g = new osg::Geode(*geode, osg::CopyOp::SHALLOW_COPY);
        g->removeDrawables(0, g->getNumDrawables());
        for (unsigned int i = 0; i < geode->getNumDrawables(); ++i)
            g->addDrawable(bakeDrawable(*geode->getDrawable(i), map).get());
        return g;
    }
    if (const osg::Group* group = node.asGroup())
    {
        // Keeps the group's kind (Switch, LOD, ...) and settings; only the children change.
        osg::ref_ptr<osg::Group> g =
            static_cast<osg::Group*>(group->clone(osg::CopyOp::SHALLOW_COPY));
        g->removeChildren(0, g->getNumChildren());
        bakeChildren(*group, *g, map);
        return g;
    }
    if (const osg::Drawable* drawable = node.asDrawable())
        return bakeDrawable(*drawable, map);
    return const_cast<osg::Node*>(&node);
}

} // namespace

osg::ref_ptr<osg::Node> bakeDeformations(const osg::Node& node, const PointMap& map)
{
    return bakeNode(node, map);
}

osg::ref_ptr<osg::Node> bakeDeformations(const osg::Node& node)
{
    return bakeNode(node, [](const osg::Vec3d& x) { return x; });
}

} // namespace osgTrilinear
