// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// osgtrilinear_edit --batch run as a program (issue 22): --move and --set land where asked (the
// file read back against the unedited file's points plus the displacements, in double), an
// --edits file does what the same options do, and --pose records UpdateLattice poses whose
// animation, written with the scene and read back, plays each pose at its time.
#include "EditToolTestUtil.h"

#include "../attachment/AttachmentTestUtil.h" // update traversals without a viewer

#include <osgTrilinear/lattice/UpdateLattice>

#include <fstream>

using namespace plugintest;
using namespace osgTrilinear;

namespace
{

// Writes a 2 x 1 x 0.5 box and returns its file.
std::string writeBox()
{
    osg::ref_ptr<osg::Geode> box = makeBoxGeode(osg::Vec3(2.0f, 1.0f, 0.5f), 2);
    EXPECT_TRUE(osgDB::writeNodeFile(*box, perTest("box.osgt")));
    return perTest("box.osgt");
}

// Runs the tool on the box with a new 2x1x1 lattice and the given edits into out; rc 0 asserted.
void editBox(const std::string& edits, const std::string& out)
{
    std::string output;
    const int rc = edittest::runTool(
        "'" + writeBox() + "' --grid 2 1 1 " + edits + " --batch --out '" + out + "'", output);
    ASSERT_EQ(rc, 0) << output;
}

// The first DeformationGrid below node.
DeformationGrid* findGrid(osg::Node* node)
{
    if (DeformationGrid* g = dynamic_cast<DeformationGrid*>(node))
        return g;
    if (osg::Group* group = node ? node->asGroup() : nullptr)
        for (unsigned int c = 0; c < group->getNumChildren(); ++c)
            if (DeformationGrid* g = findGrid(group->getChild(c)))
                return g;
    return nullptr;
}

std::vector<osg::Vec3d> pointsOf(const std::string& file, osg::ref_ptr<osg::Node>& holder)
{
    holder = osgDB::readRefNodeFile(file);
    DeformationGrid* g = findGrid(holder.get());
    EXPECT_TRUE(g) << file;
    return g ? g->getControlPoints() : std::vector<osg::Vec3d>();
}

// Index of lattice point (i, j, k) of a 2x1x1 lattice, x fastest.
std::size_t at(int i, int j, int k)
{
    return std::size_t(i + 3 * (j + 2 * k));
}

} // namespace

TEST(EditBatch, MovesAndSetsLandWhereAsked)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> a, b;
    editBox("", perTest("rest.osgt"));
    const std::vector<osg::Vec3d> rest = pointsOf(perTest("rest.osgt"), a);
    ASSERT_EQ(rest.size(), 12u);

    editBox("--move 1,0,1,0.25,-0.5,0.125 --set 2,1,0,3,4.5,-5 --move 1,0,1,0.1,0,1e-3",
            perTest("moved.osgt"));
    const std::vector<osg::Vec3d> moved = pointsOf(perTest("moved.osgt"), b);
    ASSERT_EQ(moved.size(), rest.size());
    std::vector<osg::Vec3d> expected = rest;
    expected[at(1, 0, 1)] =
        (rest[at(1, 0, 1)] + osg::Vec3d(0.25, -0.5, 0.125)) + osg::Vec3d(0.1, 0.0, 1e-3);
    expected[at(2, 1, 0)] = osg::Vec3d(3.0, 4.5, -5.0);
    EXPECT_EQ(moved, expected); // bit for bit: the same double additions

    // The same edits from a file, with a comment and a blank line.
    {
        std::ofstream f(perTest("edits.txt"));
        f << "# two moves and a set\nmove 1,0,1,0.25,-0.5,0.125\n\nset 2,1,0,3,4.5,-5\n"
             "move 1,0,1,0.1,0,1e-3  # again\n";
    }
    editBox("--edits '" + perTest("edits.txt") + "'", perTest("file.osgt"));
    EXPECT_EQ(pointsOf(perTest("file.osgt"), b), expected);
}

