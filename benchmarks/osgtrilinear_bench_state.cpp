// SPDX-License-Identifier: MIT
// The per-frame cost of following the fixed-function state below a deformation: the signature
// of a subgraph's StateSets that NonLinearImplementation takes at every cull of an outermost
// deformation (FixedFunctionState.cpp, compiled in), against mirroring the defines again, for
// subgraphs of N nodes each with a StateSet (GL_LIGHTING, a Material, a texture and a TexGen on
// unit 0, GL_NORMALIZE) and a Geometry without a colour array.
#include "state/FixedFunctionState.h"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Material>
#include <osg/TexGen>
#include <osg/Texture2D>

#include <benchmark/benchmark.h>

namespace
{

osg::ref_ptr<osg::Group> makeSubgraph(int nodes)
{
    osg::ref_ptr<osg::Group> root = new osg::Group;
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
    for (int i = 0; i < nodes; ++i)
    {
        osg::ref_ptr<osg::Group> group = new osg::Group;
        osg::StateSet* ss = group->getOrCreateStateSet();
        ss->setMode(GL_LIGHTING, osg::StateAttribute::ON);
        ss->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
        ss->setAttributeAndModes(new osg::Material);
        ss->setTextureAttributeAndModes(0, texture.get());
        ss->setTextureAttributeAndModes(0, new osg::TexGen);
        osg::ref_ptr<osg::Geode> geode = new osg::Geode;
        geode->addDrawable(new osg::Geometry);
        group->addChild(geode.get());
        root->addChild(group.get());
    }
    return root;
}

void Signature(benchmark::State& state)
{
    osg::ref_ptr<osg::Group> root = makeSubgraph(int(state.range(0)));
    osgTrilinear::SubgraphStateWatch watch;
    watch.update(*root); // the first cull mirrors
    for (auto _ : state)
        benchmark::DoNotOptimize(watch.update(*root)); // unchanged: the signature only
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(Signature)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void MirrorAgain(benchmark::State& state)
{
    osg::ref_ptr<osg::Group> root = makeSubgraph(int(state.range(0)));
    osgTrilinear::SubgraphStateWatch watch;
    for (auto _ : state)
    {
        watch.invalidate(); // what dirtySubgraphState() or a change costs
        benchmark::DoNotOptimize(watch.update(*root));
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(MirrorAgain)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
