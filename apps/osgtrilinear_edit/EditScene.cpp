// SPDX-License-Identifier: MIT
#include "EditScene.h"

#include <osgTrilinear/Bake>
#include <osgTrilinear/math/DeformSpec>

#include <osgDB/ObjectWrapper>
#include <osgDB/ReadFile>
#include <osgDB/Registry>
#include <osgDB/WriteFile>

#include <sstream>

namespace edit
{

using osgTrilinear::DeformationNode;

osg::ref_ptr<osg::Node> loadModel(const std::string& file, std::string& error)
{
    // Through the Registry, which does not print: the reason goes into the editor's one line.
    osgDB::ReaderWriter::ReadResult result = osgDB::Registry::instance()->readNode(file, nullptr);
    if (result.validNode())
        return result.getNode();
    error = "could not read '" + file + "'";
    if (!result.message().empty())
        error += ": " + result.message();
    else if (result.status() == osgDB::ReaderWriter::ReadResult::FILE_NOT_FOUND)
        error += ": file not found";
    else if (result.status() == osgDB::ReaderWriter::ReadResult::FILE_NOT_HANDLED)
        error += ": no plugin reads it";
    return nullptr;
}

osg::ref_ptr<osgTrilinear::DeformationGrid> wrapModel(osg::Node* model, const std::string& kind,
                                                      const osg::Vec3i& res, std::string& error)
{
    namespace math = osgTrilinear::math;
    const osg::BoundingBoxd b = osgTrilinear::computeDomain(*model);
    if (!b.valid())
    {
        error = "the model has no geometry to put a lattice around";
        return nullptr;
    }
    const math::Box domain(math::Vec3(b.xMin(), b.yMin(), b.zMin()),
                           math::Vec3(b.xMax(), b.yMax(), b.zMax()));
    math::IVec3 r(res.x(), res.y(), res.z());
    math::Grid grid;
    math::Status s;
    if (kind.empty())
        s = math::Grid::create(r, domain, grid);
    else
    {
        osgTrilinear::math::deform::Spec spec;
        s = osgTrilinear::math::deform::parse("model." + kind, spec);
        if (s && r == math::IVec3(0))
            r = osgTrilinear::math::deform::defaultResolution(spec);
        if (s)
            s = osgTrilinear::math::deform::makeGrid(spec, domain, r, grid);
    }
    if (!s)
    {
        error = s.message();
        return nullptr;
    }
    osg::ref_ptr<osgTrilinear::DeformationGrid> node = new osgTrilinear::DeformationGrid;
    node->setGrid(grid);
    node->setName(kind.empty() ? "lattice" : kind);
    node->addChild(model);
    return node;
}

namespace
{

class FindDeformations : public osg::NodeVisitor
{
public:
    FindDeformations() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
    void apply(osg::Transform& t) override
    {
        if (DeformationNode* d = dynamic_cast<DeformationNode*>(&t))
            found.push_back(d);
        traverse(t);
    }
    std::vector<DeformationNode*> found;
};

} // namespace

std::vector<DeformationNode*> findDeformations(osg::Node* node)
{
    FindDeformations f;
    node->accept(f);
    return f.found;
}

osg::ref_ptr<osg::Group> makeCages(const std::vector<DeformationNode*>& nodes,
                                   std::vector<osgTrilinear::LatticeCage*>& cages)
{
    osg::ref_ptr<osg::Group> group = new osg::Group;
    group->setName("cages");
    for (DeformationNode* node : nodes)
    {
        osg::ref_ptr<osgTrilinear::LatticeCage> cage = new osgTrilinear::LatticeCage(node);
        cage->setShowRestDomain(true);
        cages.push_back(cage.get());
        group->addChild(cage.get());
    }
    return group;
}

std::string describe(const std::vector<DeformationNode*>& nodes)
{
    std::ostringstream out;
    out << nodes.size() << " deformation node(s)\n";
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
        const osgTrilinear::math::Grid& g = nodes[n]->getGrid();
        const osg::BoundingBoxd d = nodes[n]->getDomain();
        out << "  [" << n << "] " << nodes[n]->className() << " '" << nodes[n]->getName()
            << "': " << g.resolution().x << "x" << g.resolution().y << "x" << g.resolution().z
            << " cells, " << g.pointCount() << " control points, "
            << (nodes[n]->isLinear() ? "linear" : "non-linear") << ", " << g.foldedCells().size()
            << " folded cell(s), domain (" << d.xMin() << " " << d.yMin() << " " << d.zMin()
            << ")-(" << d.xMax() << " " << d.yMax() << " " << d.zMax() << ")\n";
    }
    return out.str();
}

bool saveScene(const osg::Node& scene, const std::string& file, std::string& error)
{
    const std::vector<DeformationNode*> nodes = findDeformations(const_cast<osg::Node*>(&scene));
    osgDB::ObjectWrapperManager* wrappers = osgDB::Registry::instance()->getObjectWrapperManager();
    for (DeformationNode* node : nodes)
    {
        const std::string name = std::string(node->libraryName()) + "::" + node->className();
        if (!wrappers->findWrapper(name))
        {
            error = "no serializer for " + name +
                    " (plugin osgdb_serializers_osgtrilinear not found; set OSG_LIBRARY_PATH)";
            return false;
        }
    }
    if (!osgDB::writeNodeFile(scene, file))
    {
        error = "could not write '" + file + "'";
        return false;
    }
    return true;
}

bool bakeScene(const osg::Node& scene, const std::string& file, std::string& error)
{
    osg::ref_ptr<osg::Node> baked = osgTrilinear::bakeDeformations(scene);
    if (!baked || !osgDB::writeNodeFile(*baked, file))
    {
        error = "could not write the baked scene to '" + file + "'";
        return false;
    }
    return true;
}

} // namespace edit
