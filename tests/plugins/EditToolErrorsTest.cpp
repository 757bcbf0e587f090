// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// osgtrilinear_edit's mistakes: each gives one line that names it and a failing exit status;
// the usage only on --help.
#include "PluginTestUtil.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

using namespace plugintest;

namespace
{

struct Mistake
{
    std::string arguments;
    std::string named; // a part of the one line
};

class EditToolMistake : public ::testing::TestWithParam<Mistake>
{
};

std::string editTool()
{
    return toolEnvironment() + "'" + OSGTRILINEAR_EDIT_TOOL + "' ";
}

} // namespace

TEST_P(EditToolMistake, OneLineThatNamesIt)
{
    const Mistake& m = GetParam();
    // A model that loads, for the mistakes in the options.
    const std::string model = perTest("model.osgt");
    ASSERT_TRUE(osgDB::writeNodeFile(*makeBoxGeode(osg::Vec3(1.0f, 1.0f, 1.0f), 1), model));
    std::string arguments = m.arguments;
    const std::size_t at = arguments.find("MODEL");
    if (at != std::string::npos)
        arguments.replace(at, 5, "'" + model + "'");

    std::string output;
    EXPECT_NE(run(editTool() + arguments + " --batch", output), 0) << output;
    EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << output;
    EXPECT_EQ(output.rfind("osgtrilinear_edit: ", 0), 0u) << output;
    EXPECT_NE(output.find(m.named), std::string::npos) << output;
    EXPECT_EQ(output.find("Options:"), std::string::npos) << "no usage block: " << output;
}

INSTANTIATE_TEST_SUITE_P(
    Arguments, EditToolMistake,
    ::testing::Values(Mistake{"", "no model given"},
                      Mistake{"--frob MODEL", "unrecognized option --frob"},
                      Mistake{"--grid 0 1 1 MODEL", "--grid needs at least one cell"},
                      Mistake{"MODEL MODEL", "one model expected"},
                      Mistake{"missing_model.osgt", "could not read 'missing_model.osgt'"},
                      Mistake{"--twist 90,w MODEL", "axis 'w' is not x, y or z"},
                      Mistake{"--twist abc MODEL", "'abc' is not a finite number"},
                      Mistake{"--torus 360 MODEL", "torus takes"}),
    [](const ::testing::TestParamInfo<Mistake>& info)
    { return "Case" + std::to_string(info.index); });

TEST(EditTool, HelpPrintsTheUsage)
{
    std::string output;
    EXPECT_EQ(run(editTool() + "--help", output), 0) << output;
    for (const char* option : {"--grid", "--twist", "--out", "--bake", "--headless", "--batch"})
        EXPECT_NE(output.find(option), std::string::npos) << option << " in:\n" << output;
}

// Issue 33: a PNG that cannot be written says why (the system's reason), and the editor does not
// then claim that it could not render.
TEST(EditTool, HeadlessIntoAMissingFolderSaysWhy)
{
    const std::string model = perTest("model.osgt");
    ASSERT_TRUE(osgDB::writeNodeFile(*makeBoxGeode(osg::Vec3(1.0f, 1.0f, 1.0f), 1), model));
    const std::string png = perTest("no-such-folder") + "/frame.png";
    std::string output;
    EXPECT_NE(run(editTool() + "'" + model + "' --headless '" + png + "' --size 64 48", output), 0)
        << output;
    EXPECT_NE(output.find("cannot write " + png + ": " + std::strerror(ENOENT)), std::string::npos)
        << output;
    EXPECT_NE(output.find("osgtrilinear_edit: could not write '" + png + "'"), std::string::npos)
        << output;
    EXPECT_EQ(output.find("could not render"), std::string::npos) << output;
}
