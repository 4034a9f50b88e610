#pragma once
// Inverse kinematics for positional DOFs (paper, "Degrees Of Freedom": "The author can also
// simply position a part, such as a hand or a foot. The system automatically does the necessary
// inverse kinematics to preserve the kinematic chain").
//
// Both solvers start from the pose they are given (the rotational pose composited so far) and
// change it as little as they can, so a target that moves continuously from where the part
// already is gives a pose that moves continuously: this is how a transition between a
// rotational action and a positional one stays smooth (see anim/compositor.h). Bones are never
// stretched: the chain only rotates. Everything is in the actor's frame; nothing allocates.

#include <array>
#include <cstdint>
#include <span>

#include "rig/skeleton.h"

namespace improv::rig {

inline constexpr std::size_t kMaxChainJoints = 8;

// The joints that move a part placed by a positional DOF: the unbranched run of its ancestors
// (each the only child of the next), never the root, at most kMaxChainJoints. A run of a single
// joint whose parent is not the root takes that parent too (HEAD → NECK and CHEST), so every
// chain can reach. Two joints (a limb: UP_ARM, LO_ARM → HAND) are solved analytically, more by
// FABRIK, one by aiming it.
struct IkChain {
  std::uint32_t effector = kNoIndex;                    // the part placed
  std::array<std::uint32_t, kMaxChainJoints> joints{};  // top (nearest the root) first
  std::uint32_t joint_count = 0;
};

IkChain make_chain(const Skeleton& skeleton, std::uint32_t effector);

// How far the effector can be from the chain's top joint: the sum of its bone lengths.
float chain_reach(const IkChain& chain, std::span<const Transform> model_space);

// A target with some axes left free (`fixed[axis]` false): keeps the fixed axes and pulls the
// free ones towards the chain's top joint just enough that the target is in reach (when the
// fixed axes alone allow it). A single positional DOF (R_HAND.x) then moves the hand along x
// while the arm stays on its length, as an animator expects, instead of pointing at a point it
// cannot reach.
Vec3f reachable_target(const IkChain& chain, std::span<const Transform> model_space, Vec3f target,
                       const bool fixed[3]);

struct FabrikOptions {
  int max_iterations = 32;
  float tolerance = 1e-4f;  // metres; stops once the effector is this close
  // Joint limit: the most a bone may bend away from the line of its parent bone, degrees
  // (0..180). The first bone of the chain is free.
  float max_bend_degrees = 120;
};

// Places chain.effector at `target` (or as near as the chain reaches), rewriting the local
// rotations of the chain's joints and the model-space transforms of the parts below them.
// `model_space` must be the forward kinematics of `local`.
void solve_ik(const Skeleton& skeleton, const IkChain& chain, Vec3f target, std::span<Mat3> local,
              std::span<Transform> model_space, const FabrikOptions& options = {});

// The two solvers, for tests. Two-bone: bends the middle joint about its current bending axis
// (the lower joint's x axis when the limb is straight) to get the distance right, then swings
// the top joint by the smallest rotation that points the limb at the target.
void solve_two_bone(const Skeleton& skeleton, const IkChain& chain, Vec3f target,
                    std::span<Mat3> local, std::span<Transform> model_space);
void solve_fabrik(const Skeleton& skeleton, const IkChain& chain, Vec3f target,
                  std::span<Mat3> local, std::span<Transform> model_space,
                  const FabrikOptions& options);

}  // namespace improv::rig
