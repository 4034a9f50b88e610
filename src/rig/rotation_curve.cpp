#include "rig/rotation_curve.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace improv::rig {

namespace {

Quatf operator*(const Quatf& a, const Quatf& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// `angle` moved by whole turns to lie within half a turn of `near` (rounded by a conversion to
// int, not nearbyint, which is a library call without SSE4.1: this runs six times a part).
float nearest_turn(float angle, float near) {
  const float turns = (near - angle) * (1.0f / 360.0f);
  return angle + 360.0f * static_cast<float>(static_cast<int>(turns + (turns < 0 ? -0.5f : 0.5f)));
}

constexpr float kPi = 3.14159265358979f;

// atan2 with the arctangent of Abramowitz & Stegun 4.4.49 (|error| ≤ 2·10⁻⁸ rad on [0, 1], below
// a float's own rounding), inline: the library's atan2f and asinf are calls, and a slerped part
// needs three a step.
float inline_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  if (ax == 0 && ay == 0) return 0;
  const bool steep = ay > ax;
  const float r = steep ? ax / ay : ay / ax, z = r * r;
  float a = r * (1 + z * (-0.3333314528f +
                          z * (0.1999355085f +
                               z * (-0.1420889944f +
                                    z * (0.1065626393f +
                                         z * (-0.0752896400f +
                                              z * (0.0429096138f +
                                                   z * (-0.0161657367f + z * 0.0028662257f))))))));
  if (steep) a = kPi / 2 - a;
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

// angles_from_rotation(matrix(q)) (skeleton.h), from the five or seven entries of the matrix it
// reads, with the roll as atan2(sin r, cos r) rather than asin(sin r).
std::array<float, 3> angles_of(const Quatf& q) {
  const float w = q.w, x = q.x, y = q.y, z = q.z;
  const float m0 = 1 - 2 * (y * y + z * z), m1 = 2 * (x * y - w * z), m2 = 2 * (x * z + w * y);
  const float m4 = 1 - 2 * (x * x + z * z), m7 = 2 * (y * z + w * x);
  constexpr float kDegrees = 180 / kPi;
  float pitch, yaw;
  if (std::fabs(m1) < 0.99999f) {
    pitch = inline_atan2(m7, m4);
    yaw = inline_atan2(m2, m0);
  } else {  // gimbal lock: roll ±90°, pitch and yaw turn about one axis; give it all to pitch
    const float m5 = 2 * (y * z - w * x), m8 = 1 - 2 * (x * x + y * y);
    yaw = 0;
    pitch = inline_atan2(-m5, m8);
  }
  const float roll = inline_atan2(-m1, std::sqrt(m4 * m4 + m7 * m7));
  return {pitch * kDegrees, roll * kDegrees, yaw * kDegrees};
}

// How far apart, in degrees, the per-angle lerp and the slerp between keys `a` and `b` come at
// a quarter, a half and three quarters of the way, worked out in double precision.
double lerp_error(const RotationKey& a, const RotationKey& b, float pitch_sign) {
  struct Q {
    double w, x, y, z;
  };
  const auto times = [](const Q& p, const Q& q) {
    return Q{p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z,
             p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
             p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x,
             p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w};
  };
  const auto about = [](int axis, double degrees) {
    const double h = degrees * std::numbers::pi / 360;
    Q q{std::cos(h), 0, 0, 0};
    (axis == 0 ? q.x : axis == 1 ? q.y : q.z) = std::sin(h);
    return q;
  };
  const Q from{a.rotation.w, a.rotation.x, a.rotation.y, a.rotation.z};
  double worst = 0;
  for (double t : {0.25, 0.5, 0.75}) {
    const double h = a.half_angle * t, s = std::sin(h);
    const Q slerp = times(from, Q{std::cos(h), s * a.axis.x, s * a.axis.y, s * a.axis.z});
    double angle[3];
    for (int i = 0; i < 3; ++i) angle[i] = a.angles[i] + (b.angles[i] - a.angles[i]) * t;
    // Rx(pitch) · Rz(roll) · Ry(yaw), as skeleton.h composes them.
    const Q lerp =
        times(times(about(0, pitch_sign * angle[0]), about(2, angle[1])), about(1, angle[2]));
    const Q d = times(Q{slerp.w, -slerp.x, -slerp.y, -slerp.z}, lerp);
    const double v = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    worst = std::max(worst, 2 * std::atan2(v, std::fabs(d.w)) * 180 / std::numbers::pi);
  }
  return worst;
}

}  // namespace

Mat3 matrix(const Quatf& q) {
  const float w = q.w, x = q.x, y = q.y, z = q.z;
  return {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
           2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),  //
           2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
}

// Shepperd's method: divide by the largest of the four diagonal combinations, so that no
// rotation loses precision.
Quatf quaternion(const Mat3& rotation) {
  const auto& m = rotation.m;
  const float trace = m[0] + m[4] + m[8];
  Quatf q;
  if (trace >= m[0] && trace >= m[4] && trace >= m[8]) {
    const float s = 2 * std::sqrt(std::max(0.0f, 1 + trace));
    q = {s / 4, (m[7] - m[5]) / s, (m[2] - m[6]) / s, (m[3] - m[1]) / s};
  } else if (m[0] >= m[4] && m[0] >= m[8]) {
    const float s = 2 * std::sqrt(std::max(0.0f, 1 + m[0] - m[4] - m[8]));
    q = {(m[7] - m[5]) / s, s / 4, (m[1] + m[3]) / s, (m[2] + m[6]) / s};
  } else if (m[4] >= m[8]) {
    const float s = 2 * std::sqrt(std::max(0.0f, 1 - m[0] + m[4] - m[8]));
    q = {(m[2] - m[6]) / s, (m[1] + m[3]) / s, s / 4, (m[5] + m[7]) / s};
  } else {
    const float s = 2 * std::sqrt(std::max(0.0f, 1 - m[0] - m[4] + m[8]));
    q = {(m[3] - m[1]) / s, (m[2] + m[6]) / s, (m[5] + m[7]) / s, s / 4};
  }
  const float n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

void RotationCurve::add_key(const Mat3& rotation, std::array<float, 3> angles) {
  RotationKey key;
  key.rotation = quaternion(rotation);
  key.angles = angles;
  if (!keys.empty()) {
    RotationKey& previous = keys.back();
    const Quatf& a = previous.rotation;
    Quatf d = Quatf{a.w, -a.x, -a.y, -a.z} * key.rotation;
    if (d.w < 0) d = {-d.w, -d.x, -d.y, -d.z};  // q and -q are one rotation: go the shorter way
    const float s = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (s > 1e-7f) {
      previous.axis = {d.x / s, d.y / s, d.z / s};
      previous.half_angle = std::atan2(s, d.w);
    }
    previous.lerps = lerp_error(previous, key, pitch_sign) <= kLerpTolerance;
  }
  keys.push_back(key);
}

std::array<float, 3> RotationCurve::sample(double seconds) const {
  if (keys.empty()) return {0, 0, 0};
  return sample_at(motion::frame_position(keys.size(), frames_per_second, loops, seconds));
}

std::array<float, 3> RotationCurve::sample_at(const motion::FramePosition& at) const {
  const RotationKey& key = keys[at.first];
  if (at.t == 0 || key.half_angle == 0) return key.angles;
  const RotationKey& next = keys[at.second];
  if (key.lerps) {
    return {key.angles[0] + (next.angles[0] - key.angles[0]) * at.t,
            key.angles[1] + (next.angles[1] - key.angles[1]) * at.t,
            key.angles[2] + (next.angles[2] - key.angles[2]) * at.t};
  }
  // slerp(a, b, t) = a · (a⁻¹ · b)^t, and (a⁻¹ · b)^t turns by t times the angle about the axis.
  const float h = key.half_angle * at.t, s = std::sin(h);
  const Quatf q = key.rotation * Quatf{std::cos(h), s * key.axis.x, s * key.axis.y, s * key.axis.z};
  std::array<float, 3> a = angles_of(q), near;
  a[0] *= pitch_sign;
  float off_a = 0;
  for (int i = 0; i < 3; ++i) {
    near[i] = key.angles[i] + (next.angles[i] - key.angles[i]) * at.t;
    a[i] = nearest_turn(a[i], near[i]);
    off_a += std::fabs(a[i] - near[i]);
  }
  // The other triple of the same rotation, Rx(p + 180°)·Rz(180° − r)·Ry(y + 180°), has a pitch
  // and a yaw half a turn from these: it can be nearer only when these are off by over 180°.
  if (off_a <= 180) return a;
  std::array<float, 3> b = {a[0] + 180, 180 - a[1], a[2] + 180};
  float off_b = 0;
  for (int i = 0; i < 3; ++i) {
    b[i] = nearest_turn(b[i], near[i]);
    off_b += std::fabs(b[i] - near[i]);
  }
  return off_a <= off_b ? a : b;
}

}  // namespace improv::rig
