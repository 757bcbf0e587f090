// SPDX-License-Identifier: MIT
#include "RandomScenario.h"

#include <algorithm>
#include <random>
#include <set>
#include <sstream>
#include <string>

namespace randomgraph
{

namespace
{

bool isDeformation(NodeKind k)
{
    return k == NodeKind::LinearCuboid || k == NodeKind::BentCuboid || k == NodeKind::Grid ||
           k == NodeKind::Attachment || k == NodeKind::TwistGrid || k == NodeKind::MorphAttachment;
}

struct Generator
{
    std::mt19937 rng;
    Scenario s;
    std::vector<int> groups, geodes, deformations, grids, matrices, toggles, attachments, all;

    explicit Generator(std::uint32_t seed) : rng(seed) { s.seed = seed; }

    int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
    std::uint32_t word() { return std::uint32_t(rng()); }
    template <class T> int pick(const std::vector<T>& v)
    {
        return v[uniform(0, int(v.size()) - 1)];
    }

    int add(Op op)
    {
        op.id = int(s.ops.size());
        s.ops.push_back(op);
        return op.id;
    }

    int makeNode(NodeKind kind)
    {
        Op op;
        op.type = OpType::MakeNode;
        op.kind = kind;
        op.seed = word();
        const int id = add(op);
        all.push_back(id);
        if (kind == NodeKind::Geode || kind == NodeKind::PagedLod)
            geodes.push_back(id);
        else
            groups.push_back(id);
        if (isDeformation(kind))
            deformations.push_back(id);
        if (kind == NodeKind::Grid || kind == NodeKind::BentCuboid)
            grids.push_back(id);
        if (kind == NodeKind::Matrix)
            matrices.push_back(id);
        if (kind == NodeKind::Switch || kind == NodeKind::Lod)
            toggles.push_back(id);
        if (kind == NodeKind::Attachment)
            attachments.push_back(id);
        return id;
    }

    void link(int parent, int child, int frame = -1)
    {
        Op op;
        op.type = frame < 0 ? OpType::Link : OpType::AddChild;
        op.frame = frame;
        op.a = parent;
        op.b = child;
        op.seed = word();
        add(op);
    }

    // Operation type on node a at each frame after the first, in two of three frames or in one.
    void atFrames(OpType type, int a, bool twoInThree)
    {
        for (int f = 1; f < s.frames; ++f)
        {
            const bool at = twoInThree ? uniform(0, 2) != 0 : uniform(0, 2) == 0;
            if (!at)
                continue;
            Op op;
            op.type = type;
            op.frame = f;
            op.a = a;
            op.seed = word();
            add(op);
        }
    }

    // A node with a host of its own (an attachment) below the root or an inner node, over an
    // inner node, a shared leaf or a leaf of its own, posed in two of three frames.
    void addHosted(NodeKind kind)
    {
        const int parent = uniform(0, 2) == 0 ? -1 : pick(groups);
        const int id = makeNode(kind);
        link(parent, id);
        const int what = uniform(0, 3);
        if (what == 0)
            link(id, pick(groups));
        else if (what == 1)
            link(id, pick(geodes));
        else
            link(id, makeNode(NodeKind::Geode));
        atFrames(OpType::Pose, id, true);
    }

    NodeKind randomGroupKind()
    {
        // Deformations are the subject: half of the inner nodes, grids the most.
        static const NodeKind kinds[] = {
            NodeKind::Grid,       NodeKind::Grid,         NodeKind::Grid,   NodeKind::BentCuboid,
            NodeKind::BentCuboid, NodeKind::LinearCuboid, NodeKind::Matrix, NodeKind::Matrix,
            NodeKind::Group,      NodeKind::Switch,       NodeKind::Lod};
        return kinds[uniform(0, int(sizeof(kinds) / sizeof(kinds[0])) - 1)];
    }

    void build()
    {
        const int inner = uniform(2, 9);
        std::vector<int> parentOf;
        for (int i = 0; i < inner; ++i)
        {
            // A parent among the earlier inner nodes (or the root): chains and fans both occur.
            const int parent = groups.empty() || uniform(0, 3) == 0 ? -1 : pick(groups);
            const int id = makeNode(randomGroupKind());
            link(parent, id);
        }
        const int leaves = uniform(2, 5);
        for (int i = 0; i < leaves; ++i)
        {
            const int parent = uniform(0, 5) == 0 ? -1 : pick(groups);
            const int id = makeNode(NodeKind::Geode);
            link(parent, id);
        }
        // Shared children: a subtree (or a leaf) below a second parent. A link that would make a
        // cycle is refused when it runs.
        const int shared = uniform(0, 2);
        for (int i = 0; i < shared; ++i)
            link(pick(groups), uniform(0, 1) ? pick(geodes) : pick(groups));
    }

