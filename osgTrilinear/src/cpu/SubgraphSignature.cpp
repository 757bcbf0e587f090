#include "cpu/SubgraphSignature.h"

#include <osgTrilinear/DeformationNode>

#include <osg/Geometry>
#include <osg/Switch>

#include <cstring>

namespace osgTrilinear
{

namespace
{

// What a subgraph's CPU-deformed copy depends on: its structure, matrices, deformation
// revisions, switch values and vertex arrays.
class SignatureVisitor : public osg::NodeVisitor
{
public:
    SignatureVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    std::size_t hash = 1469598103934665603ull;

    void mix(std::size_t v) { hash = (hash ^ v) * 1099511628211ull; }
    void mix(double d)
    {
        std::size_t v = 0;
        std::memcpy(&v, &d, sizeof(v) < sizeof(d) ? sizeof(v) : sizeof(d));
        mix(v);
    }

    void apply(osg::Node& node) override
    {
        mix(reinterpret_cast<std::size_t>(&node));
        mix(std::size_t(node.getNodeMask()));
        traverse(node);
    }

    void apply(osg::Group& group) override
    {
        mix(std::size_t(group.getNumChildren()));
        apply(static_cast<osg::Node&>(group));
    }

    void apply(osg::Switch& node) override
    {
        for (bool on : node.getValueList())
            mix(std::size_t(on));
        apply(static_cast<osg::Group&>(node));
    }

    void apply(osg::Transform& transform) override
    {
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(&transform))
            mix(std::size_t(d->getRevision()));
        else
        {
            osg::Matrixd m;
            transform.computeLocalToWorldMatrix(m, this);
            for (int i = 0; i < 16; ++i)
                mix(m.ptr()[i]);
        }
        apply(static_cast<osg::Group&>(transform));
    }

    void apply(osg::Drawable& drawable) override
    {
        mix(reinterpret_cast<std::size_t>(&drawable));
        if (const osg::Geometry* g = drawable.asGeometry())
            if (const osg::Array* v = g->getVertexArray())
            {
                mix(reinterpret_cast<std::size_t>(v));
                mix(std::size_t(v->getModifiedCount()));
                mix(std::size_t(v->getNumElements()));
            }
    }
};

} // namespace

std::size_t subgraphSignature(const DeformationNode& node)
{
    SignatureVisitor signature;
    signature.mix(std::size_t(node.getRevision()));
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        const_cast<osg::Node*>(node.getChild(i))->accept(signature);
    return signature.hash;
}

} // namespace osgTrilinear
