// Action compositing (paper, "Action Compositing" and "Applying Actions To The Model"): groups
// compete within, obscure back to front, DOF by DOF.

#include "anim/compositor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::load;
using testing::select;

constexpr double kPi = std::numbers::pi;
constexpr float kDegreesTolerance = 1e-3f;

// The paper's grouping, with rhythms written as sines so every value can be checked exactly.
constexpr const char* kPaperScene = R"(
define GROUP "Stances" of actions { "Stand" "Walk" }
define GROUP "Gestures" of actions { "No_waving" "Wave_left" "Wave_right" }
define GROUP "Momentary" of actions { "No_scratching" "Scratch_head_left" }
define ACTION "Stand" { CHEST -2:2 0 0 { .5 + .5 * sin(t) 0 0 } }
define ACTION "Walk"
{
  R_UP_LEG  -25:25 0 0  { .5 + .5 * sin(2 * pi * t) 0 0 }
  L_UP_LEG  -25:25 0 0  { .5 - .5 * sin(2 * pi * t) 0 0 }
  R_UP_ARM  -15:15 0 0  { .5 - .5 * sin(2 * pi * t) 0 0 }
  L_UP_ARM  -15:15 0 0  { .5 + .5 * sin(2 * pi * t) 0 0 }
}
define ACTION "No_waving" { }
define ACTION "Wave_left" { L_UP_ARM -20:20 150:170 0 { .5 + .5 * sin(4 * pi * t) .5 0 } }
define ACTION "Wave_right" { R_UP_ARM -20:20 -150:-170 0 { .5 + .5 * sin(4 * pi * t) .5 0 } }
define ACTION "No_scratching" { }
define ACTION "Scratch_head_left"
{
  L_UP_ARM  -150:-140 0:10 0  { .5 + .5 * sin(6 * pi * t) .5 0 }
  L_LO_ARM  110 0 0           { 0 0 0 }
}
define ACTOR "Otto" { }
)";

double walk_leg(double t) { return -25 + 50 * (.5 + .5 * std::sin(2 * kPi * t)); }
double walk_left_arm(double t) { return -15 + 30 * (.5 + .5 * std::sin(2 * kPi * t)); }
double walk_right_arm(double t) { return -15 + 30 * (.5 - .5 * std::sin(2 * kPi * t)); }
double wave_pitch(double t) { return -20 + 40 * (.5 + .5 * std::sin(4 * kPi * t)); }
double scratch_pitch(double t) { return -150 + 10 * (.5 + .5 * std::sin(6 * kPi * t)); }

TEST(Compositing, ThePapersExampleWalksWavesScratchesAndSwitchesHands) {
  auto scene = load(kPaperScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id stand = scene->action("Stand"), walk = scene->action("Walk"),
                 wave_left = scene->action("Wave_left"), wave_right = scene->action("Wave_right"),
                 scratch = scene->action("Scratch_head_left"),
                 no_scratching = scene->action("No_scratching");
  // Selected in the paper's order, two seconds apart (transitions take half a second).
  const double t_walk = 1, t_wave = 3, t_scratch = 5, t_resume = 7, t_switch = 9;
  body.apply(select(stand, 0));
  int checked_blend = 0;
  for (int frame = 0; frame <= 12 * 60; ++frame) {
    double t = frame / 60.0;
    if (frame == 60 * 1) body.apply(select(walk, t_walk));
    if (frame == 60 * 3) body.apply(select(wave_left, t_wave));
    if (frame == 60 * 5) body.apply(select(scratch, t_scratch));
    if (frame == 60 * 7) body.apply(select(no_scratching, t_resume));
    if (frame == 60 * 9) body.apply(select(wave_right, t_switch));
    body.step(t, {});
    SCOPED_TRACE(::testing::Message() << "t = " << t);
    // One hand waves at a time: the two waves compete in one group.
    EXPECT_LE(body.weight(wave_left) + body.weight(wave_right), 1.0f + 1e-6f);
    // Walking throughout, once it has faded in: the legs keep Walk's own values.
    if (t >= t_walk + 0.5) {
      EXPECT_NEAR(dof(body, "R_UP_LEG.pitch"), walk_leg(t - t_walk), kDegreesTolerance);
      EXPECT_NEAR(dof(body, "L_UP_LEG.pitch"), -walk_leg(t - t_walk), kDegreesTolerance);
    }
    if (t >= t_wave + 0.5 && t < t_scratch) {  // waving left while walking
      EXPECT_NEAR(dof(body, "L_UP_ARM.pitch"), wave_pitch(t - t_wave), kDegreesTolerance);
      EXPECT_NEAR(dof(body, "L_UP_ARM.roll"), 160, kDegreesTolerance);
      EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), walk_right_arm(t - t_walk), kDegreesTolerance);
    }
    if (t > t_scratch && t < t_scratch + 0.5) {  // the scratch fades in over the wave
      float w = body.weight(scratch);
      double expected = (1 - w) * wave_pitch(t - t_wave) + w * scratch_pitch(t - t_scratch);
      EXPECT_NEAR(dof(body, "L_UP_ARM.pitch"), expected, kDegreesTolerance);
      ++checked_blend;
    }
    if (t >= t_scratch + 0.5 && t < t_resume) {  // scratching with the waving arm
      EXPECT_NEAR(dof(body, "L_UP_ARM.pitch"), scratch_pitch(t - t_scratch), kDegreesTolerance);
      EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 110, kDegreesTolerance);
      EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), walk_right_arm(t - t_walk), kDegreesTolerance);
      EXPECT_FLOAT_EQ(body.weight(wave_left), 1);  // still waving, behind the scratch
    }
    if (t >= t_resume + 0.5 && t < t_switch) {  // back to waving
      EXPECT_NEAR(dof(body, "L_UP_ARM.pitch"), wave_pitch(t - t_wave), kDegreesTolerance);
      EXPECT_NEAR(dof(body, "L_LO_ARM.pitch"), 0, kDegreesTolerance);
    }
    if (t >= t_switch + 0.5) {  // waving right; the left arm swings with the walk again
      EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), wave_pitch(t - t_switch), kDegreesTolerance);
      EXPECT_NEAR(dof(body, "R_UP_ARM.roll"), -160, kDegreesTolerance);
      EXPECT_NEAR(dof(body, "L_UP_ARM.pitch"), walk_left_arm(t - t_walk), kDegreesTolerance);
      EXPECT_NEAR(dof(body, "L_UP_ARM.roll"), 0, kDegreesTolerance);
      EXPECT_FLOAT_EQ(body.weight(wave_left), 0);
    }
  }
  EXPECT_GT(checked_blend, 20);
}

