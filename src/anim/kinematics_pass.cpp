#include "anim/kinematics_pass.h"

#include "rig/ik.h"
#include "rig/skeleton.h"

namespace improv::anim {

void kinematics_pass(const ActionLibrary& library, BodyState& state) {
  const rig::Skeleton& skeleton = *library.skeleton;
  const std::size_t parts = skeleton.part_count();
  // The per-part buffers by pointer, held in registers: `solved` is bytes, which may alias
  // anything, so each store to it would otherwise reload the others' data pointers.
  const float* const value = state.value.data();
  rig::Mat3* const local = state.local.data();
  std::uint8_t* const solved = state.solved.data();
  // Rotations, then the root's position, then forward kinematics of the rotational pose.
  for (std::size_t p = 0; p < parts; ++p) {
    const float* angles = &value[rig::rotation_dof(p)];
    local[p] = rig::rotation_from_angles(skeleton.pitch_sign(p) * angles[0], angles[1], angles[2]);
    solved[p] = 0;
  }
  if (parts > 0) {
    // The composite of the root's positions is an offset from its rest position (skeleton.h).
    rig::Vec3f rest = skeleton.rest_offset(0);
    const float* root = &value[rig::position_dof(0)];
    rig::forward_kinematics(skeleton, state.local, rest + rig::Vec3f{root[0], root[1], root[2]},
                            state.model_space);
  }
  for (const IkEntry& entry : library.ik) {
    const std::size_t base = rig::position_dof(entry.part);
    const float* cover = &state.coverage[base];
    if (cover[0] <= 0 && cover[1] <= 0 && cover[2] <= 0) continue;
    // The composite `v` holds coverage-weighted offsets from the rest position; what it does
    // not cover is where the rotations put the part (`now`).
    rig::Vec3f now = state.model_space[entry.part].translation;
    rig::Vec3f rest = skeleton.rest_position(entry.part);
    const float* v = &value[base];
    rig::Vec3f target{v[0] + cover[0] * rest.x + (1 - cover[0]) * now.x,
                      v[1] + cover[1] * rest.y + (1 - cover[1]) * now.y,
                      v[2] + cover[2] * rest.z + (1 - cover[2]) * now.z};
    const bool fixed[3] = {cover[0] > 0, cover[1] > 0, cover[2] > 0};
    target = rig::reachable_target(entry.chain, state.model_space, target, fixed);
    rig::solve_ik(skeleton, entry.chain, target, state.local, state.model_space);
    for (std::uint32_t j = 0; j < entry.chain.joint_count; ++j) {
      const std::uint32_t joint = entry.chain.joints[j];
      solved[joint] = 1;
      // IK turned these joints: their angles are part of the pose now (the trace shows them).
      const std::uint32_t first = rig::rotation_dof(joint);
      for (std::uint32_t d = first; d < first + 3; ++d) state.driven[d] = 1;
    }
  }

  // What the body shows: angles (from IK where it turned a joint), positions, deformations.
  float* const dofs = state.dofs.data();
  const rig::Transform* const model_space = state.model_space.data();
  for (std::size_t p = 0; p < parts; ++p) {
    float* angles = &dofs[rig::rotation_dof(p)];
    const float* composite = &value[rig::rotation_dof(p)];
    if (solved[p]) {
      auto turned = rig::angles_from_rotation(local[p]);
      angles[0] = skeleton.pitch_sign(p) * turned[0], angles[1] = turned[1], angles[2] = turned[2];
    } else {
      angles[0] = composite[0], angles[1] = composite[1], angles[2] = composite[2];
    }
    float* position = &dofs[rig::position_dof(p)];
    rig::Vec3f offset = model_space[p].translation - skeleton.rest_position(p);
    position[0] = offset.x, position[1] = offset.y, position[2] = offset.z;
  }
  for (std::size_t d = rig::first_deform_dof(parts); d < state.dofs.size(); ++d) {
    dofs[d] = value[d];
  }
}

}  // namespace improv::anim
