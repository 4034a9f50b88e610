#include "motion/clip.h"

#include <cmath>
#include <numbers>

namespace improv::motion {

Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat axis_rotation(int axis, double degrees) {
  const double half = degrees * std::numbers::pi / 360.0;
  const double s = std::sin(half);
  Quat q{std::cos(half), 0, 0, 0};
  (axis == 0 ? q.x : axis == 1 ? q.y : q.z) = s;
  return q;
}

std::uint32_t Clip::find_joint(const std::string& name) const {
  for (std::uint32_t j = 0; j < joints.size(); ++j) {
    if (joints[j].name == name) return j;
  }
  return kNoJoint;
}

}  // namespace improv::motion
