// Action buffering (paper, "Action Buffering": "a finite state machine that forces the actor to
// pass through this buffering action when entering or leaving the troublesome action").

#include <gtest/gtest.h>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::load;
using testing::select;

constexpr const char* kScene = R"(
define GROUP "Hands" of actions { "Idle" "Hands_at_sides" "Hands_behind_back" "Clap" }
define ACTION "Idle" { }
define ACTION "Hands_at_sides" { R_UP_ARM 0 -8 0 { 0 0 0 } L_UP_ARM 0 8 0 { 0 0 0 } }
define ACTION "Hands_behind_back" { R_UP_ARM 30 -20 0 { 0 0 0 } L_UP_ARM 30 20 0 { 0 0 0 } }
define ACTION "Clap" { R_UP_ARM -60 0 -20 { 0 0 0 } L_UP_ARM -60 0 20 { 0 0 0 } }
define BUFFER "Hands_at_sides" for "Hands_behind_back"
define ACTOR "Otto" { }
)";

TEST(Buffering, TransitionsIntoAndOutOfABufferedActionPassThroughItsBuffer) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id sides = scene->action("Hands_at_sides"),
                 behind = scene->action("Hands_behind_back"), clap = scene->action("Clap");
  // Into: Idle → sides (1 … 1.5) → behind (1.5 … 2).
  body.apply(select(behind, 1));
  body.step(1.25, {});
  EXPECT_GT(body.weight(sides), 0);
  EXPECT_FLOAT_EQ(body.weight(behind), 0);
  body.step(1.5, {});
  EXPECT_FLOAT_EQ(body.weight(sides), 1);
  EXPECT_NEAR(dof(body, "R_UP_ARM.roll"), -8, 1e-4);  // hands fully at the sides
  body.step(1.75, {});
  EXPECT_GT(body.weight(behind), 0);
  body.step(2.0, {});
  EXPECT_FLOAT_EQ(body.weight(behind), 1);
  EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), 30, 1e-4);
  // Out: behind → sides (3 … 3.5) → clap (3.5 … 4).
  body.apply(select(clap, 3));
  body.step(3.4, {});
  EXPECT_FLOAT_EQ(body.weight(clap), 0);
  body.step(3.5, {});
  EXPECT_FLOAT_EQ(body.weight(sides), 1);
  EXPECT_FLOAT_EQ(body.weight(behind), 0);
  body.step(4.0, {});
  EXPECT_FLOAT_EQ(body.weight(clap), 1);
  EXPECT_NEAR(dof(body, "R_UP_ARM.pitch"), -60, 1e-4);
}

TEST(Buffering, OtherTransitionsAreDirect) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id sides = scene->action("Hands_at_sides"), clap = scene->action("Clap");
  body.apply(select(clap, 1));
  for (double t = 1; t <= 1.5; t += 0.05) {
    body.step(t, {});
    EXPECT_FLOAT_EQ(body.weight(sides), 0);
  }
  body.step(1.5, {});
  EXPECT_FLOAT_EQ(body.weight(clap), 1);
}

TEST(Buffering, ActionsThatBufferEachOtherStillArrive) {
  auto scene = load(R"(
define GROUP "G" of actions transition 0 seconds { "Rest" "A" "B" "C" }
define ACTION "Rest" { }
define ACTION "A" { HEAD 10 0 0 { 0 0 0 } }
define ACTION "B" { HEAD 20 0 0 { 0 0 0 } }
define ACTION "C" { HEAD 30 0 0 { 0 0 0 } }
define BUFFER "A" for "B"
define BUFFER "B" for "A"
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("A"), 1));
  body.apply(select(scene->action("C"), 2));
  body.step(3, {});
  EXPECT_FLOAT_EQ(body.weight(scene->action("C")), 1);
  EXPECT_NEAR(dof(body, "HEAD.pitch"), 30, 1e-4);
}

}  // namespace
}  // namespace improv::anim
