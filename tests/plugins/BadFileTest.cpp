// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// Every class of bad file has a committed sample (tests/data/plugins/bad/, made from valid
// files by tests/data/plugins/make_bad_samples.py): each is a failed read with an osg::notify
// message that names the problem; none crashes, hangs or allocates past
// math::Grid::MaxControlPoints.

#include "PluginTestUtil.h"

#include <osgDB/FileUtils>

using namespace plugintest;

namespace
{

struct BadFile
{
    std::string file;     // in tests/data/plugins/bad/
    std::string expected; // a part of the message
};

class BadFileRead : public ::testing::TestWithParam<BadFile>
{
protected:
    void SetUp() override { usePluginsOfThisBuild(); }
};

} // namespace

TEST_P(BadFileRead, FailsWithAMessage)
{
    const BadFile& bad = GetParam();
    const std::string path = dataDir() + "/bad/" + bad.file;
    ASSERT_TRUE(osgDB::fileExists(path)) << path;
    NotifyCapture notes;
    osgDB::ReaderWriter::ReadResult rr =
        osgDB::Registry::instance()->readNode(path, osgDB::Registry::instance()->getOptions());
    EXPECT_FALSE(rr.validNode()) << bad.file << " read as a scene";
    EXPECT_TRUE(notes.contains(bad.expected) ||
                rr.message().find(bad.expected) != std::string::npos)
        << bad.file << ": expected '" << bad.expected << "' in\n"
        << notes.text() << "\nread result: " << rr.message();
}

