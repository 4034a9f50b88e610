#include "rig/skeleton.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace improv::rig {

namespace {
constexpr float kDegrees = std::numbers::pi_v<float> / 180.0f;
}

float length(Vec3f a) { return std::sqrt(dot(a, a)); }
Vec3f normalize(Vec3f a) {
  float l = length(a);
  return l > 0 ? a * (1.0f / l) : a;
}

Mat3 Mat3::transposed() const { return {{m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}}; }

// R = Rx(p) Rz(r) Ry(y), multiplied out:
//   [ cr cy              -sr     cr sy           ]
//   [ cp sr cy + sp sy    cp cr  cp sr sy - sp cy ]
//   [ sp sr cy - cp sy    sp cr  sp sr sy + cp cy ]
Mat3 rotation_from_angles(float pitch, float roll, float yaw) {
  float sp = 0, cp = 1, sr = 0, cr = 1, sy = 0, cy = 1;
  if (pitch != 0) sp = std::sin(pitch * kDegrees), cp = std::cos(pitch * kDegrees);
  if (roll != 0) sr = std::sin(roll * kDegrees), cr = std::cos(roll * kDegrees);
  if (yaw != 0) sy = std::sin(yaw * kDegrees), cy = std::cos(yaw * kDegrees);
  return {{cr * cy, -sr, cr * sy,                                    //
           cp * sr * cy + sp * sy, cp * cr, cp * sr * sy - sp * cy,  //
           sp * sr * cy - cp * sy, sp * cr, sp * sr * sy + cp * cy}};
}

// So m01 = -sin r, (m11, m21) = cos r (cos p, sin p) and (m00, m02) = cos r (cos y, sin y).
std::array<float, 3> angles_from_rotation(const Mat3& rotation) {
  const auto& m = rotation.m;
  float roll = std::asin(std::fmax(-1.0f, std::fmin(1.0f, -m[1])));
  float pitch, yaw;
  if (std::fabs(m[1]) < 0.99999f) {
    pitch = std::atan2(m[7], m[4]);
    yaw = std::atan2(m[2], m[0]);
  } else {  // gimbal lock: roll ±90°, pitch and yaw turn about one axis; give it all to pitch
    yaw = 0;
    pitch = std::atan2(-m[5], m[8]);
  }
  return {pitch / kDegrees, roll / kDegrees, yaw / kDegrees};
}

Mat3 axis_angle(Vec3f axis, float radians) {
  float s = std::sin(radians), c = std::cos(radians), k = 1 - c;
  float x = axis.x, y = axis.y, z = axis.z;
  return {{c + x * x * k, x * y * k - z * s, x * z * k + y * s, y * x * k + z * s, c + y * y * k,
           y * z * k - x * s, z * x * k - y * s, z * y * k + x * s, c + z * z * k}};
}

Mat3 rotation_between(Vec3f from, Vec3f to) {
  Vec3f axis = cross(from, to);
  float s = length(axis);
  float c = dot(from, to);
  if (s < 1e-7f) {
    if (c > 0) return Mat3{};
    // Opposite: half a turn about any axis perpendicular to `from`.
    Vec3f other = std::fabs(from.x) < 0.9f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    return axis_angle(normalize(cross(from, other)), std::numbers::pi_v<float>);
  }
  return axis_angle(axis * (1.0f / s), std::atan2(s, c));
}

void Transform::write_matrix(float* out) const {
  const auto& m = rotation.m;
  out[0] = m[0], out[1] = m[3], out[2] = m[6], out[3] = 0;
  out[4] = m[1], out[5] = m[4], out[6] = m[7], out[7] = 0;
  out[8] = m[2], out[9] = m[5], out[10] = m[8], out[11] = 0;
  out[12] = translation.x, out[13] = translation.y, out[14] = translation.z, out[15] = 1;
}

