// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// What an application's own program costs below a non-linear deformation, per frame and in the
// first frame (derivation and compilation), on the headless renderer: the same mesh drawn
//   (a) with the application's plain program, undeformed (OpenSceneGraph alone);
//   (b) with a program that calls osgTrilinear_deformVertex() itself, deformed;
//   (c) with the plain program, deformed through the program the nodekit derives from it;
//   (d) with no program (the nodekit's default program, lighting off), deformed.
// Each variant gets a fresh viewer (so its first frame compiles its program); frame times are
// medians of interleaved rounds. Plain C++ timing loop; prints a markdown table.
#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/Shaders>
#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/math/Deformations>

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Program>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "BenchSupport.h"
#include "CommandLine.h"

namespace
{

const char* const PlainVertex = R"(#version 120
varying vec3 eyeNormal;
void main()
{
    eyeNormal = normalize(gl_NormalMatrix * gl_Normal);
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";

const char* const AwareVertex = R"(#version 130
vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);
vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);
varying vec3 eyeNormal;
void main()
{
    mat3 jacobian;
    vec4 ec = osgTrilinear_deformVertex(gl_Vertex, jacobian);
    eyeNormal = osgTrilinear_deformNormal(gl_Normal, jacobian);
    gl_Position = gl_ProjectionMatrix * ec;
}
)";

const char* const Fragment = R"(#version 120
varying vec3 eyeNormal;
void main()
{
    float d = max(dot(normalize(eyeNormal), normalize(vec3(0.3, 0.5, 1.0))), 0.0);
    gl_FragColor = vec4(vec3(1.0, 0.55, 0.1) * (0.2 + 0.8 * d), 1.0);
}
)";

// A w x h grid of vertices on a wavy sheet in [-2, 2] x [-1, 1], as indexed triangles.
osg::ref_ptr<osg::Geode> makeSheet(int w, int h)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> n = new osg::Vec3Array;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
        {
            const float x = -2.0f + 4.0f * i / (w - 1), y = -1.0f + 2.0f * j / (h - 1);
            v->push_back(osg::Vec3(x, y, 0.1f * std::sin(3.0f * x) * std::cos(3.0f * y)));
            n->push_back(osg::Vec3(0.0f, 0.0f, 1.0f));
        }
    osg::ref_ptr<osg::DrawElementsUInt> e = new osg::DrawElementsUInt(GL_TRIANGLES);
    for (int j = 0; j + 1 < h; ++j)
        for (int i = 0; i + 1 < w; ++i)
        {
            const unsigned int a = j * w + i, b = a + 1, c = a + w, d = c + 1;
            for (unsigned int k : {a, b, d, a, d, c})
                e->push_back(k);
        }
    g->setVertexArray(v.get());
    g->setNormalArray(n.get(), osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(e.get());
    g->setUseDisplayList(false);
    g->setUseVertexBufferObjects(true);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(g.get());
    return geode;
}

osg::ref_ptr<osg::Program> program(const char* vertex, bool aware)
{
    osg::ref_ptr<osg::Program> p = new osg::Program;
    p->addShader(new osg::Shader(osg::Shader::VERTEX, vertex));
    p->addShader(new osg::Shader(osg::Shader::FRAGMENT, Fragment));
    if (aware)
        osgTrilinear::addDeformationShaders(p.get(), osgTrilinear::DeformationNode::PRECISE);
    return p;
}

osg::ref_ptr<osg::Node> makeScene(char variant, osg::Node* sheet)
{
    namespace m = osgTrilinear::math;
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Group> parent = root;
    if (variant != 'a')
    {
        const m::Box box(m::Vec3(-2.0, -1.0, -0.2), m::Vec3(2.0, 1.0, 0.2));
        m::Grid g;
        m::Grid::sample(m::IVec3(16, 8, 1), box, m::bend(box, m::Axis::X, 2.0), g);
        osg::ref_ptr<osgTrilinear::DeformationGrid> grid = new osgTrilinear::DeformationGrid;
        grid->setGrid(g);
        root->addChild(grid.get());
        parent = grid;
    }
    parent->addChild(sheet);
    if (variant == 'd')
        root->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    else
        root->getOrCreateStateSet()->setAttribute(
            program(variant == 'b' ? AwareVertex : PlainVertex, variant == 'b').get());
    return root;
}

