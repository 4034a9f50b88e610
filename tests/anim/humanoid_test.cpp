// The built-in humanoid moves the way the paper's numbers expect: positive pitches swing the
// arms forward and bend the elbows (Talk Gesture1's R_LO_ARM 55:95), tip the head forward, and
// swing the legs back so the knees bend the right way.

#include <gtest/gtest.h>

#include <cmath>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::load;
using testing::select;

// Humanoid part indices (prelude order).
constexpr std::size_t kRightUpperArm = 4, kRightLowerArm = 5, kRightHand = 6, kRightShin = 11,
                      kRightFoot = 12;

// Where the part's joint is (the actor stands at the origin facing +z: world = actor's frame).
lang::Vec3 at(const Body& body, std::size_t part) {
  std::span<const float> m = body.part_matrices();
  return {m[16 * part + 12], m[16 * part + 13], m[16 * part + 14]};
}

constexpr const char* kScene = R"(
define GROUP "Pose" of actions { "Rest" "Arm forward" "Elbow bent" "Nod" "Knee bent" }
define ACTION "Rest" { }
define ACTION "Arm forward" { R_UP_ARM 90 0 0 { 0 0 0 } }
define ACTION "Elbow bent" { R_LO_ARM 90 0 0 { 0 0 0 } }
define ACTION "Nod" { HEAD 30 0 0 { 0 0 0 } }
define ACTION "Knee bent" { R_LO_LEG 90 0 0 { 0 0 0 } }
define ACTOR "Otto" { }
)";

Body posed(const testing::LoadedScene& scene, const char* action) {
  Body body = scene.body();
  body.apply(select(scene.action(action), 0));
  body.step(5, {});  // long past the transition
  return body;
}

TEST(Humanoid, APositiveArmPitchSwingsTheArmForward) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = posed(*scene, "Arm forward");
  lang::Vec3 shoulder = at(body, kRightUpperArm), elbow = at(body, kRightLowerArm);
  EXPECT_GT(elbow.z - shoulder.z, 0.25);  // the upper arm (0.3 m) points ahead, +z
  EXPECT_NEAR(elbow.y, shoulder.y, 0.02);
}

TEST(Humanoid, APositiveElbowPitchBendsTheForearmForward) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = posed(*scene, "Elbow bent");
  lang::Vec3 elbow = at(body, kRightLowerArm), wrist = at(body, kRightHand);
  EXPECT_GT(wrist.z - elbow.z, 0.2);
}

TEST(Humanoid, APositiveHeadPitchNodsForward) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = posed(*scene, "Nod");
  // The head's own up axis (column 1 of its world matrix; HEAD is part 3 of the humanoid) tips
  // toward +z by sin 30°.
  std::span<const float> m = body.part_matrices().subspan(16 * 3, 16);
  EXPECT_NEAR(m[6], 0.5, 0.01);
  EXPECT_NEAR(m[5], std::sqrt(3.0) / 2, 0.01);
}

TEST(Humanoid, APositiveKneePitchBendsTheShinBack) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = posed(*scene, "Knee bent");
  lang::Vec3 knee = at(body, kRightShin), ankle = at(body, kRightFoot);
  EXPECT_LT(ankle.z - knee.z, -0.3);
}

}  // namespace
}  // namespace improv::anim
