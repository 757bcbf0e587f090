// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Keyframed lattices (issue 13): an osgAnimation::BasicAnimationManager plays weight channels that
// UpdateLattice blends into a DeformationGrid's control points; the whole scene goes through a
// .osgt and back (poses bit for bit) and, played after reloading, shows each pose at its keyed
// time and the documented blend between.
#include "PluginTestUtil.h"

#include "../attachment/AttachmentTestUtil.h" // update traversals without a viewer

#include <osgTrilinear/lattice/UpdateLattice>

#include <osgAnimation/BasicAnimationManager>
#include <osgAnimation/Channel>

using namespace plugintest;
using namespace osgTrilinear;

namespace
{

std::vector<osg::Vec3d> restLattice()
{
    // The identity of the domain (0,0,0)-(2,1,1) at 2x1x1, x fastest.
    std::vector<osg::Vec3d> p;
    for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= 1; ++j)
            for (int i = 0; i <= 2; ++i)
                p.emplace_back(i * 1.0, j * 1.0, k * 1.0);
    return p;
}

std::vector<osg::Vec3d> pose(double a)
{
    std::vector<osg::Vec3d> p = restLattice();
    for (std::size_t n = 0; n < p.size(); ++n)
        p[n] += osg::Vec3d(0.1 * a * n, -0.3 * a, a * (n % 3) / 7.0);
    return p;
}

osgAnimation::FloatLinearChannel* weightChannel(const std::string& name,
                                                const std::vector<std::pair<double, float>>& keys)
{
    osgAnimation::FloatLinearChannel* c = new osgAnimation::FloatLinearChannel;
    c->setName(name);
    c->setTargetName("lattice");
    for (const auto& k : keys)
        c->getOrCreateSampler()->getOrCreateKeyframeContainer()->push_back(
            osgAnimation::FloatKeyframe(k.first, k.second));
    return c;
}

osg::ref_ptr<osg::Group> makeScene(osgAnimation::BasicAnimationManager* manager)
{
    osg::ref_ptr<DeformationGrid> grid = new DeformationGrid;
    grid->setDomain(osg::BoundingBoxd(0.0, 0.0, 0.0, 2.0, 1.0, 1.0));
    grid->setResolution(2, 1, 1);
    grid->addChild(makeBoxGeode(osg::Vec3(2.0f, 1.0f, 1.0f), 2).get());
    osg::ref_ptr<UpdateLattice> cb = new UpdateLattice("lattice");
    cb->addPose("bend", pose(1.0));
    cb->addPose("squash", pose(-2.0));
    grid->setUpdateCallback(cb.get());

    osg::ref_ptr<osgAnimation::Animation> anim = new osgAnimation::Animation;
    anim->setName("wiggle");
    anim->addChannel(weightChannel("bend", {{0.0, 0.0f}, {1.0, 1.0f}, {2.0, 0.0f}}));
    anim->addChannel(weightChannel("squash", {{0.0, 0.0f}, {1.0, 0.0f}, {2.0, 1.0f}}));
    anim->setPlayMode(osgAnimation::Animation::ONCE);
    manager->registerAnimation(anim.get());
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(grid.get());
    root->setUpdateCallback(manager);
    return root;
}

} // namespace

class KeyframedLatticeFile : public ::testing::TestWithParam<std::string>
{
};

// Text and binary (the binary file is also the base of the bad-file samples of pose names).
TEST_P(KeyframedLatticeFile, RoundTripPlaysThePosesAtTheKeyedTimes)
{
    usePluginsOfThisBuild();
    const std::string file = perTest("keyed." + GetParam());
    osg::ref_ptr<osg::Group> original = makeScene(new osgAnimation::BasicAnimationManager);
    ASSERT_TRUE(osgDB::writeNodeFile(*original, file));
    const std::string text = readText(file);
    EXPECT_EQ(text.find("Unsupported wrapper"), std::string::npos);
    // (.osgx spells "::" as "--".)
    EXPECT_NE(text.find(GetParam() == "osgx" ? "osgTrilinear--UpdateLattice"
                                             : "osgTrilinear::UpdateLattice"),
              std::string::npos);

    osg::ref_ptr<osg::Group> root = dynamic_cast<osg::Group*>(osgDB::readRefNodeFile(file).get());
    ASSERT_TRUE(root);
    DeformationGrid* grid = dynamic_cast<DeformationGrid*>(root->getChild(0));
    ASSERT_TRUE(grid);
    UpdateLattice* cb = dynamic_cast<UpdateLattice*>(grid->getUpdateCallback());
    ASSERT_TRUE(cb);
    ASSERT_EQ(cb->getPoses().size(), 2u);
    EXPECT_EQ(cb->getName(), "lattice");
    EXPECT_EQ(cb->getPoses()[0].name, "bend");
    EXPECT_EQ(cb->getPoses()[0].points, pose(1.0));
    EXPECT_EQ(cb->getPoses()[1].points, pose(-2.0));
    osgAnimation::BasicAnimationManager* manager =
        dynamic_cast<osgAnimation::BasicAnimationManager*>(root->getUpdateCallback());
    ASSERT_TRUE(manager);
    ASSERT_EQ(manager->getAnimationList().size(), 1u);

    attachtest::update(root.get(), 0, 0.0); // links the channels
    manager->playAnimation(manager->getAnimationList()[0].get());
    attachtest::update(root.get(), 1, 0.0);
    EXPECT_EQ(grid->getControlPoints(), restLattice());
    attachtest::update(root.get(), 2, 1.0);
    EXPECT_EQ(grid->getControlPoints(), pose(1.0));
    attachtest::update(root.get(), 3,
                       1.5); // half of each: rest + (bend - rest) / 2 + (squash - rest) / 2
    const std::vector<osg::Vec3d> rest = restLattice(), a = pose(1.0), b = pose(-2.0);
    for (std::size_t n = 0; n < rest.size(); ++n)
        EXPECT_LT((grid->getControlPoints()[n] -
                   (rest[n] + (a[n] - rest[n]) * 0.5 + (b[n] - rest[n]) * 0.5))
                      .length(),
                  1e-6)
            << n;
    attachtest::update(root.get(), 4, 2.0);
    EXPECT_EQ(grid->getControlPoints(), pose(-2.0));
}

