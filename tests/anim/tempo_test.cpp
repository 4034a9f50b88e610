// The tempo clock (tempo.h; paper, "Applying Actions To The Model": "speed of a master clock is
// continuously varied from the first tempo to the second tempo, so that the phases of the two
// actions are always aligned").

#include "anim/tempo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::load;
using testing::select;

constexpr double kTwoPi = 2 * std::numbers::pi;

// Each action writes sin and cos of its rhythm (one cycle per beat t) on two DOFs of its own,
// so its phase can be read back from the composite.
constexpr const char* kScene = R"(
define GROUP "Stances" of actions transition 1 second { "Stand" "Walk" "Run" }
define ACTION "Stand" { }
define ACTION "Walk" { tempo 1
  R_UP_LEG.pitch 0:1 { sin(2 * pi * t) }  R_UP_LEG.roll 0:1 { cos(2 * pi * t) } }
define ACTION "Run" { tempo 2
  L_UP_LEG.pitch 0:1 { sin(2 * pi * t) }  L_UP_LEG.roll 0:1 { cos(2 * pi * t) } }
define ACTOR "Otto" { }
)";

double phase_of(double sine, double cosine) {
  double p = std::atan2(sine, cosine) / kTwoPi;
  return p - std::floor(p);
}

double cycle_distance(double a, double b) {
  double d = std::fabs(a - b);
  return std::min(d, 1 - d);
}

TEST(Tempo, MorphingTheMasterClockKeepsPhasesAligned) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id walk = scene->action("Walk"), run = scene->action("Run");
  body.apply(select(walk, 1.0));
  body.step(1.7, {});
  double walk_phase = phase_of(dof(body, "R_UP_LEG.pitch"), dof(body, "R_UP_LEG.roll"));
  EXPECT_NEAR(cycle_distance(walk_phase, 0.7), 0, 1e-3);  // walking at one cycle a second
  body.apply(select(run, 2.3));  // a transition of one second, tempo 1 → 2
  double previous_phase = -1, previous_t = 0;
  int checked = 0;
  double first_speed = 0, last_speed = 0;
  for (double t = 2.3 + 1 / 120.0; t < 3.25; t += 1 / 120.0) {
    body.step(t, {});
    float ww = body.weight(walk), wr = body.weight(run);
    ASSERT_GT(ww, 0);
    ASSERT_GT(wr, 0);
    double pw = phase_of(dof(body, "R_UP_LEG.pitch") / ww, dof(body, "R_UP_LEG.roll") / ww);
    double pr = phase_of(dof(body, "L_UP_LEG.pitch") / wr, dof(body, "L_UP_LEG.roll") / wr);
    EXPECT_NEAR(cycle_distance(pw, pr), 0, 1e-3) << "t = " << t;
    if (previous_phase >= 0) {
      double advance = pw - previous_phase;
      if (advance < 0) advance += 1;
      double speed = advance / (t - previous_t);
      if (first_speed == 0) first_speed = speed;
      last_speed = speed;
    }
    previous_phase = pw;
    previous_t = t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // The clock's speed slid from the walk's tempo to the run's.
  EXPECT_NEAR(first_speed, 1.0, 0.02);
  EXPECT_NEAR(last_speed, 2.0, 0.02);
}

