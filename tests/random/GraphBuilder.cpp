// SPDX-License-Identifier: MIT
#include "GraphBuilder.h"

#include <support/TestScenes.h>

#include <FigureScene.h>
#include <attachment/AttachmentTestUtil.h>

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/TrilinearTransform>
#include <osgTrilinear/attachment/AnchorPlacement>
#include <osgTrilinear/attachment/Attachment>
#include <osgTrilinear/attachment/UpdateAttachment>
#include <osgTrilinear/math/Grid>

#include <osg/CullFace>
#include <osg/Geode>
#include <osg/LOD>
#include <osg/LightModel>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/PagedLOD>
#include <osg/ShadeModel>
#include <osg/Switch>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <random>
#include <unistd.h>

namespace randomgraph
{

using namespace osgTrilinear;
namespace m = osgTrilinear::math;

namespace
{

// An LOD child is either in range at any distance the camera has, or never.
const float Always = 1e9f, NeverFrom = 1e8f;

double real(std::mt19937& rng, double lo, double hi)
{
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}

osg::Vec3d unitVector(std::mt19937& rng)
{
    osg::Vec3d v(real(rng, -1, 1), real(rng, -1, 1), real(rng, -1, 1));
    return v.length() < 1e-3 ? osg::Vec3d(0, 0, 1) : v / v.length();
}

// A rotation with a uniform scale in [0.75, 1] and a translation that keeps the content ball
// inside itself (OSG's row-vector convention).
osg::Matrixd conformal(std::mt19937& rng)
{
    const double s = real(rng, 0.85, 1.0);
    const osg::Vec3d t = unitVector(rng) * real(rng, 0.0, (1.0 - s) * ContentRadius);
    return osg::Matrixd::scale(s, s, s) *
           osg::Matrixd::rotate(real(rng, -3.1, 3.1), unitVector(rng)) * osg::Matrixd::translate(t);
}

// The smooth deformation of a shape seed (see GraphBuilder.h for its bound).
m::Function shapeFunction(std::uint32_t seed)
{
    std::mt19937 rng(seed);
    const osg::Matrixd r = osg::Matrixd::rotate(real(rng, -0.6, 0.6), unitVector(rng));
    const osg::Vec3d t = unitVector(rng) * real(rng, 0.0, 0.03);
    const double amp = real(rng, 0.02, 0.04), k = real(rng, 1.5, 3.0);
    const double p0 = real(rng, 0, 6.3), p1 = real(rng, 0, 6.3), p2 = real(rng, 0, 6.3);
    return [=](const m::Vec3& q)
    {
        const osg::Vec3d x = osg::Matrixd::transform3x3(osg::Vec3d(q.x, q.y, q.z), r) * 0.8 + t;
        return m::Vec3(x.x() + amp * std::sin(k * q.y + p0), x.y() + amp * std::sin(k * q.z + p1),
                       x.z() + amp * std::sin(k * q.x + p2));
    };
}

// The twist of a shape seed: 0.8 times a turn about one of the domain's axes by 2.2 to 3.1
// radians (either way) plus up to 0.25 radians per unit along that axis. A turn about an axis
// through the origin keeps every distance to the origin, so the content stays inside 0.8 times
// the ball; the map is linear across the axis, so the grid's interpolation departs from it only
// along the axis, where a cell turns by at most 0.6 radians (a chord inside the arc). Content
// off the axis lands on the far side of it: far from its own undeformed box.
m::Function twistFunction(std::uint32_t seed)
{
    std::mt19937 rng(seed);
    const int axis = int(rng() % 3);
    const double sign = rng() % 2 ? 1.0 : -1.0;
    const double base = sign * real(rng, 2.2, 3.1), rate = real(rng, -0.25, 0.25);
    return [=](const m::Vec3& q)
    {
        const double c[3] = {q.x, q.y, q.z};
        const double a = base + rate * c[axis];
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        double out[3];
        out[axis] = c[axis];
        out[u] = std::cos(a) * c[u] - std::sin(a) * c[v];
        out[v] = std::sin(a) * c[u] + std::cos(a) * c[v];
        return m::Vec3(0.8 * out[0], 0.8 * out[1], 0.8 * out[2]);
    };
}

// A small sphere (radius 0.1) 0.4 off the axis of a twist's seed, on the side the twist turns
// away from, with colours and texture coordinates: a leaf whose deformed box is far from its own.
osg::ref_ptr<osg::Geode> offAxisLeaf(std::uint32_t seed)
{
    std::mt19937 rng(seed);
    const int axis = int(rng() % 3);
    std::mt19937 place(seed ^ 0x27d4eb2du);
    osg::Vec3 c;
    c[(axis + 1) % 3] = 0.4f;
    c[axis] = float(real(place, -0.2, 0.2));
    osg::ref_ptr<osg::Geometry> g = testsupport::makeLatLongSphere(0.1f, 14, 9);
    for (osg::Vec3& p : *static_cast<osg::Vec3Array*>(g->getVertexArray()))
        p += c;
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

osg::BoundingBoxd domainOf(const osg::Vec3d& half)
{
    return osg::BoundingBoxd(-half, half);
}

void cuboidCorners(const osg::BoundingBoxd& d,
                   const std::function<osg::Vec3d(const osg::Vec3d&)>& f, osg::Vec3d corners[8])
{
    for (int i = 0; i < 8; ++i)
        corners[i] = f(osg::Vec3d(i & 1 ? d.xMax() : d.xMin(), i & 2 ? d.yMax() : d.yMin(),
                                  i & 4 ? d.zMax() : d.zMin()));
}

void shapeCuboid(TrilinearTransform& t, NodeKind kind, std::uint32_t seed)
{
    osg::Vec3d corners[8];
    std::mt19937 rng(seed);
    if (kind == NodeKind::LinearCuboid)
    {
        const osg::Matrixd mat = conformal(rng);
        cuboidCorners(
            t.getDomain(), [&](const osg::Vec3d& p) { return p * mat; }, corners);
    }
    else
    {
        const m::Function f = shapeFunction(seed);
        cuboidCorners(
            t.getDomain(),
            [&](const osg::Vec3d& p)
            {
                const m::Vec3 q = f(m::Vec3(p.x(), p.y(), p.z()));
                return osg::Vec3d(q.x, q.y, q.z);
            },
            corners);
    }
    t.setCorners(corners);
}

void shapeGrid(DeformationGrid& g, NodeKind kind, std::uint32_t seed)
{
    m::Grid grid;
    const m::Grid& current = g.getGrid();
    if (m::Grid::sample(current.resolution(), current.domain(),
                        kind == NodeKind::TwistGrid ? twistFunction(seed) : shapeFunction(seed),
                        current.interpolation(), grid)
            .ok())
        g.setGrid(grid);
}

// The drop-in corpus's vocabulary of state: materials, colour material, a texture on unit 0,
// lighting off, two-sided lighting, a second light (the root's LightSource 1), flat shading,
// face culling. Half of the nodes carry none.
osg::ref_ptr<osg::StateSet> randomStateSet(std::mt19937& rng)
{
    const int which = std::uniform_int_distribution<int>(0, 17)(rng);
    if (which > 8)
        return nullptr;
    osg::ref_ptr<osg::StateSet> ss = new osg::StateSet;
    const osg::Vec4 colour(float(real(rng, 0.2, 1.0)), float(real(rng, 0.2, 1.0)),
                           float(real(rng, 0.2, 1.0)), 1.0f);
    switch (which)
    {
    case 0:
    case 1:
    {
        osg::ref_ptr<osg::Material> mat = new osg::Material;
        mat->setDiffuse(osg::Material::FRONT_AND_BACK, colour);
        mat->setAmbient(osg::Material::FRONT_AND_BACK, colour * 0.3f);
        mat->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.6f, 0.6f, 0.6f, 1.0f));
        mat->setShininess(osg::Material::FRONT_AND_BACK, 24.0f);
        if (which == 1)
            mat->setEmission(osg::Material::FRONT_AND_BACK, colour * 0.25f);
        ss->setAttributeAndModes(mat.get());
        break;
    }
    case 2:
    {
        osg::ref_ptr<osg::Material> mat = new osg::Material;
        mat->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
        ss->setAttributeAndModes(mat.get());
        break;
    }
    case 3:
        ss->setTextureAttributeAndModes(0, testsupport::makeCheckerTexture().get());
        break;
    case 4:
        ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
        break;
    case 5:
    {
        osg::ref_ptr<osg::LightModel> lm = new osg::LightModel;
        lm->setTwoSided(true);
        ss->setAttributeAndModes(lm.get());
        break;
    }
    case 6:
        ss->setMode(GL_LIGHT1, osg::StateAttribute::ON);
        break;
    case 7:
        ss->setAttributeAndModes(new osg::ShadeModel(osg::ShadeModel::FLAT));
        break;
    default:
        ss->setAttributeAndModes(new osg::CullFace(osg::CullFace::BACK));
        break;
    }
    return ss;
}

// A sphere or a square inside the content ball, with colours and texture coordinates.
osg::ref_ptr<osg::Geode> randomGeode(std::mt19937& rng)
{
    osg::ref_ptr<osg::Geometry> g;
    if (std::uniform_int_distribution<int>(0, 3)(rng) == 0)
        g = testsupport::makeFloor(float(real(rng, 0.2, 0.35)), float(real(rng, -0.2, 0.2)), 8);
    else
    {
        const double r = real(rng, 0.15, 0.35);
        const osg::Vec3d c = unitVector(rng) * real(rng, 0.0, 0.55 - r);
        g = testsupport::makeLatLongSphere(float(r), 14, 9);
        osg::Vec3Array* v = static_cast<osg::Vec3Array*>(g->getVertexArray());
        for (osg::Vec3& p : *v)
            p += osg::Vec3(c);
    }
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

bool isDescendant(const osg::Node* of, const osg::Node* candidate)
{
    if (of == candidate)
        return true;
    const osg::Group* g = of->asGroup();
    if (!g)
        return false;
    for (unsigned int i = 0; i < g->getNumChildren(); ++i)
        if (isDescendant(g->getChild(i), candidate))
            return true;
    return false;
}

// The folder of this process's PagedLOD children and the files in it, removed at exit.
struct PagedFiles
{
    std::mutex mutex;
    std::string folder;
    std::vector<std::string> files;

    ~PagedFiles()
    {
        for (const std::string& f : files)
            std::remove(f.c_str());
        if (!folder.empty())
            rmdir(folder.c_str());
    }
};

PagedFiles& pagedFiles()
{
    static PagedFiles files;
    return files;
}

// The file of a PagedLOD's child: a random leaf of the seed, written once (under a temporary
// name, then renamed: a pager never reads half a file). Empty when it cannot be written.
std::string pagedChildFile(std::uint32_t seed)
{
    PagedFiles& p = pagedFiles();
    const std::string& folder = pagedFolder();
    if (folder.empty())
        return "";
    const std::string name = folder + "/paged_" + std::to_string(seed) + ".osgt";
    std::lock_guard<std::mutex> lock(p.mutex);
    if (std::find(p.files.begin(), p.files.end(), name) != p.files.end())
        return name;
    std::mt19937 rng(seed);
    const osg::ref_ptr<osg::Geode> geode = randomGeode(rng);
    const std::string partial = folder + "/paged_" + std::to_string(seed) + "_partial.osgt";
    if (!osgDB::writeNodeFile(*geode, partial) || std::rename(partial.c_str(), name.c_str()) != 0)
    {
        std::remove(partial.c_str());
        return "";
    }
    p.files.push_back(name);
    return name;
}

} // namespace

const std::string& pagedFolder()
{
    PagedFiles& p = pagedFiles();
    std::lock_guard<std::mutex> lock(p.mutex);
    if (p.folder.empty())
    {
        char name[] = "/tmp/osgtrilinear-random-XXXXXX";
        if (const char* dir = mkdtemp(name))
            p.folder = dir;
    }
    return p.folder;
}

GraphBuilder::GraphBuilder() : _root(new osg::Group), _hosts(new osg::Group)
{
    _hosts->setNodeMask(HostMask);
}

void GraphBuilder::updateHostsAndRefresh(unsigned int frame)
{
    attachtest::update(_hosts.get(), frame, 0.0);
    for (const auto& n : _nodes)
        if (Attachment* a = dynamic_cast<Attachment*>(n.second.get()))
            a->refresh();
    for (const auto& i : _info)
        if (i.second.driver.valid())
            if (DeformationGrid* g = dynamic_cast<DeformationGrid*>(node(i.first)))
                i.second.driver->refresh(*g);
}

// A small skinned figure (osgAnimation: three bones bending a tube, software skinning) below
// hosts(), and an attachment of 3 to 5 anchors along its back. The figure stands inside the
// content ball (z from 0 to 0.5, radius 0.08; the grid reaches 0.3 off its back): the
// attachment's own space is the host's (setFollowHostTransforms(false)), so its content stays
// in the ball wherever the attachment sits in the graph.
osg::ref_ptr<osg::Node> GraphBuilder::makeAttachment(std::mt19937& rng, const osg::Vec3d& half,
                                                     Info& info)
{
    figure::Options o;
    o.segments = o.rings = 8;
    o.bones = 3;
    o.radius = 0.08;
    o.height = 0.5;
    o.spheres = 1;
    info.host = std::make_shared<figure::Figure>(figure::makeFigure(o));
    figure::Figure& f = *info.host;
    f.root->removeChild(f.skeleton.get());
    _hosts->addChild(f.skeleton.get());
    f.pose(real(rng, 0.0, 6.0));
    osg::ref_ptr<Attachment> a = new Attachment;
    a->setHost(f.rig.get());
    const std::vector<osg::Vec3d> back = {osg::Vec3d(0.0, -1.5 * o.radius, 0.1 * o.height),
                                          osg::Vec3d(0.0, -1.5 * o.radius, 0.9 * o.height)};
    a->setAnchors(placement::alongPolyline(
        *f.rig, back, unsigned(std::uniform_int_distribution<int>(3, 5)(rng))));
    a->setFollowHostTransforms(false);
    a->setThickness(real(rng, 0.12, 0.2));
    a->setWidth(real(rng, 0.15, 0.3));
    a->setDomain(domainOf(half));
    a->setInterpolation(
        DeformationGrid::Interpolation(std::uniform_int_distribution<int>(0, 2)(rng)));
    return a;
}

// A morph host of its own below hosts(): a 0.5 x 0.3 plane (9 x 5 vertices) at z = -0.1, its
// two targets a wave along x (amplitude 0.05) and a tilt along y of up to 0.075; and a
// DeformationGrid driven by an UpdateAttachment (its update callback) on 3 to 5 anchors along the
// plane's middle line. The attachment's space is the host's (setFollowHostTransforms(false)): its
// grid, up to 0.2 off the plane, stays inside the content ball wherever it sits in the graph.
osg::ref_ptr<osg::Node> GraphBuilder::makeMorphAttachment(std::mt19937& rng, const osg::Vec3d& half,
                                                          Info& info)
{
    // attachtest::makePlane(8, 4) (4 x 2 at z = 0) moved into the ball, heights added.
    auto plane = [](const std::function<float(float, float)>& height)
    {
        osg::ref_ptr<osg::Geometry> g = attachtest::makePlane(8, 4);
        for (osg::Vec3& p : *static_cast<osg::Vec3Array*>(g->getVertexArray()))
        {
            const float x = -0.25f + p.x() / 8.0f, y = -0.15f + p.y() * 0.15f;
            p.set(x, y, -0.1f + height(x, y));
        }
        return g;
    };
    const float k = float(real(rng, 4.0, 8.0)), tilt = float(real(rng, -0.5, 0.5));
    info.morph = new osgAnimation::MorphGeometry(*plane([](float, float) { return 0.0f; }));
    info.morph->addMorphTarget(plane([k](float x, float) { return 0.05f * std::sin(k * x); }).get(),
                               0.0f);
    info.morph->addMorphTarget(plane([tilt](float, float y) { return tilt * y; }).get(), 0.0f);
    info.morph->setWeight(0, float(real(rng, 0.0, 1.0)));
    osg::ref_ptr<osg::Geode> host = new osg::Geode;
    host->addDrawable(info.morph.get());
    _hosts->addChild(host.get());

    info.driver = new UpdateAttachment;
    info.driver->setHost(info.morph.get());
    info.driver->setAnchors(placement::alongPolyline(
        *info.morph, {osg::Vec3d(-0.22, 0.0, -0.1), osg::Vec3d(0.22, 0.0, -0.1)},
        unsigned(std::uniform_int_distribution<int>(3, 5)(rng))));
    info.driver->setFollowHostTransforms(false);
    info.driver->setThickness(real(rng, 0.12, 0.2));
    info.driver->setWidth(real(rng, 0.15, 0.3));
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setDomain(domainOf(half));
    grid->setInterpolation(
        DeformationGrid::Interpolation(std::uniform_int_distribution<int>(0, 2)(rng)));
    grid->setUpdateCallback(info.driver.get());
    return grid;
}

void GraphBuilder::releaseGLObjects(osg::State* state) const
{
    _root->releaseGLObjects(state);
    _hosts->releaseGLObjects(state);
    for (const auto& n : _nodes)
        n.second->releaseGLObjects(state);
}

osg::Node* GraphBuilder::node(int id) const
{
    auto it = _nodes.find(id);
    return it == _nodes.end() ? nullptr : it->second.get();
}

osg::Group* GraphBuilder::group(int id) const
{
    if (id == -1)
        return _root.get();
    osg::Node* n = node(id);
    return n ? n->asGroup() : nullptr;
}

void GraphBuilder::applyNormalMethod(DeformationNode& d, std::uint32_t seed) const
{
    // Under DIRECT some nodes inherit it (DIRECT at the top): one method on every path, so that
    // the oracle's per-node Jacobians compose to the method of the whole path.
    d.setNormalMethod(_normalMethod == DeformationNode::DIRECT && (seed & 1)
                          ? DeformationNode::INHERIT_NORMAL_METHOD
                          : _normalMethod);
}

void GraphBuilder::makeNode(const Op& op)
{
    std::mt19937 rng(op.seed);
    osg::ref_ptr<osg::Node> n;
    Info info{op.kind, std::uint32_t(rng()), osg::Vec3d(), nullptr, nullptr, nullptr};
    const osg::Vec3d half(real(rng, 0.7, 1.0), real(rng, 0.7, 1.0), real(rng, 0.7, 1.0));
    info.sampledHalf = half;
    switch (op.kind)
    {
    case NodeKind::Group:
        n = new osg::Group;
        break;
    case NodeKind::Matrix:
        n = new osg::MatrixTransform(conformal(rng));
        break;
    case NodeKind::LinearCuboid:
    case NodeKind::BentCuboid:
    {
        osg::ref_ptr<TrilinearTransform> t = new TrilinearTransform;
        // A linear cuboid's domain is a cube: its map stays conformal (see the header).
        t->setDomain(
            domainOf(op.kind == NodeKind::LinearCuboid ? osg::Vec3d(1, 1, 1) * half.x() : half));
        info.sampledHalf =
            op.kind == NodeKind::LinearCuboid ? osg::Vec3d(1, 1, 1) * half.x() : half;
        shapeCuboid(*t, op.kind, info.shape);
        n = t;
        break;
    }
    case NodeKind::Grid:
    case NodeKind::TwistGrid:
    {
        osg::ref_ptr<DeformationGrid> g = new DeformationGrid;
        std::uniform_int_distribution<int> res(1, 4);
        g->setResolution(res(rng), res(rng), res(rng));
        g->setDomain(domainOf(half));
        g->setInterpolation(
            DeformationGrid::Interpolation(std::uniform_int_distribution<int>(0, 2)(rng)));
        shapeGrid(*g, op.kind, info.shape);
        if (op.kind == NodeKind::TwistGrid)
            g->addChild(offAxisLeaf(info.shape).get());
        n = g;
        break;
    }
    case NodeKind::Switch:
        n = new osg::Switch;
        break;
    case NodeKind::Lod:
        n = new osg::LOD;
        break;
    case NodeKind::Geode:
        n = randomGeode(rng);
        break;
    case NodeKind::Attachment:
        n = makeAttachment(rng, half, info);
        break;
    case NodeKind::MorphAttachment:
        n = makeMorphAttachment(rng, half, info);
        break;
    case NodeKind::PagedLod:
    {
        // One child, in range at any distance, its centre and radius given (the node is culled
        // and ranged by them before its child is loaded).
        osg::ref_ptr<osg::PagedLOD> p = new osg::PagedLOD;
        p->setFileName(0, pagedChildFile(std::uint32_t(rng())));
        p->setRange(0, 0.0f, Always);
        p->setCenterMode(osg::LOD::USER_DEFINED_CENTER);
        p->setCenter(osg::Vec3());
        p->setRadius(float(ContentRadius));
        n = p;
        break;
    }
    }
    if (DeformationNode* d = dynamic_cast<DeformationNode*>(n.get()))
    {
        d->setEvaluationMode(rng() % 3 == 0 ? DeformationNode::HARDWARE : DeformationNode::PRECISE);
        applyNormalMethod(*d, std::uint32_t(rng()));
    }
    n->setStateSet(randomStateSet(rng).get());
    n->setName(std::string(name(op.kind)) + "#" + std::to_string(op.id));
    _nodes[op.id] = n;
    _info[op.id] = info;
}

bool GraphBuilder::link(osg::Group* parent, osg::Node* child, std::uint32_t seed)
{
    if (!parent || !child || parent->containsNode(child) || isDescendant(child, parent))
        return false;
    std::mt19937 rng(seed);
    if (osg::Switch* s = dynamic_cast<osg::Switch*>(parent))
        return s->addChild(child, rng() % 5 != 0);
    if (osg::LOD* lod = dynamic_cast<osg::LOD*>(parent))
        return rng() % 6 == 0 ? lod->addChild(child, NeverFrom, Always)
                              : lod->addChild(child, 0.0f, Always);
    return parent->addChild(child);
}

bool GraphBuilder::apply(const Op& op)
{
    switch (op.type)
    {
    case OpType::MakeNode:
        makeNode(op);
        return true;
    case OpType::Link:
    case OpType::AddChild:
        return link(group(op.a), node(op.b), op.seed);
    case OpType::Reparent:
    {
        osg::ref_ptr<osg::Node> child = node(op.b);
        osg::Group* to = group(op.a);
        if (!child || !to || isDescendant(child.get(), to))
            return false;
        while (child->getNumParents() > 0)
            child->getParent(0)->removeChild(child.get());
        return link(to, child.get(), op.seed);
    }
    case OpType::RemoveChild:
    {
        osg::Node* child = node(op.b);
        if (!child || child->getNumParents() == 0)
            return false;
        return child->getParent(op.seed % child->getNumParents())->removeChild(child);
    }
    case OpType::Pose:
    {
        auto it = _info.find(op.a);
        if (it == _info.end() || (!it->second.host && !it->second.morph))
            return false;
        std::mt19937 rng(op.seed);
        if (it->second.morph)
        {
            it->second.morph->setWeight(0, float(real(rng, 0.0, 1.0)));
            it->second.morph->setWeight(1, float(real(rng, 0.0, 1.0)));
        }
        else
            it->second.host->pose(real(rng, 0.0, 6.0));
        return true;
    }
    case OpType::SetStrength:
    {
        DeformationNode* d = dynamic_cast<DeformationNode*>(node(op.a));
        std::mt19937 rng(op.seed);
        return d && d->setStrength(rng() % 4 == 0 ? 1.0 : real(rng, 0.2, 1.0));
    }
    case OpType::SetBorderRule:
    {
        DeformationGrid* grid = dynamic_cast<DeformationGrid*>(node(op.a));
        return grid && grid->setBorderRule(DeformationGrid::BorderRule(op.seed % 3));
    }
    case OpType::CastsNoShadow:
    {
        osg::Node* n = node(op.a);
        if (!n)
            return false;
        n->setNodeMask(op.seed & 1 ? n->getNodeMask() & ~CastsShadowMask
                                   : n->getNodeMask() | CastsShadowMask);
        return true;
    }
    case OpType::SetNormalMethod:
        _normalMethod = op.seed & 1 ? DeformationNode::TANGENT_SPACE : DeformationNode::DIRECT;
        for (auto& n : _nodes)
            if (DeformationNode* d = dynamic_cast<DeformationNode*>(n.second.get()))
                applyNormalMethod(*d, op.seed >> (1 + n.first % 16));
        return true;
    default:
        return edit(op);
    }
}

bool GraphBuilder::edit(const Op& op)
{
    osg::Node* n = node(op.a);
    if (!n)
        return false;
    std::mt19937 rng(op.seed);
    if (op.type == OpType::SetMatrix)
    {
        osg::MatrixTransform* mt = dynamic_cast<osg::MatrixTransform*>(n);
        if (mt)
            mt->setMatrix(conformal(rng));
        return mt != nullptr;
    }
    if (op.type == OpType::Toggle)
    {
        osg::Group* g = n->asGroup();
        if (!g || g->getNumChildren() == 0)
            return false;
        const unsigned int i = op.seed % g->getNumChildren();
        if (osg::Switch* s = dynamic_cast<osg::Switch*>(g))
        {
            s->setValue(i, !s->getValue(i));
            return true;
        }
        if (osg::LOD* lod = dynamic_cast<osg::LOD*>(g))
        {
            lod->setRange(i, lod->getMinRange(i) > 0.0f ? 0.0f : NeverFrom, Always);
            return true;
        }
        return false;
    }
    DeformationNode* d = dynamic_cast<DeformationNode*>(n);
    return d && editDeformation(op, *d, _info[op.a]);
}

bool GraphBuilder::editDeformation(const Op& op, DeformationNode& d, Info& info)
{
    std::mt19937 rng(op.seed);
    DeformationGrid* grid = dynamic_cast<DeformationGrid*>(&d);
    TrilinearTransform* cuboid = dynamic_cast<TrilinearTransform*>(&d);
    // An attachment's anchors set its lattice: its domain, interpolation and mode are edited,
    // not its points or resolution.
    if ((info.kind == NodeKind::Attachment || info.kind == NodeKind::MorphAttachment) &&
        (op.type == OpType::Reshape || op.type == OpType::MovePoint ||
         op.type == OpType::SetResolution))
        return false;
    switch (op.type)
    {
    case OpType::Reshape:
        info.shape = std::uint32_t(rng());
        info.sampledHalf = d.getDomain()._max;
        if (grid)
            shapeGrid(*grid, info.kind, info.shape);
        else
            shapeCuboid(*cuboid, info.kind, info.shape);
        return true;
    case OpType::MovePoint:
    {
        if (info.kind == NodeKind::LinearCuboid)
            return false; // it stays conformal
        const osg::Vec3d delta = unitVector(rng) * real(rng, 0.01, 0.04);
        if (cuboid)
        {
            const unsigned int i = unsigned(rng() % 8);
            cuboid->setCorner(i, cuboid->getCorner(i) + delta);
            return true;
        }
        const osg::Vec3i r = grid->getResolution();
        const int i = int(rng() % (r.x() + 1)), j = int(rng() % (r.y() + 1)),
                  k = int(rng() % (r.z() + 1));
        grid->setControlPoint(i, j, k, grid->getControlPoint(i, j, k) + delta);
        return true;
    }
    case OpType::SetDomain:
    {
        // Up to 1.2 times the domain the shape was sampled on (never smaller): the content stays
        // inside the ball (see the header); a linear cuboid's domain stays a cube.
        osg::Vec3d half;
        for (int a = 0; a < 3; ++a)
            half[a] = info.sampledHalf[a] * real(rng, 1.0, 1.2);
        if (info.kind == NodeKind::LinearCuboid)
            half = osg::Vec3d(1, 1, 1) * info.sampledHalf.x() * real(rng, 1.0, 1.2);
        if (grid)
            grid->setDomain(domainOf(half));
        else
            cuboid->setDomain(domainOf(half));
        return true;
    }
    case OpType::SetResolution:
    {
        if (!grid)
            return false;
        std::uniform_int_distribution<int> res(1, 4);
        grid->setResolution(res(rng), res(rng), res(rng));
        // Left at the identity (linear: OSG's matrix path) a third of the time.
        if (rng() % 3 != 0)
            shapeGrid(*grid, info.kind, info.shape);
        info.sampledHalf = d.getDomain()._max;
        return true;
    }
    case OpType::SetInterpolation:
        if (!grid)
            return false;
        grid->setInterpolation(DeformationGrid::Interpolation(rng() % 3));
        return true;
    case OpType::SetMode:
        d.setEvaluationMode(rng() % 2 ? DeformationNode::HARDWARE : DeformationNode::PRECISE);
        return true;
    default:
        return false;
    }
}

} // namespace randomgraph
