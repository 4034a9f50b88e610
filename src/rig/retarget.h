#pragma once
// Retargeting: an action's imported motion (lang::ImportedMotion, a motion::Clip and which of
// its joints move which parts) onto one model's skeleton, as one curve a DOF (paper: imported
// actions "specify time varying values for various DOFs"). Run once a model, when an action
// library is built; the body then samples the curves as it samples any channel.
//
// What it keeps. A joint's turn from the file's rest pose becomes the same turn of its part
// from the model's rest pose, about the same axes relative to the bone: each mapped part's
// rest bone (towards its first child part) is aligned with the file's rest bone (towards the
// joint that moves that child, or its own first child or End Site) by the smallest rotation
// A, and the file's world rotation G of the joint is carried over as A⁻¹·G·A. So a T-pose
// file's arm at rest is the humanoid's arm at rest (hanging), and a 90° elbow bend in the file
// is a 90° elbow bend of the actor, whatever the axis the file bent it about. Joints that move
// no part still turn the joints below them (a Mixamo LeftShoulder turns LeftArm). The angles
// are the model's Pitch·Roll·Yaw (skeleton.h), with its `flip pitch` sign, unwrapped from frame
// to frame so that a turn through 180° does not jump; between frames the body slerps the part's
// rotation (rotation_curve.h). Both files and models have y up and face
// +z (BVH's convention).
//
// The root: its turn as above; its position, from the first frame played, scaled from the
// file's units to metres by the two rest poses' hip heights above their lowest joint: the
// vertical bob becomes the root part's y DOF, the travel across the floor (x, z) the action's
// RootTravel, which moves the actor itself (anim/root_motion.h); none `in place`.

#include <cstdint>
#include <vector>

#include "lang/scene.h"
#include "motion/curve.h"
#include "motion/root_travel.h"
#include "rig/rotation_curve.h"
#include "rig/skeleton.h"

namespace improv::rig {

struct DofCurve {
  std::uint32_t dof = 0;  // into the skeleton's DOFs
  motion::Curve curve;
};

// A played part's rotation, keyed frame by frame.
struct PartRotation {
  std::uint32_t part = 0;  // into the skeleton's parts
  RotationCurve curve;
};

struct RetargetedMotion {
  std::vector<PartRotation> rotations;  // in part order
  std::vector<DofCurve> positions;      // the root part's position DOFs (its y), in DOF order
  motion::RootTravel travel;            // the root's travel; empty `in place`
};

// The curves of the parts `motion` plays (JointPart::plays) that `skeleton` has. Allocates;
// nothing when the clip has no frames.
RetargetedMotion retarget(const Skeleton& skeleton, const lang::ImportedMotion& motion);

}  // namespace improv::rig