TEST(Compositing, AnIntervalMapsItsInterpolantLinearly) {
  auto scene = load(R"(
define ACTION "Half" { R_UP_ARM 25:55 0 -35:65 { .5 0 .5 } }
define ACTION "Talk Gesture1" { R_UP_ARM 25:55 0 -35:65 { N0 0 N0 } }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("Half"), 0));
  body.step(1, {});
  // "if N0 possesses the value 0.5 ... 0.5 of the way between 25 degrees and 55 degrees, or 40".
  EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), 40.0f, 1e-4f);
  EXPECT_NEAR(dof(body, "R_UP_ARM.yaw"), 15.0f, 1e-4f);
  // With N0 itself: pitch and yaw read the same N0 of the instance, each through its interval.
  Body gesture = scene->body();
  gesture.apply(select(scene->action("Talk Gesture1"), 0));
  for (double t = 1; t < 5; t += 0.1) {
    gesture.step(t, {});
    float pitch = dof(gesture, "R_UP_ARM.pitch"), yaw = dof(gesture, "R_UP_ARM.yaw");
    EXPECT_GE(pitch, 25.0f - 1e-4f);
    EXPECT_LE(pitch, 55.0f + 1e-4f);
    EXPECT_NEAR((pitch - 25) / 30, (yaw + 35) / 100, 1e-5f);
  }
}

TEST(Compositing, ADofNoFrontActionTouchesPassesThrough) {
  auto scene = load(R"(
define GROUP "Back" of actions { "Still" "Sway" }
define GROUP "Front" of actions { "Nothing" "Point" }
define ACTION "Still" { }
define ACTION "Sway" { HEAD 0:20 0 0 { .5 + .5 * sin(t) 0 0 } R_UP_ARM.pitch -10:10 { .5 + .5 * cos(t) } }
define ACTION "Nothing" { }
define ACTION "Point" { R_UP_ARM.pitch 80 { 0 } }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("Sway"), 0));
  body.apply(select(scene->action("Point"), 0));
  for (double t = 0.6; t < 3; t += 0.05) {
    body.step(t, {});
    EXPECT_NEAR(dof(body, "HEAD.pitch"), 10 + 10 * std::sin(t), kDegreesTolerance);
    EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), 80, kDegreesTolerance);
    EXPECT_TRUE(body.dof_driven(testing::dof_index(body, "HEAD.pitch")));
    EXPECT_FALSE(body.dof_driven(testing::dof_index(body, "L_UP_ARM.pitch")));
  }
}

TEST(CompositeLayer, ObscuresByTheGroupsTotalWeight) {
  std::uint32_t dofs[] = {0, 1};
  float value[2] = {10, 10}, coverage[2] = {1, 1};
  float sum[2] = {0.25f * 40, 0}, weight[2] = {0.25f, 0};
  composite_layer(dofs, sum, weight, value, coverage);
  EXPECT_FLOAT_EQ(value[0], 10 * 0.75f + 10);  // three quarters of what is behind, + 0.25·40
  EXPECT_FLOAT_EQ(value[1], 10);               // untouched: passes through
  EXPECT_FLOAT_EQ(coverage[0], 1);
}

}  // namespace
}  // namespace improv::anim
