// SPDX-License-Identifier: MIT
#include "HelixScene.h"

#include "BenchSupport.h"
#include "FrameTiming.h"

#include <osgTrilinear/DeformationGrid>
#include <osgTrilinear/math/Deformations>

#include <cmath>
#include <cstdio>

namespace renderbench
{

using namespace benchsupport;

namespace
{

namespace m = osgTrilinear::math;

// A small lit program that reads the per-object uniform (variant MU).
osg::ref_ptr<osg::Program> makePerObjectProgram()
{
    osg::ref_ptr<osg::Program> program = new osg::Program;
    program->addShader(new osg::Shader(osg::Shader::VERTEX, R"(#version 120
uniform vec3 bench_objectParameters[10];
varying vec4 colour;
void main()
{
    vec3 n = normalize(gl_NormalMatrix * gl_Normal);
    float d = max(dot(n, normalize(gl_LightSource[0].position.xyz)), 0.0);
    colour = gl_FrontMaterial.ambient * 0.2 + gl_FrontMaterial.diffuse * d +
             vec4(bench_objectParameters[9] * 1e-6, 0.0);
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)"));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT, R"(#version 120
varying vec4 colour;
void main() { gl_FragColor = colour; }
)"));
    return program;
}

} // namespace

HelixScene buildHelix(const Config& cfg)
{
    HelixScene scene;
    const int count = cfg.helixCount;
    scene.sphere = makeSphere(cfg.helixRings, cfg.helixSegments);
    for (int i = 0; i < count; ++i)
    {
        const double t = count > 1 ? double(i) / double(count - 1) : 0.0;
        const double a = 2.0 * osg::PI * Turns * t;
        scene.centres.push_back(osg::Vec3d(HelixRadius * std::cos(a), HelixRadius * std::sin(a),
                                           HelixHeight * (t - 0.5)));
    }
    // The global non-linear grid over the helix: a twist of 90 degrees about z, 8x8x8 cells.
    const double r = SphereRadius;
    const m::Box helixBox(
        m::Vec3(-HelixRadius - 2 * r, -HelixRadius - 2 * r, -0.5 * HelixHeight - 2 * r),
        m::Vec3(HelixRadius + 2 * r, HelixRadius + 2 * r, 0.5 * HelixHeight + 2 * r));
    m::Grid global;
    m::Grid::sample(m::IVec3(8), helixBox, m::twist(helixBox, m::Axis::Z, 0.5 * osg::PI), global);
    auto globalGrid = [&]()
    {
        osg::ref_ptr<osgTrilinear::DeformationGrid> d = new osgTrilinear::DeformationGrid;
        d->setGrid(global);
        return d;
    };

    scene.plain = new osg::Group;
    scene.addMatrixHelix(scene.plain.get());
    osg::ref_ptr<osg::Group> perObject = new osg::Group;
    perObject->getOrCreateStateSet()->setAttributeAndModes(makePerObjectProgram().get());
    scene.addMatrixHelix(perObject.get(), true);
    osg::ref_ptr<osgTrilinear::DeformationGrid> gridMatrix = globalGrid();
    scene.addMatrixHelix(gridMatrix.get());
    osg::ref_ptr<osgTrilinear::DeformationGrid> gridLinear = globalGrid();
    scene.addTrilinearHelix(gridLinear.get(), false);
    osg::ref_ptr<osgTrilinear::DeformationGrid> gridNonLinear = globalGrid();
    scene.addTrilinearHelix(gridNonLinear.get(), true);
    if (gridLinear->getNumChildren() > 0 &&
        !static_cast<osgTrilinear::DeformationNode*>(gridLinear->getChild(0))->isLinear())
        std::fprintf(stderr, "warning: the 'linear' TrilinearTransforms are not linear\n");
    if (!scene.nonLinearNodes.empty() && scene.nonLinearNodes[0]->isLinear())
        std::fprintf(stderr, "warning: the 'non-linear' TrilinearTransforms are linear\n");

    scene.sw = new osg::Switch;
    scene.sw->getOrCreateStateSet()->setAttributeAndModes(makeMaterial().get());
    scene.sw->addChild(scene.plain.get());
    scene.sw->addChild(perObject.get());
    scene.sw->addChild(gridMatrix.get());
    scene.sw->addChild(gridLinear.get());
    scene.sw->addChild(gridNonLinear.get());
    return scene;
}

osg::ref_ptr<osgTrilinear::HeadlessViewer>
makeHelixViewer(const Config& cfg, const HelixScene& scene,
                osgViewer::ViewerBase::ThreadingModel model)
{
    osgTrilinear::RenderOptions options;
    options.width = cfg.cullWidth;
    options.height = cfg.cullHeight;
    options.captureColor = false;
    options.threadingModel = model;
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
    {
        std::fprintf(stderr, "error: no headless context\n");
        return nullptr;
    }
    enableStats(*viewer);
    viewer->setSceneData(scene.plain.get());
    viewer->setViewMatrix(viewer->getCamera()->getViewMatrix());
    return viewer;
}

} // namespace renderbench
