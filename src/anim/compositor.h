#pragma once
// Action compositing (paper, "Action Compositing" and "Applying Actions To The Model"): "Within
// each group, a weighted sum is taken over the contribution of each action to each DOF. The
// values for all DOFs in every group are then composited, proceeding from back to front."
//
// Like image compositing with premultiplied alpha, DOF by DOF. Each DOF carries a value and a
// coverage (0..1: how much of it the groups so far decide). A group's layer for DOF d is
// (S, W): S = Σ wᵢ·vᵢ and W = Σ wᵢ over the group's actions that move d. A group obscures what is
// behind it by W:
//     value    ← value · (1 − W) + S
//     coverage ← coverage · (1 − W) + W
// so a DOF no action of a front group moves (W = 0) passes through unchanged, and one a front
// action fully owns (W = 1) shows only that action. If a group's weights for d add up past 1
// (two selections in quick succession) its layer is normalised to W = 1.
//
// What lies behind the back group is the rest pose: 0 for rotations and deformations (so the
// final value is `value`), and for positional DOFs wherever the rotational pose puts the part
// (final = value + (1 − coverage) · position_from_rotations): the rule that composites IK DOFs
// over rotational ones without a jump (anim/kinematics_pass.cpp). The converse, rotations over
// positions: a group that turns the joints of an IK chain with weight W is, for the positional DOFs
// of that chain's part, a layer of coverage W whose value is "where the rotations put it", so it
// scales their value and coverage by (1 − W) before its own layer goes on; a scratch in front of a
// reach wins, and fades in without a jump.

#include <cstdint>
#include <span>

namespace improv::anim {

// One group's layer over the composite so far, for the DOFs the group moves (`dofs`); `sum` and
// `weight` are indexed by DOF. No allocation. Inline: the composite pass runs it a group a step.
inline void composite_layer(std::span<const std::uint32_t> dofs, const float* sum,
                            const float* weight, float* value, float* coverage) {
  for (std::uint32_t d : dofs) {
    float w = weight[d];
    if (w <= 0) continue;
    float s = sum[d];
    if (w > 1) {
      s /= w;
      w = 1;
    }
    value[d] = value[d] * (1 - w) + s;
    coverage[d] = coverage[d] * (1 - w) + w;
  }
}

}  // namespace improv::anim
