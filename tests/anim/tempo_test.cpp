// The tempo clock (tempo.h; paper, "Applying Actions To The Model": "speed of a master clock is
// continuously varied from the first tempo to the second tempo, so that the phases of the two
// actions are always aligned").

#include "anim/tempo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::dof;
using testing::load;
using testing::select;

constexpr double kTwoPi = 2 * std::numbers::pi;

// Each action writes sin and cos of its own rhythm (tempo · t cycles) on two DOFs of its own,
// so its phase can be read back from the composite.
constexpr const char* kScene = R"(
define GROUP "Stances" of actions transition 1 second { "Stand" "Walk" "Run" }
define ACTION "Stand" { }
define ACTION "Walk" { tempo 1
  R_UP_LEG.pitch 0:1 { sin(2 * pi * t) }  R_UP_LEG.roll 0:1 { cos(2 * pi * t) } }
define ACTION "Run" { tempo 2
  L_UP_LEG.pitch 0:1 { sin(4 * pi * t) }  L_UP_LEG.roll 0:1 { cos(4 * pi * t) } }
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
