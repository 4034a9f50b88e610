// Positional DOFs composited over rotational ones (compositor.h, kinematics_pass.cpp): the paper's
// "correctly compositing inverse kinematic DOFs over direct rotational DOFs".

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::load;
using testing::select;

constexpr const char* kScene = R"(
define GROUP "Arms" of actions { "Hang" "Raise" "Reach" }
define GROUP "Momentary" of actions { "No scratching" "Scratch" }
define ACTION "No scratching" { }
define ACTION "Scratch" { R_UP_ARM 150 0 0 { 0 0 0 } R_LO_ARM 110 0 0 { 0 0 0 } }
define ACTION "Hang" { }
define ACTION "Raise" { R_UP_ARM 70 -30 0 { 0 0 0 } R_LO_ARM 40 0 0 { 0 0 0 } }
define ACTION "Reach" { R_HAND.x -.14 { 0 } R_HAND.y .38 { 0 } R_HAND.z .35 { 0 } }
define ACTION "Reach sideways" { R_HAND.x -.39 { 0 } }
define ACTOR "Otto" { }
)";

struct Point {
  double x, y, z;
};
Point part_position(const Body& body, std::size_t part) {
  auto m = body.part_matrices();
  return {m[16 * part + 12], m[16 * part + 13], m[16 * part + 14]};
}
double distance(Point a, Point b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

// Humanoid part indices (prelude order).
constexpr std::size_t kRightUpperArm = 4, kRightLowerArm = 5, kRightHand = 6;

TEST(PositionalDofs, AtFullWeightTheHandMeetsItsTarget) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("Reach"), 0));
  body.step(1, {});
  // Metres in the actor's frame from the hand's rest position (-.21, .82, 0), within a
  // millimetre: in the world (the actor at the origin, facing +z) the hand is at -.35 1.2 .35.
  EXPECT_NEAR(dof(body, "R_HAND.x"), -0.14, 1e-3);
  EXPECT_NEAR(dof(body, "R_HAND.y"), 0.38, 1e-3);
  EXPECT_NEAR(dof(body, "R_HAND.z"), 0.35, 1e-3);
  Point hand = part_position(body, kRightHand);
  EXPECT_NEAR(hand.x, -0.35, 1e-3);
  EXPECT_NEAR(hand.y, 1.2, 1e-3);
  EXPECT_NEAR(hand.z, 0.35, 1e-3);
  EXPECT_NEAR(distance(part_position(body, kRightUpperArm), part_position(body, kRightLowerArm)),
              0.30, 1e-5);
  EXPECT_NEAR(distance(part_position(body, kRightLowerArm), part_position(body, kRightHand)), 0.27,
              1e-5);
}

// Like an angle, a position DOF is 0 in the rest pose: `PELVIS.y 0:.25` hops up to a quarter
// metre above the standing pelvis, not down to the floor (author trial: position-dof-absolute).
TEST(PositionalDofs, APositionIsMeasuredFromTheRestPose) {
  auto scene = load(R"(
define GROUP "Body" of actions { "Stand" "Hop" }
define ACTION "Stand" { }
define ACTION "Hop" { PELVIS.y 0:.25 { abs(sin(2 * pi * t)) } }
define ACTOR "Sam" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.step(0, {});
  EXPECT_NEAR(dof(body, "PELVIS.y"), 0, 1e-6);
  EXPECT_NEAR(dof(body, "R_HAND.x"), 0, 1e-6);  // undriven parts rest at 0 too
  EXPECT_NEAR(part_position(body, 0).y, 0.95, 1e-6);
  body.apply(select(scene->action("Hop"), 0));
  double lowest = 10, highest = -10;
  for (double t = 1; t < 3; t += 1 / 120.0) {
    body.step(t, {});
    lowest = std::min(lowest, part_position(body, 0).y);
    highest = std::max(highest, part_position(body, 0).y);
  }
  EXPECT_NEAR(lowest, 0.95, 1e-3);
  EXPECT_NEAR(highest, 1.2, 1e-3);
}

TEST(PositionalDofs, AxesNoActionSetsGiveWaySoTheSetOneIsReached) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.step(0, {});
  float y = dof(body, "R_HAND.y"), z = dof(body, "R_HAND.z");
  body.apply(select(scene->action("Reach sideways"), 0));
  body.step(1, {});
  EXPECT_NEAR(dof(body, "R_HAND.x"), -0.39, 1e-3);
  // y and z, which nothing sets, give way (the arm swings out and up on its own length) rather
  // than the hand missing its x.
  EXPECT_GT(dof(body, "R_HAND.y"), y);
  EXPECT_NEAR(dof(body, "R_HAND.z"), z, 1e-3);
  EXPECT_NEAR(distance(part_position(body, kRightLowerArm), part_position(body, kRightHand)), 0.27,
              1e-5);
}

TEST(PositionalDofs, TheHandMovesContinuouslyAcrossARotationalToPositionalTransition) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("Raise"), 0));
  body.step(1, {});
  Point previous = part_position(body, kRightHand);
  body.apply(select(scene->action("Reach"), 1));
  double largest = 0;
  for (int frame = 1; frame <= 120; ++frame) {  // two seconds at 120 Hz over a .5 s transition
    double t = 1 + frame / 120.0;
    body.step(t, {});
    Point here = part_position(body, kRightHand);
    largest = std::max(largest, distance(here, previous));
    previous = here;
    EXPECT_NEAR(distance(part_position(body, kRightUpperArm), part_position(body, kRightLowerArm)),
                0.30, 1e-5);
    EXPECT_NEAR(distance(part_position(body, kRightLowerArm), part_position(body, kRightHand)),
                0.27, 1e-5);
  }
  // The whole move is under 0.6 m; smoothstep's peak speed is 1.5× the mean over .5 s, so no
  // 1/120 s step should exceed ~1.5 cm. A jump would be tens of centimetres.
  EXPECT_LT(largest, 0.02);
  EXPECT_NEAR(dof(body, "R_HAND.x"), -0.14, 1e-3);
  // And back again: positional → rotational.
  body.apply(select(scene->action("Raise"), 3));
  largest = 0;
  for (int frame = 1; frame <= 120; ++frame) {
    body.step(3 + frame / 120.0, {});
    Point here = part_position(body, kRightHand);
    largest = std::max(largest, distance(here, previous));
    previous = here;
  }
  EXPECT_LT(largest, 0.02);
  EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), 70, 1e-3);
}

TEST(PositionalDofs, ARotationalActionInAFrontGroupObscuresAReachBehindIt) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body scratching = scene->body();
  scratching.apply(select(scene->action("Scratch"), 0));
  scratching.step(1, {});
  const Point scratch_hand = part_position(scratching, kRightHand);
  Body body = scene->body();
  body.apply(select(scene->action("Reach"), 0));
  body.step(1, {});
  Point previous = part_position(body, kRightHand);
  body.apply(select(scene->action("Scratch"), 1));
  // The arm sweeps up to a metre in half a second; stepped at 960 Hz a smooth sweep moves a few
  // millimetres a step, while a jump would show as a step of its own size at any rate.
  double largest = 0;
  for (int frame = 1; frame <= 960; ++frame) {
    body.step(1 + frame / 960.0, {});
    Point here = part_position(body, kRightHand);
    largest = std::max(largest, distance(here, previous));
    previous = here;
  }
  EXPECT_LT(largest, 0.01);
  // At full weight the scratch alone places the arm, as if the reach were not behind it.
  EXPECT_LT(distance(part_position(body, kRightHand), scratch_hand), 1e-4);
  EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), 150, 1e-3);
}

}  // namespace
}  // namespace improv::anim
