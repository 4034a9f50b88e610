#include "motion/curve.h"

#include <gtest/gtest.h>

#include <limits>

namespace improv::motion {
namespace {

TEST(Curve, ReproducesKeysAtKeyTimesAndInterpolatesBetween) {
  Curve curve{.values = {0, 90, 30}, .frames_per_second = 2, .loops = false};
  EXPECT_FLOAT_EQ(curve.sample(0), 0);
  EXPECT_FLOAT_EQ(curve.sample(0.5), 90);
  EXPECT_FLOAT_EQ(curve.sample(1), 30);
  EXPECT_FLOAT_EQ(curve.sample(0.25), 45);
  EXPECT_FLOAT_EQ(curve.sample(0.75), 60);
}

TEST(Curve, HoldsItsEndsUnlessItLoops) {
  Curve once{.values = {0, 90, 30}, .frames_per_second = 2, .loops = false};
  EXPECT_FLOAT_EQ(once.sample(-1), 0);
  EXPECT_FLOAT_EQ(once.sample(7), 30);
  Curve loop = once;
  loop.loops = true;  // a period of two frames: the last frame is the first again
  EXPECT_FLOAT_EQ(loop.sample(1.25), 45);
  EXPECT_FLOAT_EQ(loop.sample(10.5), 90);
}

TEST(Curve, NeverReadsOutsideItsValues) {
  Curve curve{.values = {1, 2}, .frames_per_second = 30, .loops = true};
  EXPECT_FLOAT_EQ(curve.sample(std::numeric_limits<double>::infinity()), 1);
  EXPECT_FLOAT_EQ(curve.sample(std::numeric_limits<double>::quiet_NaN()), 1);
  EXPECT_FLOAT_EQ(Curve{}.sample(3), 0);
}

}  // namespace
}  // namespace improv::motion
