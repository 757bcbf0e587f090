// SPDX-License-Identifier: MIT
// Drop-in fidelity (issue 10): a corpus of scenes built the way OpenSceneGraph's plugins and
// exporters build them, one fixed-function feature each, checked with the identity oracle
// (support/DropInOracle.h): the scene drawn by plain OSG against the same scene with its model
// below a barely non-linear DeformationGrid (the GPU path with the default program). Thresholds
// of the issue: silhouette mismatch <= 1%, mean colour difference <= 2%.
//
// Each case is checked to be able to fail: the scene with the feature off, drawn by plain OSG,
// must be outside the thresholds against the scene with it on (a nodekit that ignored the
// feature would draw about the former). The same case then gets its StateSets only after the
// first frames were drawn without them, and must still match (the state below a deformation is
// followed without DeformationNode::dirtySubgraphState()). Cases marked for the bake are also
// rendered under a real deformation (a bend and a twist) and compared with
// osgTrilinear::bakeDeformations drawn by plain OSG, where the deformation itself must be visible
// (the undeformed scene outside the thresholds against the bake).
//
// Measured numbers are printed ("[ oracle ]") and recorded as test properties. This file is the
// harness; the case table is DropInCorpus.h and DropInCorpus*Cases.cpp.

#include "DropInCorpus.h"

#include <support/DropInOracle.h>
#include <support/ImageCompare.h>

#include <osg/NodeVisitor>

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace testsupport;
using dropincorpus::corpus;
using dropincorpus::CorpusCase;

namespace
{

class DropInCorpusGLTest : public ::testing::TestWithParam<CorpusCase>
{
};

const OracleThresholds Thresholds;

void report(const char* what, const std::string& name, const OracleOutcome& o)
{
    std::printf("[ oracle ] %-8s %-30s silhouette %.4f  mean colour %.4f  (covered %u/%u)\n", what,
                name.c_str(), o.difference.silhouette, o.difference.meanColour,
                o.difference.coveredExpected, o.difference.coveredActual);
    ::testing::Test::RecordProperty(std::string(what) + "Silhouette",
                                    std::to_string(o.difference.silhouette));
    ::testing::Test::RecordProperty(std::string(what) + "MeanColour",
                                    std::to_string(o.difference.meanColour));
}

// Reports the outcome and expects it within the thresholds (its images written where not) and,
// with gpuPath, drawn by the GPU path.
void expectWithinThresholds(const char* what, const std::string& name, const OracleOutcome& o,
                            bool gpuPath)
{
    report(what, name, o);
    if (gpuPath)
    {
        EXPECT_TRUE(o.gpuPathTaken) << "the GPU path was not taken";
    }
    EXPECT_TRUE(o.difference.within(Thresholds))
        << "silhouette " << o.difference.silhouette << ", mean colour " << o.difference.meanColour;
    if (!o.difference.within(Thresholds))
        writeOracleImages(o, what);
}

std::function<OracleScene()> with(const CorpusCase& c, bool feature)
{
    return [c, feature]() { return c.build(feature); };
}

// Takes every StateSet off the model's nodes and drawables; returns what puts them back.
std::function<void()> detachStateSets(osg::Node& model)
{
    struct Collect : osg::NodeVisitor
    {
        Collect() : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN) {}
        std::vector<std::pair<osg::ref_ptr<osg::Node>, osg::ref_ptr<osg::StateSet>>> sets;
        void apply(osg::Node& node) override
        {
            if (node.getStateSet())
                sets.emplace_back(&node, node.getStateSet());
            traverse(node);
        }
    } collect;
    model.accept(collect);
    for (auto& p : collect.sets)
        p.first->setStateSet(nullptr);
    return [sets = collect.sets]()
    {
        for (const auto& p : sets)
            p.first->setStateSet(p.second.get());
    };
}

// The scene's state arrives after the first frames were drawn without it (a loader finishing,
// an application switching a feature on): picked up without DeformationNode::dirtySubgraphState().
void checkStateSetsAttachedLater(const CorpusCase& c)
{
    const OracleOutcome o = runIdentityOracle(
        [&c]()
        {
            OracleScene s = c.build(true);
            s.view.frames = 5;
            return s;
        },
        [](OracleScene& s)
        {
            const std::function<void()> attach = detachStateSets(*s.model);
            const std::function<void(unsigned int)> animate = s.view.beforeFrame;
            s.view.beforeFrame = [attach, animate](unsigned int i)
            {
                if (animate)
                    animate(i);
                if (i == 3)
                    attach();
            };
        });
    expectWithinThresholds("later", c.name, o, false);
}

TEST_P(DropInCorpusGLTest, IdentityOracle)
{
    const CorpusCase& c = GetParam();
    const OracleOutcome canFail = runPlainPair(with(c, true), with(c, false));
    report("feature", c.name, canFail);
    ASSERT_TRUE(canFail.difference.comparable);
    EXPECT_GT(canFail.difference.coveredExpected, 128u * 128u / 20)
        << "the content covers too little of the image";
    EXPECT_FALSE(canFail.difference.within(Thresholds))
        << "switching the feature off stays within the thresholds: the case could not fail";

    const OracleOutcome o = runIdentityOracle(with(c, true));
    expectWithinThresholds("identity", c.name, o, true);

    checkStateSetsAttachedLater(c);
}

class DropInCorpusBakeGLTest : public ::testing::TestWithParam<CorpusCase>
{
};

TEST_P(DropInCorpusBakeGLTest, RealDeformationMatchesBake)
{
    const CorpusCase& c = GetParam();
    const OracleOutcome o = runBakeOracle(with(c, true));
    expectWithinThresholds("bake", c.name, o, true);

    // The deformation must show, or matching the bake proves nothing.
    OracleOutcome visible;
    {
        OracleScene plain = c.build(true);
        visible.expected = o.expected;
        visible.actual = renderOracleView(plain.root.get(), plain.view);
        visible.difference = compareOracleRenders(visible.expected, visible.actual);
    }
    report("deformed", c.name, visible);
    EXPECT_FALSE(visible.difference.within(Thresholds))
        << "the real deformation hardly changes the picture";
}

std::string caseName(const ::testing::TestParamInfo<CorpusCase>& info)
{
    return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, DropInCorpusGLTest, ::testing::ValuesIn(corpus()), caseName);

// The cases whose feature the bake reproduces (the others say why not).
std::vector<CorpusCase> bakeCorpus()
{
    std::vector<CorpusCase> c;
    for (const CorpusCase& k : corpus())
        if (k.bake)
            c.push_back(k);
    return c;
}

INSTANTIATE_TEST_SUITE_P(Corpus, DropInCorpusBakeGLTest, ::testing::ValuesIn(bakeCorpus()),
                         caseName);

} // namespace