    void edit(int frame)
    {
        Op op;
        op.frame = frame;
        op.seed = word();
        const int what = uniform(0, 13);
        switch (what)
        {
        case 0:
        case 1:
            op.type = OpType::Reshape;
            op.a = pick(deformations.empty() ? groups : deformations);
            break;
        case 2:
        case 3:
            op.type = OpType::MovePoint;
            op.a = pick(grids.empty() ? groups : grids);
            break;
        case 4:
            op.type = OpType::SetDomain;
            op.a = pick(deformations.empty() ? groups : deformations);
            break;
        case 5:
            op.type = OpType::SetResolution;
            op.a = pick(grids.empty() ? groups : grids);
            break;
        case 6:
            op.type = OpType::SetInterpolation;
            op.a = pick(grids.empty() ? groups : grids);
            break;
        case 7:
            op.type = OpType::SetMode;
            op.a = pick(deformations.empty() ? groups : deformations);
            break;
        case 8:
            op.type = OpType::SetNormalMethod;
            break;
        case 9:
            op.type = OpType::SetMatrix;
            op.a = pick(matrices.empty() ? groups : matrices);
            break;
        case 10:
            op.type = OpType::Reparent;
            op.a = uniform(0, 4) == 0 ? -1 : pick(groups);
            op.b = pick(all);
            break;
        case 11:
            op.type = OpType::AddChild;
            op.a = pick(groups);
            op.b = pick(all);
            break;
        case 12:
            op.type = OpType::RemoveChild;
            op.b = pick(all);
            break;
        default:
            op.type = OpType::Toggle;
            op.a = pick(toggles.empty() ? groups : toggles);
            break;
        }
        add(op);
    }
};

// Attachments and PagedLODs, drawn from their own stream (see the header). Each comes in about
// a third of the scenarios: an attachment below the root or an inner node, over a leaf of its
// own, a shared leaf or an inner node, posed at some frames; a PagedLOD leaf below an inner
// node (or the root), sometimes shared, re-parented or removed later.
void addHostedAndPaged(Generator& g, std::uint32_t seed)
{
    std::mt19937 extra(seed ^ 0x9e3779b9u);
    std::swap(g.rng, extra);
    const bool attachment = g.uniform(0, 2) == 0, paged = g.uniform(0, 2) == 0;
    if (attachment)
    {
        g.addHosted(NodeKind::Attachment);
    }
    if (paged)
    {
        const int id = g.makeNode(NodeKind::PagedLod);
        g.link(g.uniform(0, 3) == 0 ? -1 : g.pick(g.groups), id);
        if (g.uniform(0, 2) == 0)
            g.link(g.pick(g.groups), id);
        if (g.s.frames > 1 && g.uniform(0, 2) == 0)
        {
            Op op;
            op.type = g.uniform(0, 1) ? OpType::Reparent : OpType::RemoveChild;
            op.frame = g.uniform(1, g.s.frames - 1);
            op.a = op.type == OpType::Reparent ? g.pick(g.groups) : -1;
            op.b = id;
            op.seed = g.word();
            g.add(op);
        }
    }
    std::swap(g.rng, extra);
}

// Twist grids and morph-hosted attachments, from a stream of their own (see the header). In
// about half of the scenarios a twist grid goes below the root or an inner node and one or two
// nodes of the graph move below it (a move that would make a cycle is refused), its shape redrawn
// at some frames; in about a third an UpdateAttachment's grid on a morph host goes below the root
// or an inner node, over a leaf of its own, a shared leaf or an inner node, its morph's weights
// changed at some frames.
void addTwistedAndMorphed(Generator& g, std::uint32_t seed)
{
    std::mt19937 extra(seed ^ 0x85ebca6bu);
    std::swap(g.rng, extra);
    const bool twist = g.uniform(0, 1) == 0, morph = g.uniform(0, 2) == 0;
    if (twist)
    {
        const std::vector<int> before = g.all;
        // Some of the other nodes cast no shadow (an application's receivers), in half of these
        // scenarios every other leaf: the casters' boxes a shadow technique frames are then the
        // twisted content's own, far from where it is drawn.
        std::vector<int> quiet;
        if (g.uniform(0, 1) == 0)
            quiet = g.geodes;
        else
            for (int i = g.uniform(0, 3); i > 0; --i)
                quiet.push_back(g.pick(before));
        for (int q : quiet)
        {
            Op op;
            op.type = OpType::CastsNoShadow;
            op.a = q;
            op.seed = 2 * g.word() + 1;
            g.add(op);
        }
        const int id = g.makeNode(NodeKind::TwistGrid);
        g.link(g.uniform(0, 2) == 0 ? -1 : g.pick(g.groups), id);
        const int moved = g.uniform(1, 2);
        for (int i = 0; i < moved; ++i)
        {
            Op op;
            op.type = OpType::Reparent;
            op.a = id;
            op.b = g.pick(before);
            op.seed = g.word();
            g.add(op);
        }
        g.atFrames(OpType::Reshape, id, false);
    }
    if (morph)
    {
        g.addHosted(NodeKind::MorphAttachment);
    }
    std::swap(g.rng, extra);
}

// The deformer controls, from a stream of their own: each deformation gets a strength in about a
// third of the scenarios, and a border rule likewise (a no-op on cuboids), at the build or at a
// frame.
void addControls(Generator& g, std::uint32_t seed)
{
    std::mt19937 extra(seed ^ 0xc2b2ae35u);
    std::swap(g.rng, extra);
    const std::vector<int> deformations = g.deformations;
    for (int id : deformations)
        for (OpType type : {OpType::SetStrength, OpType::SetBorderRule})
        {
            if (g.uniform(0, 2) != 0)
                continue;
            Op op;
            op.type = type;
            op.frame = g.uniform(0, 1) == 0 || g.s.frames < 2 ? -1 : g.uniform(1, g.s.frames - 1);
            op.a = id;
            op.seed = g.word();
            g.add(op);
        }
    std::swap(g.rng, extra);
}

} // namespace

Scenario generateScenario(std::uint32_t seed)
{
    Generator g(seed);
    g.build();
    g.s.frames = g.uniform(3, 8);
    for (int f = 1; f < g.s.frames; ++f) // frame 0 shows the graph as built
    {
        const int edits = g.uniform(1, 3);
        for (int e = 0; e < edits; ++e)
            g.edit(f);
    }
    addHostedAndPaged(g, seed);
    addTwistedAndMorphed(g, seed);
    addControls(g, seed);
    std::mt19937 passes(seed ^ 0x9e3779b9u);
    const int pass = std::uniform_int_distribution<int>(0, 4)(passes);
    g.s.pass = pass == 2   ? Pass::ViewDependentShadowMap
               : pass == 3 ? Pass::ShadowMap
               : pass == 4 ? Pass::RenderToTexture
                           : Pass::Plain;
    return g.s;
}

Scenario keepOps(const Scenario& s, const std::vector<int>& keep)
{
    const std::set<int> kept(keep.begin(), keep.end());
    Scenario out;
    out.seed = s.seed;
    out.frames = s.frames;
    out.pass = s.pass;
    for (const Op& op : s.ops)
        if (kept.count(op.id))
            out.ops.push_back(op);
    return out;
}

const char* name(OpType t)
{
    switch (t)
    {
    case OpType::MakeNode:
        return "MakeNode";
    case OpType::Link:
        return "Link";
    case OpType::Reshape:
        return "Reshape";
    case OpType::MovePoint:
        return "MovePoint";
    case OpType::SetDomain:
        return "SetDomain";
    case OpType::SetResolution:
        return "SetResolution";
    case OpType::SetInterpolation:
        return "SetInterpolation";
    case OpType::SetMode:
        return "SetMode";
    case OpType::SetNormalMethod:
        return "SetNormalMethod";
    case OpType::SetMatrix:
        return "SetMatrix";
    case OpType::Reparent:
        return "Reparent";
    case OpType::AddChild:
        return "AddChild";
    case OpType::RemoveChild:
        return "RemoveChild";
    case OpType::Toggle:
        return "Toggle";
    case OpType::Pose:
        return "Pose";
    case OpType::CastsNoShadow:
        return "CastsNoShadow";
    case OpType::SetStrength:
        return "SetStrength";
    case OpType::SetBorderRule:
        return "SetBorderRule";
    }
    return "?";
}

const char* name(NodeKind k)
{
    switch (k)
    {
    case NodeKind::Group:
        return "Group";
    case NodeKind::Matrix:
        return "MatrixTransform";
    case NodeKind::LinearCuboid:
        return "LinearTrilinearTransform";
    case NodeKind::BentCuboid:
        return "BentTrilinearTransform";
    case NodeKind::Grid:
        return "DeformationGrid";
    case NodeKind::Switch:
        return "Switch";
    case NodeKind::Lod:
        return "LOD";
    case NodeKind::Geode:
        return "Geode";
    case NodeKind::Attachment:
        return "Attachment";
    case NodeKind::PagedLod:
        return "PagedLOD";
    case NodeKind::TwistGrid:
        return "TwistGrid";
    case NodeKind::MorphAttachment:
        return "MorphAttachment";
    }
    return "?";
}

const char* name(Pass p)
{
    switch (p)
    {
    case Pass::Plain:
        return "plain";
    case Pass::ViewDependentShadowMap:
        return "ViewDependentShadowMap";
    case Pass::ShadowMap:
        return "ShadowMap";
    case Pass::RenderToTexture:
        return "render to texture";
    }
    return "?";
}

std::string describe(const Scenario& s)
{
    std::ostringstream o;
    o << "seed " << s.seed << ", " << s.frames << " frames, " << s.ops.size() << " ops, pass "
      << name(s.pass) << ":\n";
    for (const Op& op : s.ops)
    {
        o << "  #" << op.id << " frame " << op.frame << " " << name(op.type);
        if (op.type == OpType::MakeNode)
            o << " " << name(op.kind);
        if (op.a != -1 || op.type == OpType::Link || op.type == OpType::Reparent)
            o << " a=" << op.a;
        if (op.b != -1)
            o << " b=" << op.b;
        o << "\n";
    }
    return o.str();
}

} // namespace randomgraph
