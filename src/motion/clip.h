#pragma once
// Keyframed motion as runtime data (paper, "imported keyframed animation ... actions that
// specify time varying values for various DOFs"), kept apart from the importers that build it
// (io/) and the jobs that play it (rig/retarget, anim/), as ozz-animation keeps its runtime
// skeleton and animation apart from its offline builders. This layer sits below the language
// and the body, and knows nothing of either: a Clip holds a file's skeleton and its frames, as
// the file wrote them.
//
// Frames and units. A clip's space is the file's: y up; lengths in the file's units (BVH
// files use centimetres or inches; the retargeting scales them to the model). Rotations are
// unit quaternions, right-handed, each joint's relative to its parent; at rest (every
// rotation the identity) every joint's axes are the parent's, as BVH defines them.

#include <cstdint>
#include <string>
#include <vector>

namespace improv::motion {

inline constexpr std::uint32_t kNoJoint = 0xffffffffu;

struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

// A unit quaternion w + xi + yj + zk; the identity by default.
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

// a · b: b applied first, then a (as with matrices applied to column vectors).
Quat operator*(const Quat& a, const Quat& b);
// The rotation by `degrees` about axis 0 (x), 1 (y) or 2 (z).
Quat axis_rotation(int axis, double degrees);

struct Joint {
  std::string name;                 // as the file spells it
  std::uint32_t parent = kNoJoint;  // index into Clip::joints, parents first; kNoJoint: a root
  Vec3 offset;                      // the joint's position in its parent's frame at rest
  // Where the bone ends when the joint has no child joint (BVH's End Site), in its frame.
  bool has_end = false;
  Vec3 end;
};

struct Clip {
  std::string name;           // the animation's name in its file (glTF's); "" when it has none
  std::vector<Joint> joints;  // parents before their children; joint 0 is the root
  std::uint32_t frame_count = 0;
  double frame_time = 1.0 / 30;  // seconds between frames, > 0
  // The joints' rotations, frame by frame: rotations[frame * joints.size() + joint].
  std::vector<Quat> rotations;
  // The root's position, frame by frame (its offset where the file has no position channels).
  std::vector<Vec3> root_positions;

  // Seconds from the first frame to the last.
  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0; }
  const Quat& rotation(std::uint32_t frame, std::uint32_t joint) const {
    return rotations[static_cast<std::size_t>(frame) * joints.size() + joint];
  }
  // The joint named `name` (exactly), kNoJoint when the clip has none.
  std::uint32_t find_joint(const std::string& name) const;
};

}  // namespace improv::motion
