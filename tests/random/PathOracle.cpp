// SPDX-License-Identifier: MIT
#include "PathOracle.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>
#include <osgTrilinear/math/Grid>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LOD>
#include <osg/MatrixTransform>
#include <osg/PagedLOD>
#include <osg/Switch>
#include <osgDB/ReadFile>

#include <glm/matrix.hpp>

#include <algorithm>
#include <vector>

namespace randomgraph
{

using osgTrilinear::Attachment;
using osgTrilinear::DeformationNode;
using osgTrilinear::UpdateAttachment;
namespace m = osgTrilinear::math;

namespace
{

struct PathWalker
{
    DeformationNode::NormalMethod method;
    OracleGraph out;
    std::vector<osg::Node*> path;                // root side first, the geode last
    std::vector<osg::ref_ptr<osg::Node>> loaded; // PagedLOD children read while walking

    // One node's map of a point and of a normal at it (the normal first: it needs the point
    // before the map). normalMatrix: the node is a linear part of the path that OSG's matrix
    // stack carries, whose normals follow OSG's normal matrix, the inverse transpose (the nodes
    // above the outermost non-linear deformation and below the innermost one, and every node of
    // a path without one: DESIGN.md section 1, a linear deformation has osg::Transform's
    // semantics; ARCHITECTURE.md, "What else the nodes do"). The others are the deformation's
    // Jacobian by the path's normal method: J n for DIRECT, cof(J) n for TANGENT_SPACE.
    void mapThrough(const osg::Node* n, bool normalMatrix, osg::Vec3d& x, osg::Vec3d& normal) const
    {
        m::Mat3 j(1.0);
        const m::Vec3 q(x.x(), x.y(), x.z());
        m::Vec3 p = q;
        if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(n))
        {
            const m::Grid& g = d->getGrid();
            j = g.jacobian(q);
            p = g.evaluate(q);
        }
        else if (const osg::MatrixTransform* mt = dynamic_cast<const osg::MatrixTransform*>(n))
        {
            // OSG's row vectors: x' = x M, so column r of the Jacobian (d x' / d x_r) is row r
            // of M.
            const osg::Matrixd& mm = mt->getMatrix();
            for (int r = 0; r < 3; ++r)
                j[r] = m::Vec3(mm(r, 0), mm(r, 1), mm(r, 2));
            const osg::Vec3d y = x * mm;
            p = m::Vec3(y.x(), y.y(), y.z());
        }
        else
            return;
        const bool cofactor = normalMatrix || method == DeformationNode::TANGENT_SPACE;
        const m::Mat3 a = cofactor ? glm::determinant(j) * glm::inverse(glm::transpose(j)) : j;
        const m::Vec3 nn = a * m::Vec3(normal.x(), normal.y(), normal.z());
        normal = osg::Vec3d(nn.x, nn.y, nn.z);
        normal.normalize();
        x = osg::Vec3d(p.x, p.y, p.z);
    }

    static bool isNonLinear(const osg::Node* n)
    {
        const DeformationNode* d = dynamic_cast<const DeformationNode*>(n);
        return d && !d->isLinear();
    }

    osg::ref_ptr<osg::Geometry> deformedCopy(const osg::Geometry& g) const
    {
        osg::ref_ptr<osg::Geometry> copy = new osg::Geometry(g, osg::CopyOp::DEEP_COPY_ARRAYS);
        osg::Vec3Array* v = dynamic_cast<osg::Vec3Array*>(copy->getVertexArray());
        osg::Vec3Array* n = dynamic_cast<osg::Vec3Array*>(copy->getNormalArray());
        if (!v)
            return copy;
        // The outermost and innermost non-linear deformations of the path (none: -1, -1).
        int outer = -1, inner = -1;
        for (int i = 0; i < int(path.size()); ++i)
            if (isNonLinear(path[i]))
            {
                outer = outer < 0 ? i : outer;
                inner = i;
            }
        for (std::size_t i = 0; i < v->size(); ++i)
        {
            osg::Vec3d x((*v)[i]);
            osg::Vec3d normal = n && i < n->size() ? osg::Vec3d((*n)[i]) : osg::Vec3d(0, 0, 1);
            for (int k = int(path.size()) - 1; k >= 0; --k)
                mapThrough(path[k], !(k >= outer && k <= inner), x, normal);
            (*v)[i] = osg::Vec3(x);
            if (n && i < n->size())
                (*n)[i] = osg::Vec3(normal);
        }
        v->dirty();
        if (n)
            n->dirty();
        copy->dirtyBound();
        return copy;
    }

