// SPDX-License-Identifier: MIT
#include "DifferentialRun.h"

#include "GraphBuilder.h"
#include "PathOracle.h"

#include <osgTrilinear/Capabilities>
#include <osgTrilinear/Statistics>
#include <osgTrilinear/headless/Headless>

#include <osg/AlphaFunc>
#include <osg/Camera>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LightSource>
#include <osg/Texture2D>
#include <osgDB/DatabasePager>
#include <osgShadow/ShadowMap>
#include <osgShadow/ShadowedScene>
#include <osgShadow/ViewDependentShadowMap>

#include <chrono>
#include <sstream>
#include <thread>

namespace randomgraph
{

using namespace testsupport;

testsupport::OracleThresholds differentialThresholds()
{
    // The drop-in corpus's limits (1 % of the covered pixels in one picture only, a mean
    // channel difference of 0.02) hold here too; measured over 2,000 graphs (scripts/
    // differential.sh), the worst passing frames are given in the test's output and in the
    // closing note of issue 24. What stays below them: float rounding of the GPU against the
    // double oracle (edge pixels flip), the error-bounded composition of nested non-linear grids
    // (1e-3 of the composed grid's size: about a tenth of a pixel in this view) and the
    // refinement of cubic grids, and llvmpipe's fp32 filtering in HARDWARE.
    OracleThresholds t;
    t.silhouette = 0.01;
    t.meanColour = 0.02;
    return t;
}

testsupport::OracleView differentialView()
{
    OracleView v;
    v.width = 96;
    v.height = 96;
    // The content ball (radius 0.6) fills most of the 30 degree view from 2.9 units away.
    v.eye = osg::Vec3d(0.9, -2.6, 0.9);
    v.center = osg::Vec3d(0.0, 0.0, 0.0);
    v.zNear = 0.5;
    v.zFar = 20.0;
    return v;
}

namespace
{

// What both pictures share above the graph: GL_NORMALIZE (the matrices scale, and plain OSG
// would light scaled normals brighter) and a second directional light that StateSets enable.
struct Frame
{
    osg::ref_ptr<osg::StateSet> state = new osg::StateSet;
    osg::ref_ptr<osg::LightSource> light = new osg::LightSource;

    Frame()
    {
        state->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
        light->getLight()->setLightNum(1);
        light->getLight()->setPosition(osg::Vec4(-0.6f, -0.4f, 0.7f, 0.0f));
        light->getLight()->setDiffuse(osg::Vec4(0.5f, 0.4f, 0.3f, 1.0f));
        light->getLight()->setSpecular(osg::Vec4(0.5f, 0.5f, 0.5f, 1.0f));
    }

    // The attachments' hosts come before the scene: their update has run when the
    // attachments refresh. Each pass other than the plain one draws the scene below nodes made
    // for each picture (a shadow technique and an RTT camera keep per-view state):
    // - shadowed: a ShadowedScene over a floor that only receives;
    // - render to texture: a pre-render camera (relative to the view, with the frame's light
    //   inside: positional state is per render stage) draws into a texture of the picture's size,
    //   which a quad over the whole picture shows where the camera drew (alpha test: its clear
    //   alpha is 0), so that the depth the comparison reads is still the content's coverage.
    osg::ref_ptr<osg::Group> around(osg::Node* scene, Pass pass, osg::Node* hosts = nullptr) const
    {
        osg::ref_ptr<osg::Group> top = new osg::Group;
        top->setStateSet(state.get());
        if (pass != Pass::RenderToTexture)
            top->addChild(light.get());
        if (hosts)
            top->addChild(hosts);
        osg::ref_ptr<osg::Group> holder = new osg::Group;
        holder->setName(HolderName);
        holder->addChild(scene);
        if (pass == Pass::Plain)
            top->addChild(holder.get());
        else if (pass == Pass::RenderToTexture)
            addRenderToTexture(*top, holder.get());
        else
            top->addChild(shadowed(holder.get(), pass).get());
        return top;
    }

    // In a scene around() made: the graph replaced.
    static void replaceContent(osg::Node& top, osg::Node* scene)
    {
        if (osg::Group* holder = findHolder(&top))
            holder->setChild(0, scene);
    }

    static constexpr const char* HolderName = "differential content";

    static osg::Group* findHolder(osg::Node* n)
    {
        osg::Group* g = n ? n->asGroup() : nullptr;
        if (!g)
            return nullptr;
        if (g->getName() == HolderName)
            return g;
        for (unsigned int i = 0; i < g->getNumChildren(); ++i)
            if (osg::Group* found = findHolder(g->getChild(i)))
                return found;
        return nullptr;
    }