// LANGUAGE.md §4.4: `tempo N` is the rhythm's speed in cycles a second. With one cycle per beat
// (`sin(2 * pi * t)`), tempo 3 nods three times a second (author trial: tempo-does-not-set-speed).
TEST(Tempo, TheTempoIsTheRhythmInCyclesPerSecond) {
  auto scene = load(R"(
define GROUP "Beat" of actions { "Still" "Nod" }
define ACTION "Still" { }
define ACTION "Nod" { tempo 3  HEAD.pitch 0:1 { sin(2 * pi * t) } }
define ACTOR "Ringo" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  body.apply(select(scene->action("Nod"), 0));
  // From 2 s on (the transition long over), count the upward zero crossings over 4 seconds.
  int crossings = 0;
  double previous = 0;
  for (double t = 2; t <= 6 + 1e-9; t += 1 / 240.0) {
    body.step(t, {});
    double v = dof(body, "HEAD.pitch");
    if (t > 2 && previous < 0 && v >= 0) ++crossings;
    previous = v;
  }
  EXPECT_EQ(crossings, 12);
}

// test-gaps.md 1: a second transition that starts before the first has ended starts from the
// clock's speed at that moment, so the speed and the phase's slope are continuous there.
TEST(TempoClock, RetargetingMidMorphStartsFromTheCurrentSpeed) {
  TempoClock clock;
  clock.restart(0, 1);
  clock.retarget(1, 3, 1);  // 1 → 3 over [1, 2]
  const double at = 1.5;
  const double speed_before = clock.speed(at);
  const double phase_before = clock.phase(at);
  EXPECT_GT(speed_before, 1.5);
  EXPECT_LT(speed_before, 2.5);
  clock.retarget(at, 1, 1);  // back to 1 before the first change has ended
  EXPECT_NEAR(clock.speed(at), speed_before, 1e-12);
  EXPECT_NEAR(clock.phase(at), phase_before, 1e-12);
  const double h = 1e-6;
  EXPECT_NEAR((clock.phase(at + h) - clock.phase(at)) / h, speed_before, 1e-4);
  EXPECT_NEAR(clock.speed(2.5), 1, 1e-12);
}

// The same at the body: Walk → Run, then Walk again before that transition has ended. The
// walk's phase, read back from its DOFs, never jumps, and its speed passes continuously.
TEST(Tempo, ABodyTurningBackMidMorphKeepsItsRhythmContinuous) {
  auto scene = load(kScene);
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id walk = scene->action("Walk"), run = scene->action("Run");
  body.apply(select(walk, 0));
  body.step(2, {});
  body.apply(select(run, 2));
  double previous_phase = -1, previous_speed = -1, largest_change = 0;
  bool turned = false;
  const double dt = 1 / 240.0;
  for (double t = 2 + dt; t < 4; t += dt) {
    if (!turned && t >= 2.5) {
      body.apply(select(walk, t));
      turned = true;
    }
    body.step(t, {});
    float ww = body.weight(walk);
    ASSERT_GT(ww, 0);
    double p = phase_of(dof(body, "R_UP_LEG.pitch") / ww, dof(body, "R_UP_LEG.roll") / ww);
    if (previous_phase >= 0) {
      double advance = p - previous_phase;
      if (advance < 0) advance += 1;
      double speed = advance / dt;
      EXPECT_LT(speed, 2.05) << "t = " << t;  // never faster than the run's tempo
      if (previous_speed >= 0)
        largest_change = std::max(largest_change, std::fabs(speed - previous_speed));
      previous_speed = speed;
    }
    previous_phase = p;
  }
  // A jump of the clock's speed (restarting the morph from a tempo it was not at) would show as
  // a step of the measured speed; a continuous morph changes it by little from frame to frame.
  EXPECT_LT(largest_change, 0.05);
  EXPECT_NEAR(previous_speed, 1, 0.02);  // walking again
}

TEST(TempoClock, PhaseIsTheIntegralOfItsSpeed) {
  TempoClock clock;
  clock.restart(1, 1);
  clock.retarget(2, 3, 0.5);
  EXPECT_DOUBLE_EQ(clock.phase(2), 1);
  EXPECT_DOUBLE_EQ(clock.phase(2.5), 1 + 0.5 * (1 + 3) / 2);  // smoothstep: the mean speed
  EXPECT_DOUBLE_EQ(clock.phase(3.5), 2 + 3);
  double h = 1e-6;
  EXPECT_NEAR((clock.phase(2.2 + h) - clock.phase(2.2)) / h, clock.speed(2.2), 1e-4);
}

}  // namespace
}  // namespace improv::anim
