#pragma once
// The articulated body of a model (paper, "Geometry" and "Degrees Of Freedom"): parts joined by
// rotational joints, the flat DOF layout every action channel is resolved to once, and forward
// kinematics from DOF values to transforms.
//
// Axes (as the prelude and docs/LANGUAGE.md §7 state): y up, the actor faces +z, its left is +x.
// Lengths are metres. Angles are degrees in DOFs and in this interface; radians only in
// axis_angle and for the actor's heading (anim/body.h).
//
// Rotation order. A part line's three angles are Pitch, Roll and Yaw, applied in that order:
// the part's rotation relative to its parent is
//     R = Rx(pitch) · Rz(roll) · Ry(yaw)
// with every elementary rotation right-handed (counter-clockwise looking down its axis towards
// the origin). Read intrinsically: first pitch about the joint's x axis, then roll about the
// pitched z axis, then yaw about the resulting y axis, which for a hanging limb is a twist
// about the bone itself. With these signs a positive pitch tips an upright part (CHEST, HEAD)
// forward (a bow, a nod) and swings a hanging part (a leg, a shin) backward, as a knee bends; a
// positive roll swings a hanging part towards +x (the actor's left). (So an elbow, which hangs
// like a knee, bends forward with a negative pitch.)
//
// DOF layout. Every part has six DOFs, in part order, then the model's deformations:
//     part p: 6p + 0 pitch, +1 roll, +2 yaw, +3 x, +4 y, +5 z;   deformation d: 6·parts + d.
// Positional DOFs (x, y, z) are the part's joint position in the actor's frame (the actor's
// ground position, turned by its heading), measured from where the joint is in the rest pose:
// like an angle, a position DOF is 0 at rest (a hop is `PELVIS.y 0:.25`).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lang/scene.h"

namespace improv::rig {

inline constexpr std::uint32_t kNoIndex = 0xffffffffu;
inline constexpr std::uint32_t kDofsPerPart = 6;

// The DOF layout above, written once: every layer finds a part's DOFs through these.
// `axis` counts a part's DOFs in lang::DofKind's order: 0 pitch, 1 roll, 2 yaw, 3 x, 4 y, 5 z.
inline constexpr std::uint32_t kFirstPositionAxis = 3;
inline constexpr std::uint32_t part_dof(std::size_t part, std::uint32_t axis) {
  return kDofsPerPart * static_cast<std::uint32_t>(part) + axis;
}
// The part's pitch, roll, yaw are rotation_dof(part) + 0, 1, 2; its x, y, z position_dof + 0, 1, 2.
inline constexpr std::uint32_t rotation_dof(std::size_t part) { return part_dof(part, 0); }
inline constexpr std::uint32_t position_dof(std::size_t part) {
  return part_dof(part, kFirstPositionAxis);
}
// The part a part's DOF belongs to, and which of its six it is.
inline constexpr std::uint32_t part_of_dof(std::size_t dof) {
  return static_cast<std::uint32_t>(dof / kDofsPerPart);
}
inline constexpr std::uint32_t axis_of_dof(std::size_t dof) {
  return static_cast<std::uint32_t>(dof % kDofsPerPart);
}
// The first deformation's DOF in a model of `part_count` parts (the deformations follow the
// parts' DOFs).
inline constexpr std::size_t first_deform_dof(std::size_t part_count) {
  return kDofsPerPart * part_count;
}

struct Vec3f {
  float x = 0, y = 0, z = 0;
};

inline Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3f cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
float length(Vec3f a);
Vec3f normalize(Vec3f a);  // the zero vector stays zero

// A rotation matrix, row-major: m[3 * row + column]. Applied to column vectors (R · v).
// Inline: forward kinematics multiplies a few dozen of these a step.
struct Mat3 {
  std::array<float, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3f operator*(Vec3f v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
  Mat3 operator*(const Mat3& b) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        r.m[3 * i + j] = m[3 * i] * b.m[j] + m[3 * i + 1] * b.m[3 + j] + m[3 * i + 2] * b.m[6 + j];
      }
    }
    return r;
  }
  Mat3 transposed() const;
};