INSTANTIATE_TEST_SUITE_P(
    Samples, BadFileRead,
    ::testing::Values(
        // Truncated files.
        BadFile{"truncated-points.osgt", "Failed to read from stream"},
        BadFile{"truncated-points.osgb", "Failed to read from stream"},
        // Wrong array lengths.
        BadFile{"corners-7.osgt", "7 corners in the file, a cuboid has 8"},
        BadFile{"corners-9.osgb", "9 corners in the file, a cuboid has 8"},
        BadFile{"points-short-list.osgt", "ControlPoints"},
        // A point count that does not match the resolution.
        BadFile{"points-count-mismatch.osgt", "resolution 2x3x4 needs 60"},
        BadFile{"points-count-mismatch.osgb", "resolution 2x3x4 needs 60"},
        BadFile{"points-count-huge.osgt", "4294967295 points in the file"},
        BadFile{"points-count-huge.osgb", "4294967295 points in the file"},
        // NaN and infinity.
        BadFile{"points-nan.osgt", "not finite"}, BadFile{"points-nan.osgb", "not finite"},
        BadFile{"corners-inf.osgb", "not finite"}, BadFile{"domain-inf.osgt", "not finite"},
        // Finite values beyond math::MaxCoordinate.
        BadFile{"points-huge.osgt", "beyond +-1e30"}, BadFile{"points-huge.osgb", "beyond +-1e30"},
        BadFile{"domain-huge.osgt", "beyond +-1e30"}, BadFile{"corners-huge.osgb", "beyond +-1e30"},
        // Resolutions of 0, negative, past the caps.
        BadFile{"resolution-zero.osgt", "has an axis below 1"},
        BadFile{"resolution-negative.osgt", "has an axis below 1"},
        BadFile{"resolution-negative.osgb", "has an axis below 1"},
        BadFile{"resolution-per-axis-cap.osgt", "exceeds the cap of 1024 cells per axis"},
        BadFile{"resolution-gigabytes.osgt", "more than the cap of 4194304"},
        BadFile{"resolution-gigabytes.osgb", "more than the cap of 4194304"},
        // Empty and zero-extent domains.
        BadFile{"domain-empty.osgt", "domain box is empty (min above max)"},
        BadFile{"domain-zero-extent.osgt", "empty or of zero extent"},
        BadFile{"domain-empty.osgb", "domain box is empty (min above max)"},
        BadFile{"transform-domain-empty.osgt", "domain box is empty (min above max)"},
        // An evaluation mode that does not exist.
        BadFile{"mode-unknown.osgt", "unknown mode 'FAST'"},
        BadFile{"mode-unknown.osgb", "unknown mode 7"},
        // An interpolation that does not exist, a resolution word that is not a number.
        BadFile{"interpolation-unknown.osgt", "unknown interpolation 'QUINTIC'"},
        BadFile{"interpolation-unknown.osgb", "unknown interpolation 9"},
        BadFile{"resolution-word.osgt", "'two' is not a resolution"},
        // Attachments, anchors inline (plain numbers): counts, words, weights, truncation.
        BadFile{"anchors-count-huge.osgt",
                "3 x 4000000000 anchors: each side must be in [1, 1025]"},
        BadFile{"anchors-count-huge.osgb", "100000 x 100000 anchors: each side must be in"},
        BadFile{"anchors-marker-unknown.osgt", "'INLINED' is neither INLINE nor a column count"},
        BadFile{"anchors-short-list.osgt", "anchor 4: '}' is not a vertex index"},
        BadFile{"anchors-truncated.osgb", "Failed to read from stream"},
        BadFile{"anchor-vertex-word.osgt", "anchor 0: 'one' is not a vertex index"},
        BadFile{"anchor-position-zero-sum.osgt",
                "anchor 0 (position): barycentric coordinates sum to zero"},
        BadFile{"anchor-position-relative-zero-sum.osgb",
                "sum to zero (relative to the largest weight)"},
        BadFile{"anchor-tangent-nan.osgb", "anchor 0 (tangent point): a value is not finite"},
        BadFile{"anchor-position-huge.osgb", "anchor 0 (position): a value is beyond +-1e30"},
        // Attachments of older files, anchors as nested osgTrilinear::Anchor objects.
        BadFile{"anchors-nested-count-huge.osgb", "3 x 100000 anchors: each side must be in"},
        BadFile{"anchor-nested-vertex-word.osgt", "Anchor::Vertices: 'x' is not a vertex index"},
        BadFile{"anchor-nested-position-zero-sum.osgt",
                "Anchor::Position: barycentric coordinates sum to zero"},
        BadFile{"anchor-nested-tangent-inf.osgb", "Anchor::TangentPoint: a value is not finite"},
        BadFile{"grid-without-points.osgt", "resolution 2x832x1024 without its control points"},
        BadFile{"grid-without-points.osgb", "resolution 2x832x1024 without its control points"},
        BadFile{"pose-name-huge.osgb", "UpdateLattice::Poses: a name of 2147483632 bytes"},
        BadFile{"pose-name-unterminated.osgt", "UpdateLattice::Poses: the file ends inside a name"},
        // The serializer fuzzer's find (a hang): poses without their brackets, read to the end of
        // the file; the look for a "Pose" word there left the stream failed but not at its end,
        // and osgDB's skip to the end bracket looped for ever.
        BadFile{"poses-without-bracket.osgt", "UpdateLattice::Poses: the file ends before a name"},
        // Composition settings out of the setters' ranges (which would keep the default).
        BadFile{"settings-tolerance-negative.osgt", "CompositionTolerance: -0.5 is not in (0, 1)"},
        BadFile{"settings-tolerance-nan.osgt", "CompositionTolerance: a value is not finite"},
        BadFile{"settings-tolerance-nan.osgb", "CompositionTolerance: nan is not in (0, 1)"},
        BadFile{"settings-tolerance-one.osgx", "CompositionTolerance: 1 is not in (0, 1)"},
        BadFile{"settings-cap-zero.osgt",
                "MaxCompositionResolution: 0 cells per axis is not in 1..1024"},
        BadFile{"settings-cap-zero.osgb",
                "MaxCompositionResolution: 0 cells per axis is not in 1..1024"},
        BadFile{"settings-cap-negative.osgt", "MaxCompositionResolution: '-3' is not a cell count"},
        BadFile{"settings-cap-huge.osgb",
                "MaxCompositionResolution: 4294967295 cells per axis is not in 1..1024"},
        // Strength outside [0, 1], border rules that do not exist or on a node without one.
        BadFile{"strength-two.osgt", "Strength: 2 is not in [0, 1]"},
        BadFile{"strength-nan.osgt", "Strength: a value is not finite"},
        BadFile{"strength-negative.osgb", "Strength: -0.25 is not in [0, 1]"},
        BadFile{"border-unknown.osgt", "unknown border rule 'MIRROR'"},
        BadFile{"border-unknown.osgb", "unknown border rule 5 (expected 0 to 2)"},
        BadFile{"border-on-transform.osgt", "a TrilinearTransform has no border rule"}),
    [](const ::testing::TestParamInfo<BadFile>& info)
    {
        std::string name = info.param.file;
        for (char& c : name)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return name;
    });

namespace
{

// Reads a file and returns the read result's message (the last exception's: osgDB keeps the last
// one thrown).
std::string failureOf(const std::string& path, bool& valid)
{
    NotifyCapture notes;
    osgDB::ReaderWriter::ReadResult rr =
        osgDB::Registry::instance()->readNode(path, osgDB::Registry::instance()->getOptions());
    valid = rr.validNode();
    return rr.message();
}

} // namespace

// A list that fails half-read must be closed for osgDB's binary reader, which seeks to the end of
// the innermost open block when an object is done: left open, the enclosing object ended at the
// list's end and osgDB read the next sibling's class name from inside the list (a garbage string
// size: gigabytes allocated, 7-13 s spent, and its own "Failed to read" message last). (The
// lists of grids and transforms are their objects' last properties: their end is the object's.)
TEST(BadFileSiblings, AFailedListInBinaryLeavesTheRestOfTheFileAligned)
{
    usePluginsOfThisBuild();
    // An attachment of an older file whose nested anchor fails: its anchor list is followed by
    // the attachment's thickness, offset, width and flag, and the attachment by a Geode.
    bool valid = true;
    const std::string anchorMessage =
        failureOf(dataDir() + "/bad/anchor-nested-tangent-inf.osgb", valid);
    EXPECT_FALSE(valid);
    EXPECT_NE(anchorMessage.find("Anchor::TangentPoint: a value is not finite"), std::string::npos)
        << anchorMessage;
}