Skeleton::Skeleton(const lang::Scene& scene, const lang::Model& model) {
  static constexpr const char* kSuffixes[kDofsPerPart] = {".pitch", ".roll", ".yaw",
                                                          ".x",     ".y",    ".z"};
  const std::vector<motion::Part>& model_parts = model.body.parts;
  const std::size_t n = model_parts.size();
  parents_.resize(n);
  pitch_signs_.resize(n);
  child_counts_.assign(n, 0);
  offsets_.resize(n);
  part_names_.resize(n);
  for (std::size_t p = 0; p < n; ++p) {
    const motion::Part& part = model_parts[p];
    // The resolver and the importers only let a part hang on an earlier one; forward
    // kinematics relies on it.
    assert(part.parent == motion::kNoPart || part.parent < p);
    parents_[p] = part.parent == motion::kNoPart ? kNoIndex : part.parent;
    pitch_signs_[p] = part.flip_pitch ? -1.0f : 1.0f;
    if (parents_[p] != kNoIndex) ++child_counts_[parents_[p]];
    offsets_[p] = {static_cast<float>(part.at.x), static_cast<float>(part.at.y),
                   static_cast<float>(part.at.z)};
    rest_positions_.push_back(parents_[p] == kNoIndex ? offsets_[p]
                                                      : rest_positions_[parents_[p]] + offsets_[p]);
    part_names_[p] = scene.names.find(part.name);  // interned by the resolver
    for (const char* suffix : kSuffixes) dof_names_.push_back(part.name + suffix);
  }
  subtree_ends_.assign(n, static_cast<std::uint32_t>(n));
  auto descends = [&](std::size_t q, std::size_t p) {
    for (std::uint32_t a = parents_[q]; a != kNoIndex; a = parents_[a]) {
      if (a == p) return true;
    }
    return false;
  };
  for (std::size_t p = 0; p < n; ++p) {
    std::size_t end = p + 1;
    while (end < n && descends(end, p)) ++end;
    bool contiguous = true;
    for (std::size_t q = end; q < n && contiguous; ++q) contiguous = !descends(q, p);
    if (contiguous) subtree_ends_[p] = static_cast<std::uint32_t>(end);
  }
  for (const motion::Deform& deform : model.body.deforms) {
    deform_names_.push_back(scene.names.find(deform.name));
    dof_names_.push_back(deform.name);
  }
}

std::uint32_t Skeleton::find_part(Symbol name) const {
  for (std::size_t p = 0; p < part_names_.size(); ++p) {
    if (part_names_[p] == name) return static_cast<std::uint32_t>(p);
  }
  return kNoIndex;
}

std::uint32_t Skeleton::find_dof(Symbol name, lang::DofKind kind) const {
  if (kind == lang::DofKind::deform) {
    for (std::size_t d = 0; d < deform_names_.size(); ++d) {
      if (deform_names_[d] == name) {
        return static_cast<std::uint32_t>(first_deform_dof(part_count()) + d);
      }
    }
    return kNoIndex;
  }
  std::uint32_t part = find_part(name);
  if (part == kNoIndex) return kNoIndex;
  return part_dof(part, static_cast<std::uint32_t>(kind));
}

void forward_kinematics(const Skeleton& skeleton, std::span<const Mat3> local, Vec3f root_offset,
                        std::span<Transform> model_space) {
  if (skeleton.part_count() == 0) return;
  model_space[0] = {local[0], root_offset};
  forward_kinematics_from(skeleton, local, 1, model_space);
}

void forward_kinematics_from(const Skeleton& skeleton, std::span<const Mat3> local,
                             std::size_t first, std::span<Transform> model_space, std::size_t end) {
  end = std::min(end, skeleton.part_count());
  for (std::size_t p = first < 1 ? 1 : first; p < end; ++p) {
    const Transform& parent = model_space[skeleton.parent(p)];
    // Many parts of a pose are not turned at all; they take their parent's rotation as it is. (A
    // rotation whose diagonal is all ones is the identity.)
    const auto& m = local[p].m;
    const bool turned = m[0] != 1 || m[4] != 1 || m[8] != 1;
    model_space[p].rotation = turned ? parent.rotation * local[p] : parent.rotation;
    model_space[p].translation = parent.apply(skeleton.rest_offset(p));
  }
}

}  // namespace improv::rig