// Rx(pitch) · Rz(roll) · Ry(yaw), angles in degrees (see the rotation order above). A zero angle
// costs no sine or cosine.
Mat3 rotation_from_angles(float pitch, float roll, float yaw);
// The inverse: angles in degrees with roll in [-90, 90], pitch and yaw in (-180, 180].
std::array<float, 3> angles_from_rotation(const Mat3& rotation);
// The rotation by `radians` about the unit vector `axis` (right-handed).
Mat3 axis_angle(Vec3f axis, float radians);
// The smallest rotation taking unit vector `from` to unit vector `to`.
Mat3 rotation_between(Vec3f from, Vec3f to);

// A rigid transform: x' = rotation · x + translation.
struct Transform {
  Mat3 rotation;
  Vec3f translation;
  Transform operator*(const Transform& b) const {
    return {rotation * b.rotation, rotation * b.translation + translation};
  }
  Vec3f apply(Vec3f point) const { return rotation * point + translation; }
  // As a 4x4 column-major matrix.
  void write_matrix(float* out16) const;
};

// One model's static structure, resolved from names to indices once (lang::Model → Skeleton).
class Skeleton {
 public:
  Skeleton() = default;
  Skeleton(const lang::Scene& scene, const lang::Model& model);

  std::size_t part_count() const { return parents_.size(); }
  std::size_t dof_count() const { return dof_names_.size(); }
  std::size_t deform_count() const { return dof_count() - first_deform_dof(part_count()); }
  // Whether `dof` belongs to a part (not a deformation), and whether it is one of a part's
  // positions (x, y, z: the IK DOFs) rather than its rotations.
  bool is_part_dof(std::size_t dof) const { return dof < first_deform_dof(part_count()); }
  bool is_position_dof(std::size_t dof) const {
    return is_part_dof(dof) && !is_rotation(axis_of_dof(dof));
  }
  // Parent of `part`, kNoIndex for the root (part 0). Parents come before their children.
  std::uint32_t parent(std::size_t part) const { return parents_[part]; }
  std::uint32_t child_count(std::size_t part) const { return child_counts_[part]; }
  // One past the last part of `part`'s subtree when the subtree is the contiguous run
  // part, part + 1, ... (as every model written parents-first, limb by limb, has); otherwise
  // part_count(). Lets IK recompute only the parts a joint moves.
  std::uint32_t subtree_end(std::size_t part) const { return subtree_ends_[part]; }
  // The joint position in the parent's frame (for the root: in the actor's frame).
  Vec3f rest_offset(std::size_t part) const { return offsets_[part]; }
  // The joint position in the actor's frame in the rest pose (every angle 0): where a part's
  // positional DOFs are measured from.
  Vec3f rest_position(std::size_t part) const { return rest_positions_[part]; }
  // +1, or -1 for a part declared with `flip pitch` (the humanoid's arms, so that the paper's
  // positive arm pitches swing forward): the sign its pitch DOF is applied with.
  float pitch_sign(std::size_t part) const { return pitch_signs_[part]; }
  const std::string& dof_name(std::size_t dof) const { return dof_names_[dof]; }

  // The DOF `kind` of the part (or deformation) named `name`, kNoIndex when the model has none.
  std::uint32_t find_dof(Symbol name, lang::DofKind kind) const;
  std::uint32_t find_part(Symbol name) const;

  // Whether a part's DOF `axis` (axis_of_dof) is a rotation (pitch, roll, yaw).
  static bool is_rotation(std::size_t axis) { return axis < kFirstPositionAxis; }

 private:
  std::vector<Symbol> part_names_;
  std::vector<Symbol> deform_names_;
  std::vector<std::uint32_t> parents_;
  std::vector<float> pitch_signs_;
  std::vector<std::uint32_t> child_counts_;
  std::vector<std::uint32_t> subtree_ends_;
  std::vector<Vec3f> offsets_;
  std::vector<Vec3f> rest_positions_;
  std::vector<std::string> dof_names_;
};

// Forward kinematics: `local[p]` is each part's rotation relative to its parent, `root_offset`
// the root's joint position in the actor's frame. Writes each part's transform in the actor's
// frame (`model_space`). No allocation.
void forward_kinematics(const Skeleton& skeleton, std::span<const Mat3> local, Vec3f root_offset,
                        std::span<Transform> model_space);

// Recomputes the transforms of parts first, first + 1, ..., end - 1 from their parents' (which
// come before them or are placed already). The root is never recomputed.
void forward_kinematics_from(const Skeleton& skeleton, std::span<const Mat3> local,
                             std::size_t first, std::span<Transform> model_space,
                             std::size_t end = ~std::size_t{0});

}  // namespace improv::rig
