// One actor's body as a whole (body.h): a pure function of its events, seeded apart from every
// other, reporting when actions that end are done.

#include "anim/body.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::load;
using testing::select;

constexpr const char* kNoisyScene = R"(
define GROUP "Gestures" of actions { "Still" "Talk Gesture1" "bow" }
define ACTION "Still" { }
define ACTION "Talk Gesture1"
{
  R_UP_ARM    25:55 0 -35:65    { N0 0 N0 }
  R_LO_ARM    55:95 0  0        { N1 0 0 }
  R_HAND     -40:25 75:-25 120  { N1 N2 0 }
}
define ACTION "bow" { CHEST 0:45 0 0 { sin(pi * t / 2) 0 0 } lasts 2 seconds }
define ACTOR "Otto" { }
define ACTOR "Izzy" { }
)";

TEST(Body, IsAPureFunctionOfItsEvents) {
  auto scene = load(kNoisyScene);
  ASSERT_TRUE(scene->scene);
  Body first = scene->body("Otto", 42), second = scene->body("Otto", 42);
  const lang::Id talk = scene->action("Talk Gesture1"), bow = scene->action("bow");
  for (Body* body : {&first, &second}) {
    body->apply(select(talk, 0.5));
    body->apply(select(bow, 0.5));
    body->apply(select(talk, 3.1));
  }
  // Stepped at different rates, they agree wherever both are stepped.
  for (int frame = 0; frame <= 600; ++frame) {
    double t = frame / 60.0;
    first.step(t, {});
    if (frame % 3 == 0) {
      second.step(t, {});
      for (std::size_t d = 0; d < first.dof_count(); ++d) {
        ASSERT_EQ(first.dof(d), second.dof(d)) << first.dof_name(d) << " at t = " << t;
      }
      auto a = first.part_matrices(), b = second.part_matrices();
      ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0);
    }
  }
}

TEST(Body, TwoActorsDoingTheSameActionDoNotMoveInLockstep) {
  auto scene = load(kNoisyScene);
  ASSERT_TRUE(scene->scene);
  Body otto = scene->body("Otto", 1), izzy = scene->body("Izzy", 2);
  const lang::Id talk = scene->action("Talk Gesture1");
  otto.apply(select(talk, 0));
  izzy.apply(select(talk, 0));
  double apart = 0;
  int frames = 0;
  for (double t = 1; t < 11; t += 1 / 30.0, ++frames) {
    otto.step(t, {});
    izzy.step(t, {});
    apart += std::fabs(dof(otto, "R_UP_ARM.pitch") - dof(izzy, "R_UP_ARM.pitch"));
  }
  // N0 spans the 30° interval; decorrelated signals differ by several degrees on average.
  EXPECT_GT(apart / frames, 3.0);
}

TEST(Body, AnActionThatLastsReportsDoneAndItsGroupRests) {
  auto scene = load(kNoisyScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id bow = scene->action("bow"), still = scene->action("Still");
  body.apply(select(bow, 1));
  body.step(2.99, {});
  EXPECT_FALSE(body.done(bow));
  EXPECT_FLOAT_EQ(body.weight(bow), 1);
  body.step(3.0, {});
  EXPECT_TRUE(body.done(bow));
  body.step(3.6, {});
  EXPECT_FLOAT_EQ(body.weight(bow), 0);
  EXPECT_FLOAT_EQ(body.weight(still), 1);
  // Selected again, it starts anew.
  body.apply(select(bow, 4));
  body.step(4.5, {});
  EXPECT_FALSE(body.done(bow));
  EXPECT_FALSE(body.done(still));  // a looping action is never done
}

// No selection makes a DOF jump: re-selecting the action that leads its group goes on with the
// running instance (author trial: reselect-pose-jump, where PELVIS.roll jumped 10 → 0).
TEST(Body, SelectingTheLeaderAgainGoesOnWithoutAJump) {
  auto scene = load(R"(
define GROUP "Body" of actions { "Stand" "Dance" }
define ACTION "Stand" { }
define ACTION "Dance" { PELVIS 0 -10:10 0 { 0 .5 + .5 * sin(2 * pi * t) 0 } }
define ACTOR "Gregor" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id dance = scene->action("Dance");
  body.apply(select(dance, 0));
  const double dt = 1 / 60.0;
  double previous = 0, largest_step = 0;
  for (int i = 1; i <= 300; ++i) {
    const double t = i * dt;
    if (i == 135) body.apply(select(dance, t));  // at 2.25 s: the roll is at its peak, 10
    body.step(t, {});
    const double roll = dof(body, "PELVIS.roll");
    if (i > 1) largest_step = std::max(largest_step, std::fabs(roll - previous));
    previous = roll;
  }
  // sin at 1 Hz over ±10°: at most 2π·10/60 ≈ 1.05° a frame.
  EXPECT_LT(largest_step, 1.1);
  EXPECT_FLOAT_EQ(body.weight(dance), 1);
}

// Selected again while it runs, an action that lasts counts its time anew and is done only at
// the new instance's end ("is done" is about the latest selection).
TEST(Body, SelectingARunningActionThatLastsCountsItsTimeAnew) {
  auto scene = load(kNoisyScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id bow = scene->action("bow");
  body.apply(select(bow, 1));
  body.step(2.5, {});
  body.apply(select(bow, 2.5));
  body.step(3.5, {});
  EXPECT_FALSE(body.done(bow));  // the first selection would have ended at 3
  EXPECT_FLOAT_EQ(body.weight(bow), 1);
  body.step(4.5, {});
  EXPECT_TRUE(body.done(bow));
}

TEST(Body, AnUngroupedActionThatLastsFadesOutWhenDone) {
  auto scene = load(R"(
define ACTION "Cough" { CHEST 20 0 0 { 0 0 0 } lasts 1 second }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id cough = scene->action("Cough");
  body.apply(select(cough, 0));
  body.step(0.9, {});
  EXPECT_NEAR(dof(body, "CHEST.pitch"), 20, 1e-4);
  body.step(1.0, {});
  EXPECT_TRUE(body.done(cough));
  body.step(1.25, {});
  EXPECT_GT(body.weight(cough), 0);  // easing out over its transition, not snapping
  body.step(1.5, {});
  EXPECT_FLOAT_EQ(body.weight(cough), 0);
  EXPECT_FLOAT_EQ(dof(body, "CHEST.pitch"), 0);
}

TEST(Body, AnActionThatEndsCountsAsDoneWhenReplacedBeforeItsEnd) {
  auto scene = load(kNoisyScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id bow = scene->action("bow");
  body.apply(select(bow, 0));
  body.step(0.5, {});
  EXPECT_FALSE(body.done(bow));
  // A script waiting for "bow" is done must not wait forever once something else took over.
  body.apply(select(scene->action("Talk Gesture1"), 1));
  body.step(1, {});
  EXPECT_TRUE(body.done(bow));
}

TEST(Body, ReadsPropertiesThroughItsReader) {
  auto scene = load(R"(
define ACTION "Lively" { HEAD 0:40 0 0 { my "energy" 0 0 } }
define ACTOR "Otto" { "energy" is .8 }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("Lively"), 0));
  double energy = 0.25;
  PropertyReader reader{&energy, [](void* context, const lang::PropertyRef&) {
                          return *static_cast<double*>(context);
                        }};
  body.step(1, reader);
  EXPECT_NEAR(dof(body, "HEAD.pitch"), 10, 1e-4);
}

}  // namespace
}  // namespace improv::anim