    void addRenderToTexture(osg::Group& top, osg::Node* content) const
    {
        const OracleView view = differentialView();
        osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
        texture->setTextureSize(view.width, view.height);
        texture->setInternalFormat(GL_RGBA);
        texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
        texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
        osg::ref_ptr<osg::Camera> rtt = new osg::Camera;
        rtt->setRenderOrder(osg::Camera::PRE_RENDER);
        rtt->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
        rtt->setReferenceFrame(osg::Transform::RELATIVE_RF);
        rtt->setViewport(0, 0, view.width, view.height);
        rtt->setClearColor(osg::Vec4(0.0f, 0.0f, 0.0f, 0.0f));
        rtt->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        rtt->attach(osg::Camera::COLOR_BUFFER, texture.get());
        rtt->addChild(light.get());
        rtt->addChild(content);
        top.addChild(rtt.get());

        osg::ref_ptr<osg::Camera> screen = new osg::Camera;
        screen->setRenderOrder(osg::Camera::NESTED_RENDER);
        screen->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
        screen->setProjectionMatrixAsOrtho2D(0.0, 1.0, 0.0, 1.0);
        screen->setViewMatrix(osg::Matrix::identity());
        screen->setClearMask(0);
        osg::ref_ptr<osg::Geode> quad = new osg::Geode;
        quad->addDrawable(osg::createTexturedQuadGeometry(
            osg::Vec3(0.0f, 0.0f, 0.0f), osg::Vec3(1.0f, 0.0f, 0.0f), osg::Vec3(0.0f, 1.0f, 0.0f)));
        osg::StateSet* ss = quad->getOrCreateStateSet();
        ss->setTextureAttributeAndModes(0, texture.get(), osg::StateAttribute::ON);
        ss->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
        ss->setAttributeAndModes(new osg::AlphaFunc(osg::AlphaFunc::GREATER, 0.0f));
        screen->addChild(quad.get());
        top.addChild(screen.get());
    }