TEST(EditBatch, BadEditsFailNamingTheMistake)
{
    usePluginsOfThisBuild();
    const std::string box = writeBox();
    const std::pair<std::string, std::string> cases[] = {
        {"--move 3,0,0,1,0,0", "outside the lattice"},
        {"--move 1,0,0,1,0", "expected i,j,k,dx,dy,dz"},
        {"--set 0,0,0,1,nan,0", "expected i,j,k,x,y,z"},
        {"--pose a,1 --pose b,0.5", "must increase"},
        {"--pose a,1 --pose a,2", "recorded twice"},
        {"--edits '" + perTest("bad.txt") + "'", "bad.txt:2: unknown edit 'mvoe'"},
        {"--lattice 1 --move 0,0,0,1,0,0", "--lattice 1"},
    };
    {
        std::ofstream f(perTest("bad.txt"));
        f << "move 0,0,0,1,0,0\nmvoe 0,0,0,1,0,0\n";
    }
    for (const auto& c : cases)
    {
        std::string output;
        const int rc = edittest::runTool("'" + box + "' --grid 2 1 1 " + c.first +
                                             " --batch --out '" + perTest("never.osgt") + "'",
                                         output);
        EXPECT_NE(rc, 0) << c.first;
        EXPECT_NE(output.find(c.second), std::string::npos) << c.first << ": " << output;
    }
    std::ifstream never(perTest("never.osgt"));
    EXPECT_FALSE(never.good()); // nothing written
}

TEST(EditBatch, PosesRoundTripIntoUpdateLatticeAndPlayBack)
{
    usePluginsOfThisBuild();
    osg::ref_ptr<osg::Node> a;
    editBox("", perTest("rest.osgt"));
    const std::vector<osg::Vec3d> rest = pointsOf(perTest("rest.osgt"), a);
    ASSERT_EQ(rest.size(), 12u);
    editBox("--pose start,0 --move 2,0,0,0,0,1.5 --pose lift,1 --set 0,1,1,-1,2,3 --pose "
            "pinch,2.5",
            perTest("posed.osgt"));

    std::vector<osg::Vec3d> lift = rest, pinch;
    lift[at(2, 0, 0)] = rest[at(2, 0, 0)] + osg::Vec3d(0.0, 0.0, 1.5);
    pinch = lift;
    pinch[at(0, 1, 1)] = osg::Vec3d(-1.0, 2.0, 3.0);

    osg::ref_ptr<osg::Node> root = osgDB::readRefNodeFile(perTest("posed.osgt"));
    ASSERT_TRUE(root);
    EXPECT_TRUE(dynamic_cast<PlayingAnimationManager*>(root->getUpdateCallback()));
    DeformationGrid* grid = findGrid(root.get());
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->getControlPoints(), pinch); // the points as last edited
    UpdateLattice* cb = dynamic_cast<UpdateLattice*>(grid->getUpdateCallback());
    ASSERT_TRUE(cb);
    ASSERT_EQ(cb->getPoses().size(), 3u);
    EXPECT_EQ(cb->getPoses()[0].name, "start");
    EXPECT_EQ(cb->getPoses()[0].points, rest);
    EXPECT_EQ(cb->getPoses()[1].name, "lift");
    EXPECT_EQ(cb->getPoses()[1].points, lift);
    EXPECT_EQ(cb->getPoses()[2].name, "pinch");
    EXPECT_EQ(cb->getPoses()[2].points, pinch);

    // Played from the first update (at 10 s): each pose at its time, bit for bit, and the blend
    // rest + sum w (pose - rest) between (rest being the identity lattice, the "start" pose).
    attachtest::update(root.get(), 0, 10.0);
    attachtest::update(root.get(), 1, 10.0);
    EXPECT_EQ(grid->getControlPoints(), rest);
    attachtest::update(root.get(), 2, 11.0);
    EXPECT_EQ(grid->getControlPoints(), lift);
    attachtest::update(root.get(), 3, 11.75); // half-way from lift to pinch
    for (std::size_t n = 0; n < rest.size(); ++n)
    {
        const osg::Vec3d blend = rest[n] + (lift[n] - rest[n]) * 0.5 + (pinch[n] - rest[n]) * 0.5;
        EXPECT_LT((grid->getControlPoints()[n] - blend).length(), 1e-6) << n;
    }
    attachtest::update(root.get(), 4, 12.5);
    EXPECT_EQ(grid->getControlPoints(), pinch);
}
