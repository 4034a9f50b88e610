#include "io/bvh_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace improv::io {
namespace {

// A T-pose arm: Hips at 90 cm with a left arm out along +x, its forearm bending about y.
constexpr std::string_view kArm = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 90 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftArm
  {
    OFFSET 20 50 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftForeArm
    {
      OFFSET 30 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 25 0 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.5
0 90 0 0 0 0 0 0 0 0 0 0
10 91 -5 0 0 0 0 0 0 0 0 -90
)";

struct Read {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<motion::Clip> clip;
  explicit Read(std::string text, const BvhLimits& limits = {}) {
    const std::uint32_t file = sources.add("arm.bvh", std::move(text));
    clip = read_bvh(file, sources.file(file).text(), diagnostics, limits);
  }
  std::string errors() const { return diagnostics.render(sources); }
};

TEST(BvhReader, ReadsTheHierarchyOffsetsAndEndSites) {
  Read r{std::string(kArm)};
  ASSERT_TRUE(r.clip) << r.errors();
  const motion::Clip& clip = *r.clip;
  ASSERT_EQ(clip.joints.size(), 3u);
  EXPECT_EQ(clip.joints[0].name, "Hips");
  EXPECT_EQ(clip.joints[0].parent, motion::kNoJoint);
  EXPECT_EQ(clip.joints[2].name, "LeftForeArm");
  EXPECT_EQ(clip.joints[2].parent, 1u);
  EXPECT_DOUBLE_EQ(clip.joints[1].offset.x, 20);
  EXPECT_DOUBLE_EQ(clip.joints[1].offset.y, 50);
  EXPECT_FALSE(clip.joints[1].has_end);
  EXPECT_TRUE(clip.joints[2].has_end);
  EXPECT_DOUBLE_EQ(clip.joints[2].end.x, 25);
  EXPECT_EQ(clip.find_joint("LeftArm"), 1u);
  EXPECT_EQ(clip.find_joint("leftarm"), motion::kNoJoint);
}

TEST(BvhReader, ReadsFramesRootPositionsAndRotationsInTheChannelOrder) {
  Read r{std::string(kArm)};
  ASSERT_TRUE(r.clip) << r.errors();
  const motion::Clip& clip = *r.clip;
  EXPECT_EQ(clip.frame_count, 2u);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.5);
  EXPECT_DOUBLE_EQ(clip.duration(), 0.5);
  EXPECT_DOUBLE_EQ(clip.root_positions[1].x, 10);
  EXPECT_DOUBLE_EQ(clip.root_positions[1].y, 91);
  EXPECT_DOUBLE_EQ(clip.root_positions[1].z, -5);
  // Frame 0 is the rest pose; frame 1 turns the forearm -90° about y.
  EXPECT_DOUBLE_EQ(clip.rotation(0, 2).w, 1);
  const motion::Quat q = clip.rotation(1, 2);
  EXPECT_NEAR(q.w, std::cos(-M_PI / 4), 1e-12);
  EXPECT_NEAR(q.y, std::sin(-M_PI / 4), 1e-12);
  EXPECT_NEAR(q.x, 0, 1e-12);
  EXPECT_NEAR(q.z, 0, 1e-12);
}

TEST(BvhReader, ComposesEulerChannelsAsListed) {
  // "Zrotation Xrotation" is Rz · Rx: x applied first, then z.
  std::string text = std::string(kArm);
  text.replace(text.rfind("0 0 -90"), 7, "90 90 0");
  Read r{text};
  ASSERT_TRUE(r.clip) << r.errors();
  const motion::Quat expected = motion::axis_rotation(2, 90) * motion::axis_rotation(0, 90);
  const motion::Quat q = r.clip->rotation(1, 2);
  EXPECT_NEAR(q.w, expected.w, 1e-12);
  EXPECT_NEAR(q.x, expected.x, 1e-12);
  EXPECT_NEAR(q.y, expected.y, 1e-12);
  EXPECT_NEAR(q.z, expected.z, 1e-12);
}

// The one error a broken text gives, rendered (path:line:col: error: ...).
std::string error_of(std::string text, const BvhLimits& limits = {}) {
  Read r{std::move(text), limits};
  EXPECT_FALSE(r.clip);
  EXPECT_EQ(r.diagnostics.error_count(), 1);
  std::string rendered = r.errors();
  return rendered.substr(0, rendered.find('\n'));
}

TEST(BvhReader, ATruncatedFileIsAnErrorAtItsEnd) {
  std::string text(kArm);
  text.resize(text.rfind("-5 0"));  // in the middle of the second frame
  EXPECT_EQ(error_of(text),
            "arm.bvh:25:7: error: the file ends in frame 2 of 2 (2 of its 12 values)");
  text = std::string(kArm).substr(0, std::string(kArm).find("JOINT LeftForeArm"));
  EXPECT_EQ(error_of(text),
            "arm.bvh:10:5: error: the file ends where 'JOINT', 'End Site' or '}' should be");
  EXPECT_EQ(error_of(""),
            "arm.bvh:1:1: error: the file ends where 'HIERARCHY' to begin a BVH file should be");
}

TEST(BvhReader, AWrongMagicIsAnError) {
  EXPECT_EQ(error_of("glTF binary"),
            "arm.bvh:1:1: error: expected 'HIERARCHY' to begin a BVH file, found 'glTF'");
}

TEST(BvhReader, BadNumbersAndNaNAreErrorsAtTheValue) {
  std::string text(kArm);
  text.replace(text.rfind("-90"), 3, "nan");
  EXPECT_EQ(error_of(text), "arm.bvh:25:26: error: expected a number, found 'nan'");
  text = std::string(kArm);
  text.replace(text.find("OFFSET 20"), 9, "OFFSET 2x");
  EXPECT_EQ(error_of(text), "arm.bvh:8:12: error: expected a number, found '2x'");
  text = std::string(kArm);
  text.replace(text.find("OFFSET 20"), 9, "OFFSET 1e300");
  EXPECT_EQ(error_of(text),
            "arm.bvh:8:12: error: 1e300 is larger than the 10000000 a value may be");
  text = std::string(kArm);
  text.replace(text.find("0.5"), 3, "0");
  EXPECT_EQ(
      error_of(text),
      "arm.bvh:23:13: error: the frame time must be more than 0 and at most 10 seconds, not 0");
}

TEST(BvhReader, FramesWithTooFewOrTooManyValuesAreErrors) {
  std::string text(kArm);
  text.replace(text.rfind(" -90"), 4, "");
  text += "1 2 3\n";
  EXPECT_EQ(error_of(text),
            "arm.bvh:26:1: error: frame 2 has 11 values, not the 12 the channels need");
  text = std::string(kArm);
  text.replace(text.rfind("-90"), 3, "-90 7");
  EXPECT_EQ(error_of(text),
            "arm.bvh:25:30: error: frame 2 has more than the 12 values the channels need");
  text = std::string(kArm) + "0 0 0\n";
  EXPECT_EQ(error_of(text),
            "arm.bvh:26:1: error: more than the 2 frames the file says it has ('0')");
}

TEST(BvhReader, HugeCountsAreErrorsBeforeAnythingIsAllocated) {
  std::string text(kArm);
  text.replace(text.find("Frames: 2"), 9, "Frames: 5000000");
  EXPECT_EQ(error_of(text),
            "arm.bvh:22:9: error: 5000000 frames is more than the 1000000 a file may have");
  text = std::string(kArm);
  text.replace(text.find("Frames: 2"), 9, "Frames: 900000");
  EXPECT_EQ(
      error_of(text, {.max_values = 1000000}),
      "arm.bvh:22:9: error: 900000 frames of 3 joints and 12 channels is more than the 1000000 "
      "values a file may have");
  // A million joints: an error at the first beyond the limit, not a million allocations.
  std::string deep = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\n";
  for (int i = 1; i < 2000; ++i) deep += "JOINT J" + std::to_string(i) + " { OFFSET 0 1 0\n";
  EXPECT_EQ(error_of(deep), "arm.bvh:1028:1: error: more than the 1024 joints a file may have");
  std::string wide(70000, '0');
  EXPECT_EQ(error_of("HIERARCHY\n" + wide),
            "arm.bvh:2:1: error: this line is longer than the 65536 bytes a line may have");
}

TEST(BvhReader, StructuralMistakesAreErrorsAtTheToken) {
  std::string text(kArm);
  text.replace(text.find("Xrotation Yrotation\n  JOINT"), 9, "Wrotation");
  EXPECT_EQ(error_of(text),
            "arm.bvh:5:54: error: expected a channel (Xposition … Zrotation), found 'Wrotation'");
  text = std::string(kArm);
  text.replace(text.find("JOINT LeftForeArm"), 17, "JOINT LeftArm");
  EXPECT_EQ(error_of(text), "arm.bvh:10:11: error: a second joint named 'LeftArm'");
  text = std::string(kArm);
  text.replace(text.find("CHANNELS 3"), 10, "CHANNELS 9");
  EXPECT_EQ(error_of(text), "arm.bvh:9:14: error: a joint has from 0 to 6 channels, not 9");
}

TEST(BvhReader, ReadsAFileAndReportsAMissingOneAtTheReference) {
  SourceSet sources;
  Diagnostics diagnostics;
  EXPECT_FALSE(read_bvh_file("/nonexistent/walk.bvh", {}, sources, diagnostics));
  EXPECT_NE(diagnostics.render(sources).find("cannot read /nonexistent/walk.bvh"),
            std::string::npos)
      << diagnostics.render(sources);
}

}  // namespace
}  // namespace improv::io