double nowMs()
{
    using namespace std::chrono;
    return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

struct Result
{
    std::vector<double> frames;
    std::vector<double> first;
};

// One round of a variant on a fresh viewer (so that its first frame compiles its program): the
// first frame, a warm-up and frames timed frames; false when one was not drawn.
bool measure(const osgTrilinear::RenderOptions& o, char variant, int side, int frames,
             Result& result)
{
    osg::ref_ptr<osg::Node> sheet = makeSheet(side, side);
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(o);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        return false;
    }
    viewer->setSceneData(makeScene(variant, sheet.get()).get());
    double t = nowMs();
    if (!viewer->renderFrame().drawn)
        return false;
    result.first.push_back(nowMs() - t);
    viewer->renderFrame(); // warm-up
    for (int f = 0; f < frames; ++f)
    {
        t = nowMs();
        if (!viewer->renderFrame().drawn)
            return false;
        result.frames.push_back(nowMs() - t);
    }
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    // Before the first frame and before any viewer.
    benchsupport::applyMallocSettings();

    int side = 320, rounds = 3, frames = 20, width = 640, height = 480;
    benchsupport::CommandLine line(argc, argv,
                                   "usage: osgtrilinear_bench_programs [--quick] [--side N] "
                                   "[--rounds N] [--frames N] [--size W H]");
    const int status = line.parse(
        [&](const std::string& a)
        {
            if (a == "--quick")
            {
                side = 32, rounds = 1, frames = 2;
                return true;
            }
            if (a == "--side")
                return line.integer(side, 2);
            if (a == "--rounds")
                return line.integer(rounds);
            if (a == "--size")
                return line.integer(width, 16) && line.integer(height, 16);
            if (a == "--frames")
                return line.integer(frames);
            return false;
        });
    if (status >= 0)
        return status;

    const char variants[] = {'a', 'b', 'c', 'd'};
    const char* const what[] = {"plain program, undeformed (OpenSceneGraph alone)",
                                "program calling osgTrilinear_deformVertex(), deformed",
                                "plain program, deformed (derived program)",
                                "no program (default program, unlit), deformed"};
    Result results[4];
    osgTrilinear::RenderOptions o;
    o.width = width;
    o.height = height;
    o.computeNearFar = false;
    o.zNear = 0.5;
    o.zFar = 50.0;
    o.viewMatrix =
        osg::Matrixd::lookAt(osg::Vec3d(0, 0, 7.0), osg::Vec3d(0, 0.5, 0), osg::Vec3d(0, 1, 0));
    for (int round = 0; round < rounds; ++round)
        for (int k = 0; k < 4; ++k)
        {
            const int v = (k + round) % 4;
            if (!measure(o, variants[v], side, frames, results[v]))
                return 1;
        }
    // The derivation itself (source rewrite and program copy) and a cached look-up, on the CPU.
    osg::ref_ptr<osg::Program> plain = program(PlainVertex, false);
    double t0 = nowMs();
    osgTrilinear::getDeformingProgram(plain.get(), osgTrilinear::DeformationNode::PRECISE);
    const double deriveMs = nowMs() - t0;
    t0 = nowMs();
    for (int i = 0; i < 1000; ++i)
        osgTrilinear::getDeformingProgram(plain.get(), osgTrilinear::DeformationNode::PRECISE);
    const double lookupUs = nowMs() - t0; // 1000 calls: ms = us per call
    std::printf("Deriving a program: %.3f ms; a cached look-up: %.2f us.\n\n", deriveMs, lookupUs);
    std::printf("Mesh: %d x %d vertices (%d triangles), viewport %dx%d, bend on 16x8x1 cells, "
                "%d rounds x %d frames per variant (fresh viewer each round).\n\n",
                side, side, 2 * (side - 1) * (side - 1), o.width, o.height, rounds, frames);
    std::printf(
        "| variant | what | median frame ms | median first frame ms |\n|---|---|---:|---:|\n");
    for (int v = 0; v < 4; ++v)
        std::printf("| (%c) | %s | %.2f | %.1f |\n", variants[v], what[v],
                    benchsupport::median(results[v].frames),
                    benchsupport::median(results[v].first));
    return 0;
}