    osg::ref_ptr<osg::Node> shadowed(osg::Node* scene, Pass pass) const
    {
        const unsigned int receives = ReceivesShadowMask, casts = CastsShadowMask;
        osg::ref_ptr<osgShadow::ShadowedScene> ss = new osgShadow::ShadowedScene;
        ss->setReceivesShadowTraversalMask(receives);
        ss->setCastsShadowTraversalMask(casts);
        ss->getShadowSettings()->setLightNum(1);
        if (pass == Pass::ViewDependentShadowMap)
            ss->setShadowTechnique(new osgShadow::ViewDependentShadowMap);
        else
        {
            osg::ref_ptr<osgShadow::ShadowMap> sm = new osgShadow::ShadowMap;
            sm->setLight(light.get());
            ss->setShadowTechnique(sm.get());
        }
        // Below the content ball (radius 0.6 about the origin), facing the light.
        osg::ref_ptr<osg::Geometry> floor = osg::createTexturedQuadGeometry(
            osg::Vec3(-2.0f, -2.0f, -0.8f), osg::Vec3(4.0f, 0.0f, 0.0f),
            osg::Vec3(0.0f, 4.0f, 0.0f));
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(floor.get());
        geode->setNodeMask(receives);
        ss->addChild(geode.get());
        ss->addChild(scene);
        return ss;
    }
};

// A PagedLOD's child is requested in cull, loaded by the pager's thread and merged in a later
// update: frames are drawn until the pager has nothing in progress (the frame that merged the
// last child drew it), for at most PagerFrames frames.
const int PagerFrames = 400;

OracleRender capture(osgTrilinear::HeadlessViewer& viewer, bool cpu, unsigned int* pagerFrames)
{
    osgTrilinear::setCpuDeformationForced(cpu);
    osgTrilinear::FrameCapture c = viewer.renderFrame();
    osgDB::DatabasePager* pager = viewer.getViewer()->getDatabasePager();
    for (int i = 0; i < PagerFrames && c.drawn && pager && pager->getRequestsInProgress(); ++i)
    {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        c = viewer.renderFrame();
        ++*pagerFrames;
    }
    osgTrilinear::setCpuDeformationForced(false);
    OracleRender r;
    if (c.drawn)
    {
        r.color = c.color;
        r.depth = c.depth;
    }
    return r;
}

// The limits are fractions of the covered pixels; a graph whose visible content is a few
// pixels (a square seen edge-on, everything else switched off) gets the budget of a
// MinBudgetPixels object instead: there one flipped edge pixel or one grazing-lit pixel is
// already a percent. Both pictures empty is a match.
const unsigned int MinBudgetPixels = 200;

// Nested non-linear paths are composed within 1e-3 of the composed grid's size: up to 0.0025
// units in this view, where a pixel is 2 * 2.9 * tan(15 deg) / 96 = 0.016 units, so an edge moves
// by up to 0.15 pixel and flips about that fraction of the silhouette's pixels. Measured: seed 3
// (five nested deformations, composition error 0.0019) flips 3 of 45 boundary pixels of a
// 166-pixel object. An ignored or stale edit moves edges by 0.6 pixel and more (the smallest
// control point move is 0.01 units).
const double EdgeShiftPixels = 0.15;

// Covered pixels of the expected picture with an uncovered 4-neighbour (or on the border).
unsigned int silhouettePixels(const osg::Image& depth)
{
    auto covered = [&](int x, int y)
    {
        return x >= 0 && y >= 0 && x < depth.s() && y < depth.t() &&
               *reinterpret_cast<const float*>(depth.data(x, y)) < 1.0f;
    };
    unsigned int n = 0;
    for (int y = 0; y < depth.t(); ++y)
        for (int x = 0; x < depth.s(); ++x)
            n += covered(x, y) && !(covered(x - 1, y) && covered(x + 1, y) && covered(x, y - 1) &&
                                    covered(x, y + 1));
    return n;
}

// Where a nested path is drawn, the same edge shift moves texture edges inside the content: a
// checker-textured square below a non-linear cuboid over a Catmull-Rom grid (seed 220,
// composition error 0.0026 of a 2.4-unit grid, within the tolerance) differs by a mean colour of
// 0.0208. Such frames get 0.03; the faults of DifferentialGLTest's notes differ by 0.04 and more
// where the silhouette does not show them.
const double NestedMeanColour = 0.03;

bool matches(const OracleDifference& d, const OracleRender& a, const OracleRender& b,
             OracleThresholds t, bool nested)
{
    if (nested)
        t.meanColour = std::max(t.meanColour, NestedMeanColour);
    if (!a.valid() || !b.valid())
        return false;
    if (!d.comparable)
        return d.coveredExpected == 0 && d.coveredActual == 0;
    const double either = std::max(d.coveredEither, MinBudgetPixels);
    const double both = std::max(d.coveredBoth, MinBudgetPixels);
    const double flips =
        std::max(t.silhouette * either, EdgeShiftPixels * silhouettePixels(*a.depth));
    return d.coveredOne <= flips && d.meanColour * d.coveredBoth <= t.meanColour * both;
}

void runFrames(const Scenario& s, int oracleOnly, bool releaseAtEnd, bool bareViewers, RunResult& r)
{
    const OracleView view = differentialView();
    const OracleThresholds limits = differentialThresholds();
    const Frame frame;
    GraphBuilder gpuGraph, cpuGraph, oracleGraph;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> gpu =
        new osgTrilinear::HeadlessViewer(oracleRenderOptions(view));
    osg::ref_ptr<osgTrilinear::HeadlessViewer> cpu =
        new osgTrilinear::HeadlessViewer(oracleRenderOptions(view));
    osg::ref_ptr<osgTrilinear::HeadlessViewer> plain =
        new osgTrilinear::HeadlessViewer(oracleRenderOptions(view));
    if (!gpu->valid() || !cpu->valid() || !plain->valid())
    {
        r.failed = true;
        r.failedPath = "no headless context";
        return;
    }
    // Every node made, also those no longer in the graph, releases its GL objects while the
    // contexts are open (declared after the viewers: runs before they close). A context closed
    // with no deformation left in its graph keeps the nodekit's shared programs linked for its
    // context ID, and the next context of that ID fails to link them
    // (DifferentialGLTest.SharedProgramsOfAClosedContextWithoutDeformations).
    struct Release
    {
        bool on;
        std::vector<std::pair<const GraphBuilder*, osgTrilinear::HeadlessViewer*>> graphs;
        ~Release()
        {
            for (const auto& g : graphs)
                if (on)
                    g.first->releaseGLObjects(
                        g.second->getCamera()->getGraphicsContext()->getState());
        }
    } release{releaseAtEnd, {{&gpuGraph, gpu.get()}, {&cpuGraph, cpu.get()}}};
    gpu->setSceneData(frame.around(gpuGraph.root(), s.pass, gpuGraph.hosts()).get());
    cpu->setSceneData(frame.around(cpuGraph.root(), s.pass, cpuGraph.hosts()).get());
    for (osgTrilinear::HeadlessViewer* v : {gpu.get(), cpu.get()})
    {
        v->getCamera()->setCullMask(~HostMask);
        if (bareViewers)
            v->getCamera()->setInitialDrawCallback(nullptr);
    }
    osg::ref_ptr<osg::Group> oracleTop;
    for (int f = 0; f < s.frames; ++f)
    {
        for (const Op& op : s.ops)
            if (op.frame == f || (f == 0 && op.frame < 0))
            {
                const bool ran = oracleGraph.apply(op);
                if (op.id != oracleOnly)
                {
                    gpuGraph.apply(op);
                    cpuGraph.apply(op);
                }
                ++(ran ? r.opsRun : r.opsRefused);
            }
        oracleGraph.updateHostsAndRefresh(unsigned(f));
        const OracleGraph oracle = buildPathOracle(oracleGraph.root(), oracleGraph.normalMethod());
        // (A shadowed pass keeps one ShadowedScene across the frames, as the other pictures
        // do, with the frame's oracle as its content.)
        if (s.pass == Pass::Plain || !oracleTop)
        {
            oracleTop = frame.around(oracle.root.get(), s.pass);
            plain->setSceneData(oracleTop.get());
        }
        else
            Frame::replaceContent(*oracleTop, oracle.root.get());
        // The first frame of a context may cull before the GL version is known: frame 0 is
        // drawn twice and the second one compared.
        if (f == 0)
        {
            capture(*gpu, false, &r.pagerFrames);
            capture(*cpu, true, &r.pagerFrames);
        }
        OracleOutcome o;
        o.expected = capture(*plain, false, &r.pagerFrames);
        r.paths += oracle.paths;
        r.deformedPaths += oracle.deformedPaths;
        r.nestedPaths += oracle.nestedPaths;
        r.attachedPaths += oracle.attachedPaths;
        r.pagedPaths += oracle.pagedPaths;
        r.twistedPaths += oracle.twistedPaths;
        r.morphedPaths += oracle.morphedPaths;
        r.controlledPaths += oracle.controlledPaths;
        if (s.pass == Pass::ViewDependentShadowMap || s.pass == Pass::ShadowMap)
            r.shadowedTwistedPaths += oracle.twistedPaths;
        for (const char* which : {"gpu", "cpu"})
        {
            const bool onCpu = which[0] == 'c';
            o.actual = capture(onCpu ? *cpu : *gpu, onCpu, &r.pagerFrames);
            o.difference = compareOracleRenders(o.expected, o.actual);
            if (!matches(o.difference, o.expected, o.actual, limits, oracle.nestedPaths > 0))
            {
                r.failed = true;
                r.failedFrame = f;
                r.failedPath = which;
                r.difference = o.difference;
                r.outcome = o;
                return;
            }
            if (o.difference.comparable)
            {
                r.worstSilhouette = std::max(r.worstSilhouette, o.difference.silhouette);
                r.worstMeanColour = std::max(r.worstMeanColour, o.difference.meanColour);
            }
        }
        ++r.frames;
    }
}

} // namespace

RunResult runScenario(const Scenario& s, int oracleOnly, bool releaseAtEnd, bool bareViewers)
{
    RunResult r;
    osgTrilinear::resetDeformationStatistics();
    runFrames(s, oracleOnly, releaseAtEnd, bareViewers, r);
    const osgTrilinear::DeformationStatistics st = osgTrilinear::getDeformationStatistics();
    r.compositions = st.compositions;
    r.cappedCompositions = st.cappedCompositions;
    r.largestCompositionError = st.largestCompositionError;
    return r;
}

Scenario shrinkScenario(const Scenario& failing, int maxRuns)
{
    Scenario best = failing;
    const RunResult first = runScenario(best);
    if (!first.failed)
        return best;
    // Frames after the failing one do not matter.
    best.frames = first.failedFrame + 1;
    std::vector<Op> ops;
    for (const Op& op : best.ops)
        if (op.frame <= first.failedFrame)
            ops.push_back(op);
    best.ops = ops;
    int runs = 1;
    bool changed = true;
    while (changed && runs < maxRuns)
    {
        changed = false;
        // Edits first (last to first), then links and nodes.
        for (int i = int(best.ops.size()) - 1; i >= 0 && runs < maxRuns; --i)
        {
            Scenario trial = best;
            trial.ops.erase(trial.ops.begin() + i);
            ++runs;
            if (runScenario(trial).failed)
            {
                best = trial;
                changed = true;
            }
        }
    }
    return best;
}

Scenario builtAtOnce(const Scenario& s, int frame)
{
    Scenario out;
    out.seed = s.seed;
    out.frames = 1;
    out.pass = s.pass;
    for (Op op : s.ops)
        if (op.frame <= frame)
        {
            op.frame = -1;
            out.ops.push_back(op);
        }
    return out;
}

std::string idList(const Scenario& s)
{
    std::ostringstream o;
    o << "{";
    for (std::size_t i = 0; i < s.ops.size(); ++i)
        o << (i ? ", " : "") << s.ops[i].id;
    o << "}";
    return o.str();
}

} // namespace randomgraph
