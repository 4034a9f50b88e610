// Interpolants compiled from the language and run: "if N0 possesses the value 0.5 at some time
// step then the resulting Pitch rotation ... will be 0.5 of the way between 25 degrees and 55
// degrees, or 40 degrees."

#include "signal/interpolant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lang/loader.h"

namespace improv::signal {
namespace {

struct Compiled {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<lang::Scene> scene;
};

// The channels of an action with one single-DOF line per interpolant.
std::unique_ptr<Compiled> compile(const std::string& interpolant) {
  auto c = std::make_unique<Compiled>();
  c->scene = lang::load_scene_text(
      {{"t.improv", "define ACTION \"a\" { R_HAND.x 0:1 { " + interpolant + " } }"}}, c->sources,
      c->diagnostics);
  return c;
}

double run(const std::string& interpolant, double t = 0, double n0 = 0.5, double property = 0) {
  auto c = compile(interpolant);
  EXPECT_TRUE(c->scene) << c->diagnostics.render(c->sources);
  if (!c->scene) return NAN;
  float noise[10] = {static_cast<float>(n0), 0.25f, 0.75f, 0, 0, 0, 0, 0, 0, 0.9f};
  double properties[4] = {property, property, property, property};
  return evaluate_interpolant(c->scene->actions.at(0).channels.at(0).interpolant,
                              {t, noise, properties});
}

TEST(Interpolant, ReadsTheNoiseSignalsOfItsInstance) {
  EXPECT_DOUBLE_EQ(run("N0", 0, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(run("N1"), 0.25);
  EXPECT_DOUBLE_EQ(run("N2"), 0.75);
  EXPECT_NEAR(run("N9"), 0.9, 1e-7);
}

TEST(Interpolant, TheIntervalMapsItLinearly) {
  auto c = compile("N0");
  ASSERT_TRUE(c->scene);
  c = std::make_unique<Compiled>();
  c->scene = lang::load_scene_text(
      {{"t", "define ACTION \"Talk Gesture1\" { R_UP_ARM 25:55 0 -35:65 { N0 0 N0 } }"}},
      c->sources, c->diagnostics);
  ASSERT_TRUE(c->scene);
  const lang::Channel& pitch = c->scene->actions[0].channels[0];
  float noise[10] = {0.5f};
  double v = evaluate_interpolant(pitch.interpolant, {0, noise, nullptr});
  EXPECT_DOUBLE_EQ(pitch.low + (pitch.high - pitch.low) * v, 40.0);
}

TEST(Interpolant, ComputesArithmeticAndFunctions) {
  EXPECT_DOUBLE_EQ(run("1 + 2 * 3"), 7);
  EXPECT_DOUBLE_EQ(run("(1 + 2) * 3"), 9);
  EXPECT_DOUBLE_EQ(run("8 / 2 / 2"), 2);
  EXPECT_DOUBLE_EQ(run("8 - 2 - 2"), 4);
  EXPECT_DOUBLE_EQ(run("-N0", 0, 0.5), -0.5);
  EXPECT_NEAR(run("sin(pi / 2)"), 1, 1e-12);
  EXPECT_NEAR(run("cos(pi)"), -1, 1e-12);
  EXPECT_DOUBLE_EQ(run("abs(-3)"), 3);
  EXPECT_DOUBLE_EQ(run("min(2, 5)"), 2);
  EXPECT_DOUBLE_EQ(run("max(2, 5)"), 5);
  EXPECT_DOUBLE_EQ(run("clamp(7, 0, 1)"), 1);
  EXPECT_DOUBLE_EQ(run("clamp(-7, 0, 1)"), 0);
}

TEST(Interpolant, ReadsTimeAndTheActorsProperties) {
  EXPECT_NEAR(run(".5 + .5 * sin(2 * pi * t)", 0.25), 1, 1e-12);
  EXPECT_DOUBLE_EQ(run("N0 * my \"energy\"", 0, 0.5, 0.6), 0.3);
}

TEST(Interpolant, DivisionByZeroIsZeroNotInfinity) { EXPECT_DOUBLE_EQ(run("1 / (N0 - N0)"), 0); }

TEST(Interpolant, TooDeepAnExpressionIsRejectedAtLoad) {
  std::string deep = "1";
  for (int i = 0; i < 40; ++i) deep = "(" + deep + " + 1)";
  std::string right = "1";
  for (int i = 0; i < 40; ++i) right = "1 + (" + right + ")";
  auto c = compile(right);
  EXPECT_FALSE(c->scene);
  EXPECT_NE(c->diagnostics.render(c->sources).find("too deeply nested"), std::string::npos);
  EXPECT_DOUBLE_EQ(run(deep), 41);  // left-nested sums need a stack of two
}

}  // namespace
}  // namespace improv::signal
