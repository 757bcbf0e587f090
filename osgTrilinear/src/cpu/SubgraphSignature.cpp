// SPDX-License-Identifier: MIT
#include "cpu/SubgraphSignature.h"

#include <osgTrilinear/DeformationNode>

#include "Fnv1a.h"

#include <osg/Geometry>
#include <osg/LOD>
#include <osg/Switch>

#include <cstring>

namespace osgTrilinear
{

namespace
{

// What a subgraph's CPU-deformed copy depends on: its structure, matrices, deformation
// revisions, switch values, LOD ranges and vertex arrays.
class SubgraphSignatureVisitor : public osg::NodeVisitor
{
public:
    SubgraphSignatureVisitor() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}

    Fnv1a hash;

    void mix(std::size_t v) { hash.mix(v); }
    void mix(double d) { hash.mixBits(d); }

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

    void apply(osg::LOD& node) override
    {
        // The copy keeps the LOD's choice: a range changed is a new copy.
        mix(std::size_t(node.getRangeMode()));
        mix(std::size_t(node.getCenterMode()));
        for (const osg::LOD::MinMaxPair& range : node.getRangeList())
        {
            mix(double(range.first));
            mix(double(range.second));
        }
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
    SubgraphSignatureVisitor signature;
    signature.mix(std::size_t(node.getRevision()));
    for (unsigned int i = 0; i < node.getNumChildren(); ++i)
        const_cast<osg::Node*>(node.getChild(i))->accept(signature);
    return std::size_t(signature.hash.value);
}

} // namespace osgTrilinear
