#pragma once
// One part's keyframed rotation as the body plays it (issue 13: "keys reproduced at key times,
// interpolation between them (slerp for rotations)"): a unit quaternion a frame, read with
// spherical linear interpolation between the two frames around a time and then expressed as the
// part's Pitch·Roll·Yaw DOFs (skeleton.h's rotation order, with its `flip pitch` sign). A
// per-angle lerp of Euler angles bends a turn about an oblique axis off its great circle (the
// part wobbles between keys); the slerp turns it about one fixed axis at a constant rate.
//
// Built once, when an action library is built (rig/retarget fills it); sampling allocates
// nothing and looks nothing up: one sine and cosine, a quaternion product, and the angles of
// the result (three arctangents), or a lerp of the angles where that is the same to within
// kLerpTolerance.

#include <array>
#include <vector>

#include "motion/curve.h"
#include "rig/skeleton.h"

namespace improv::rig {

// A unit quaternion w + xi + yj + zk, single precision as the body's matrices are.
struct Quatf {
  float w = 1, x = 0, y = 0, z = 0;
};

// One frame of a RotationCurve, with what slerp needs to reach the next frame precomputed.
struct RotationKey {
  Quatf rotation;                        // the part's rotation relative to its parent
  std::array<float, 3> angles{0, 0, 0};  // the same as DOFs: pitch (signed), roll, yaw, degrees
  // The turn from this key to the next one, the shorter way: rotation⁻¹ · next =
  // (cos h, sin h · axis), h = half_angle in radians (0 ≤ h ≤ π/2); the identity for the last.
  Vec3f axis;
  float half_angle = 0;
  // Whether the per-angle lerp from this key to the next stays within kLerpTolerance of the
  // slerp (checked when the key was added): then sampling lerps, which costs no sine, cosine or
  // arctangent. Frames of motion capture, 1/30 s apart, turn a part a few degrees, where the two
  // differ by far less than that; a large turn, or one near the roll of ±90° where Euler angles
  // race, slerps.
  bool lerps = true;
};

// Degrees: how far the lerp may stray from the slerp for a key to lerp (RotationKey::lerps). At
// a metre from the joint, 0.9 mm: nothing anyone sees, and it lets the frames of ordinary motion
// capture (a few degrees a frame) lerp, so an imported DOF costs what a procedural one does
// (bench/README.md; at 0.01° half the benchmark's frame pairs slerped, 9 % of the step).
inline constexpr float kLerpTolerance = 0.05f;

struct RotationCurve {
  // One a frame. The angles are unwrapped from frame to frame (a turn through 180° does not
  // jump) and are what the curve gives at the key times, exactly.
  std::vector<RotationKey> keys;
  double frames_per_second = 30;  // frames a second of the action's clock, > 0
  bool loops = true;              // past the last frame: start over (else hold the last)
  float pitch_sign = 1;           // the part's (Skeleton::pitch_sign)

  // Appends a frame: the part's rotation relative to its parent, and the same as DOFs (unwrapped
  // by the caller). Fills in the previous key's turn to this one.
  void add_key(const Mat3& rotation, std::array<float, 3> angles);

  // Pitch, roll and yaw at `seconds` of the action's clock (motion::frame_position): the keys'
  // own angles at key times; between them, the slerp's angles (to within kLerpTolerance) — of
  // the two Pitch·Roll·Yaw triples that make the same rotation, and their whole turns, those
  // nearest the frames' per-angle interpolation, so that the DOFs go on continuously from key
  // to key.
  std::array<float, 3> sample(double seconds) const;
  // The same at a frame position of this curve (of its size, rate and looping; keys not empty).
  std::array<float, 3> sample_at(const motion::FramePosition& at) const;
};

// The rotation matrix of unit quaternion `q`, and back.
Mat3 matrix(const Quatf& q);
Quatf quaternion(const Mat3& rotation);

}  // namespace improv::rig