INSTANTIATE_TEST_SUITE_P(Formats, KeyframedLatticeFile, ::testing::Values("osgt", "osgb", "osgx"),
                         [](const ::testing::TestParamInfo<std::string>& info)
                         { return info.param; });

// Text files written before each pose became a "Pose" property (the name first) read the same.
TEST(KeyframedLattice, TextWithoutPosePropertiesReads)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Group> original = makeScene(new osgAnimation::BasicAnimationManager);
    ASSERT_TRUE(osgDB::writeNodeFile(*original, perTest("keyed.osgt")));
    std::string text = readText(perTest("keyed.osgt"));
    int removed = 0;
    for (std::size_t at = text.find("Pose \""); at != std::string::npos;
         at = text.find("Pose \"", at))
    {
        text.erase(at, 5);
        ++removed;
    }
    ASSERT_EQ(removed, 2);
    writeText(perTest("old.osgt"), text);
    NotifyCapture capture;
    osg::ref_ptr<osg::Group> root =
        dynamic_cast<osg::Group*>(osgDB::readRefNodeFile(perTest("old.osgt")).get());
    ASSERT_TRUE(root) << capture.text();
    DeformationGrid* grid = dynamic_cast<DeformationGrid*>(root->getChild(0));
    ASSERT_TRUE(grid);
    UpdateLattice* cb = dynamic_cast<UpdateLattice*>(grid->getUpdateCallback());
    ASSERT_TRUE(cb);
    ASSERT_EQ(cb->getPoses().size(), 2u);
    EXPECT_EQ(cb->getPoses()[0].name, "bend");
    EXPECT_EQ(cb->getPoses()[0].points, pose(1.0));
    EXPECT_EQ(cb->getPoses()[1].points, pose(-2.0));
}

TEST(KeyframedLattice, BadPosesAreRefused)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Group> original = makeScene(new osgAnimation::BasicAnimationManager);
    ASSERT_TRUE(osgDB::writeNodeFile(*original, perTest("keyed.osgt")));
    std::string text = readText(perTest("keyed.osgt"));
    // A pose count far past the limit fails the read instead of allocating.
    const std::size_t at = text.find("Poses 2");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 7, "Poses 4000000000");
    writeText(perTest("bad.osgt"), text);
    NotifyCapture capture;
    EXPECT_FALSE(osgDB::readRefNodeFile(perTest("bad.osgt")));
    EXPECT_TRUE(capture.contains("UpdateLattice::Poses")) << capture.text();
}

// A PlayingAnimationManager plays its animations from its first update, with no playAnimation()
// call (as in osgviewer): the poses come at the keyed times after that first update.
TEST(KeyframedLattice, PlayingManagerPlaysAFileWithoutACall)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Group> original = makeScene(new PlayingAnimationManager);
    ASSERT_TRUE(osgDB::writeNodeFile(*original, perTest("playing.osgb")));
    osg::ref_ptr<osg::Group> root =
        dynamic_cast<osg::Group*>(osgDB::readRefNodeFile(perTest("playing.osgb")).get());
    ASSERT_TRUE(root);
    ASSERT_TRUE(dynamic_cast<PlayingAnimationManager*>(root->getUpdateCallback()));
    DeformationGrid* grid = dynamic_cast<DeformationGrid*>(root->getChild(0));
    ASSERT_TRUE(grid);
    attachtest::update(root.get(), 0, 5.0);
    attachtest::update(root.get(), 1, 5.0);
    EXPECT_EQ(grid->getControlPoints(), restLattice());
    attachtest::update(root.get(), 2, 6.0);
    EXPECT_EQ(grid->getControlPoints(), pose(1.0));
    attachtest::update(root.get(), 3, 7.0);
    EXPECT_EQ(grid->getControlPoints(), pose(-2.0));
}