    void emit(const osg::Geode& geode)
    {
        // The path's StateSets on a chain of plain groups (the geode's on the copy of it), its
        // node masks and-ed on the top one (shadow casting).
        osg::ref_ptr<osg::Group> top = new osg::Group;
        osg::Node::NodeMask mask = ~0u;
        for (const osg::Node* n : path)
            mask &= n->getNodeMask();
        top->setNodeMask(mask);
        osg::Group* at = top.get();
        int nonLinear = 0;
        for (std::size_t i = 0; i + 1 < path.size(); ++i)
        {
            if (const DeformationNode* d = dynamic_cast<const DeformationNode*>(path[i]))
                nonLinear += d->isLinear() ? 0 : 1;
            osg::ref_ptr<osg::Group> g = new osg::Group;
            g->setStateSet(const_cast<osg::StateSet*>(path[i]->getStateSet()));
            at->addChild(g.get());
            at = g.get();
        }
        osg::ref_ptr<osg::Geode> copy = new osg::Geode;
        copy->setStateSet(const_cast<osg::StateSet*>(geode.getStateSet()));
        for (unsigned int i = 0; i < geode.getNumDrawables(); ++i)
            if (const osg::Geometry* g = geode.getDrawable(i)->asGeometry())
                copy->addDrawable(deformedCopy(*g).get());
        at->addChild(copy.get());
        out.root->addChild(top.get());
        ++out.paths;
        out.deformedPaths += nonLinear > 0;
        out.nestedPaths += nonLinear > 1;
        out.attachedPaths += std::any_of(path.begin(), path.end(),
                                         [](const osg::Node* n)
                                         { return dynamic_cast<const Attachment*>(n) != nullptr; });
        out.pagedPaths += std::any_of(path.begin(), path.end(),
                                      [](const osg::Node* n)
                                      { return dynamic_cast<const osg::PagedLOD*>(n) != nullptr; });
        out.twistedPaths += std::any_of(path.begin(), path.end(),
                                        [](const osg::Node* n)
                                        { return n->getName().rfind("TwistGrid#", 0) == 0; });
        out.controlledPaths += std::any_of(
            path.begin(), path.end(),
            [](const osg::Node* n)
            {
                const DeformationNode* d = dynamic_cast<const DeformationNode*>(n);
                const osgTrilinear::DeformationGrid* g =
                    dynamic_cast<const osgTrilinear::DeformationGrid*>(n);
                return (d && d->getStrength() < 1.0) ||
                       (g && g->getInterpolation() != osgTrilinear::DeformationGrid::TRILINEAR &&
                        g->getBorderRule() != osgTrilinear::DeformationGrid::LINEAR);
            });
        out.morphedPaths += std::any_of(
            path.begin(), path.end(),
            [](const osg::Node* n)
            { return dynamic_cast<const UpdateAttachment*>(n->getUpdateCallback()) != nullptr; });
    }

    void walk(osg::Node* n)
    {
        path.push_back(n);
        if (const osg::Geode* geode = n->asGeode())
            emit(*geode);
        else if (osg::PagedLOD* paged = dynamic_cast<osg::PagedLOD*>(n))
        {
            // The pager's children read directly from their files (the oracle's copy of the
            // graph has no pager); all of the generator's ranges start at 0.
            for (unsigned int i = 0; i < paged->getNumFileNames(); ++i)
            {
                if (i < paged->getNumChildren())
                    walk(paged->getChild(i));
                else if (!paged->getFileName(i).empty())
                    if (osg::ref_ptr<osg::Node> child = osgDB::readRefNodeFile(
                            paged->getDatabasePath() + paged->getFileName(i)))
                    {
                        loaded.push_back(child);
                        walk(child.get());
                    }
            }
        }
        else if (osg::Group* g = n->asGroup())
        {
            const osg::Switch* s = dynamic_cast<const osg::Switch*>(g);
            const osg::LOD* lod = dynamic_cast<const osg::LOD*>(g);
            for (unsigned int i = 0; i < g->getNumChildren(); ++i)
                if ((!s || s->getValue(i)) && (!lod || lod->getMinRange(i) <= 0.0f))
                    walk(g->getChild(i));
        }
        path.pop_back();
    }
};

} // namespace

OracleGraph buildPathOracle(osg::Node* root, DeformationNode::NormalMethod method)
{
    PathWalker w{method, OracleGraph(), {}, {}};
    w.out.root = new osg::Group;
    if (root)
        w.walk(root);
    return w.out;
}

} // namespace randomgraph
