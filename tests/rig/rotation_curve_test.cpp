// A part's keyframed rotation (rotation_curve.h): its keys at key times, the slerp between.

#include "rig/rotation_curve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace improv::rig {
namespace {

// The angle in degrees of the turn from rotation a to rotation b.
float degrees_between(const Mat3& a, const Mat3& b) {
  const Mat3 d = a.transposed() * b;
  const float c = (d.m[0] + d.m[4] + d.m[8] - 1) / 2;
  return std::acos(std::fmax(-1.0f, std::fmin(1.0f, c))) * 180 / std::numbers::pi_v<float>;
}

RotationCurve two_keys(std::array<float, 3> a, std::array<float, 3> b, float pitch_sign = 1) {
  RotationCurve curve;
  curve.frames_per_second = 1;
  curve.loops = false;
  curve.pitch_sign = pitch_sign;
  curve.add_key(rotation_from_angles(pitch_sign * a[0], a[1], a[2]), a);
  curve.add_key(rotation_from_angles(pitch_sign * b[0], b[1], b[2]), b);
  return curve;
}

Mat3 rotation(const std::array<float, 3>& angles, float pitch_sign = 1) {
  return rotation_from_angles(pitch_sign * angles[0], angles[1], angles[2]);
}

TEST(RotationCurve, ReproducesItsKeysAtKeyTimes) {
  const RotationCurve curve = two_keys({10, -20, 30}, {100, 40, -150});
  EXPECT_EQ(curve.sample(0), (std::array<float, 3>{10, -20, 30}));
  EXPECT_EQ(curve.sample(1), (std::array<float, 3>{100, 40, -150}));
  EXPECT_EQ(curve.sample(5), (std::array<float, 3>{100, 40, -150}));  // held: it does not loop
}

TEST(RotationCurve, TurnsAboutOneAxisAtAConstantRateBetweenKeys) {
  for (float sign : {1.0f, -1.0f}) {  // and with a part's flipped pitch
    const std::array<float, 3> a{10, -20, 30}, b{100, 40, -150};
    const RotationCurve curve = two_keys(a, b, sign);
    const float turn = degrees_between(rotation(a, sign), rotation(b, sign));
    for (float t : {0.25f, 0.5f, 0.75f}) {
      const Mat3 at = rotation(curve.sample(t), sign);
      EXPECT_NEAR(degrees_between(rotation(a, sign), at), turn * t, 1e-2) << t;
      EXPECT_NEAR(degrees_between(at, rotation(b, sign)), turn * (1 - t), 1e-2) << t;
    }
  }
}

TEST(RotationCurve, ASmallTurnBetweenFramesLerpsWhereThatIsTheSlerpToAHundredthOfADegree) {
  const std::array<float, 3> a{10, -20, 30}, b{11, -19, 31};  // a frame of motion capture: 1.8°
  const RotationCurve small = two_keys(a, b);
  EXPECT_TRUE(small.keys[0].lerps);
  const float turn = degrees_between(rotation(a), rotation(b));
  for (float t : {0.25f, 0.5f, 0.75f}) {
    const Mat3 at = rotation(small.sample(t));
    EXPECT_NEAR(degrees_between(rotation(a), at), turn * t, kLerpTolerance) << t;
    EXPECT_NEAR(degrees_between(at, rotation(b)), turn * (1 - t), kLerpTolerance) << t;
  }
  EXPECT_FALSE(two_keys(a, {100, 40, -150}).keys[0].lerps);
}

TEST(RotationCurve, GoesOnContinuouslyThroughHalfATurn) {
  // A yaw from 170° to 190° (unwrapped, as retargeting writes it): half-way is 180°, not -180°.
  const RotationCurve curve = two_keys({0, 0, 170}, {0, 0, 190});
  EXPECT_NEAR(curve.sample(0.5)[2], 180, 1e-3);
  EXPECT_NEAR(curve.sample(0.75)[2], 185, 1e-3);
  EXPECT_NEAR(curve.sample(0.5)[0], 0, 1e-3);
}

}  // namespace
}  // namespace improv::rig
