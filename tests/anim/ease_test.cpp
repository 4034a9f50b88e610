// The ease of group weights (ease.h): "its weight transitions smoothly from zero to one".

#include "anim/ease.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_scene.h"

namespace improv::anim {
namespace {

using testing::load;
using testing::select;

TEST(Ease, IsSmoothstepWithItsIntegral) {
  EXPECT_DOUBLE_EQ(ease(0), 0);
  EXPECT_DOUBLE_EQ(ease(0.5), 0.5);
  EXPECT_DOUBLE_EQ(ease(1), 1);
  EXPECT_DOUBLE_EQ(ease(-1), 0);
  EXPECT_DOUBLE_EQ(ease(2), 1);
  EXPECT_DOUBLE_EQ(ease_integral(1), 0.5);
  EXPECT_NEAR((ease_integral(0.3 + 1e-6) - ease_integral(0.3)) / 1e-6, ease(0.3), 1e-5);
}

// Samples a weight every millisecond and checks it is C¹: no jump in value, and no jump in
// slope bigger than the curve's bounded second derivative allows.
void expect_c1(const std::vector<double>& w, double dt, double max_second_derivative) {
  for (std::size_t i = 2; i < w.size(); ++i) {
    double slope_before = (w[i - 1] - w[i - 2]) / dt, slope_after = (w[i] - w[i - 1]) / dt;
    ASSERT_LE(std::fabs(slope_after - slope_before), max_second_derivative * dt * 1.01 + 1e-4)
        << "slope jumps at sample " << i;
  }
}

TEST(Ease, GroupWeightsAreC1AndTakeTheTransitionTime) {
  auto scene = load(R"(
define GROUP "G" of actions transition .5 seconds { "Rest" "A" "B" "Slow" }
define ACTION "Rest" { }
define ACTION "A" { HEAD 10 0 0 { 0 0 0 } }
define ACTION "B" { HEAD -10 0 0 { 0 0 0 } }
define ACTION "Slow" { HEAD 30 0 0 { 0 0 0 } transition 1.2 seconds }
define ACTOR "Otto" { }
)");
  ASSERT_TRUE(scene->scene);
  Body body = scene->body();
  const lang::Id rest = scene->action("Rest"), a = scene->action("A"), b = scene->action("B"),
                 slow = scene->action("Slow");
  constexpr double dt = 0.001;
  std::vector<double> wa, wb, wrest;
  body.apply(select(a, 1.0));
  for (int i = 0; i <= 3000; ++i) {
    double t = 1.0 + i * dt;
    if (i == 250) body.apply(select(b, t));  // interrupts A's fade-in half way
    body.step(t, {});
    wa.push_back(body.weight(a));
    wb.push_back(body.weight(b));
    wrest.push_back(body.weight(rest));
    if (i == 0) {
      EXPECT_FLOAT_EQ(body.weight(a), 0);
      EXPECT_FLOAT_EQ(body.weight(rest), 1);
    }
  }
  // Smoothstep over T = .5 s has |w''| <= 6 / T² = 24 per s²; the interrupted Hermite a little
  // more.
  expect_c1(wa, dt, 40);
  expect_c1(wb, dt, 40);
  expect_c1(wrest, dt, 40);
  EXPECT_FLOAT_EQ(wb.back(), 1);
  EXPECT_FLOAT_EQ(wa.back(), 0);
  EXPECT_NEAR(wb[250 + 500], 1, 1e-6);  // B is in after its .5 s
  EXPECT_LT(wb[250 + 450], 0.99);
  // An action's own transition overrides its group's.
  body.apply(select(slow, 5));
  body.step(5 + 1.1, {});
  EXPECT_LT(body.weight(slow), 0.999f);
  EXPECT_GT(body.weight(slow), 0.9f);
  body.step(5 + 1.2, {});
  EXPECT_FLOAT_EQ(body.weight(slow), 1);
}

TEST(WeightCurve, ContinuesValueAndSlopeWhenRetargeted) {
  WeightCurve rising = retarget(constant_weight(0), 0, 1, 1);
  WeightCurve falling = retarget(rising, 0.3, 0, 0.5);
  EXPECT_DOUBLE_EQ(falling.at(0.3), rising.at(0.3));
  EXPECT_NEAR(falling.rate(0.3), rising.rate(0.3), 1e-12);
  EXPECT_DOUBLE_EQ(falling.at(0.8), 0);
  EXPECT_DOUBLE_EQ(falling.rate(0.8), 0);
}

}  // namespace
}  // namespace improv::anim
