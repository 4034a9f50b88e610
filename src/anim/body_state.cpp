#include "anim/body_state.h"

namespace improv::anim {

namespace {
// A body's arena starts this large: a humanoid playing a few dozen actions fits in it.
constexpr std::size_t kArenaBytes = 24 * 1024;
}  // namespace

BodyState::BodyState(const ActionLibrary& library, std::uint64_t seed, lang::Vec3 location)
    : seed(seed), arena(kArenaBytes) {
  const std::size_t dof_count = library.skeleton->dof_count();
  const std::size_t part_count = library.skeleton->part_count();
  actions.assign(library.actions.size(), ActionState{});
  groups.assign(library.groups.size(), GroupState{});
  showing.assign(std::max<std::size_t>(library.actions.size(), 1), kNone);
  showing_first.assign(library.groups.size() + 1, 0);
  const std::size_t points = std::max<std::size_t>(library.noise_points, 1);
  gather_octaves.assign(points, 0);
  gather_times.assign(points, 0.0);
  gather_seeds.assign(points, signal::NoiseSeed{});
  for (auto* scratch : {&gather_x, &gather_y, &gather_z, &gather_out}) {
    scratch->assign(points, 0.0f);
  }
  property_values.assign(std::max<std::size_t>(library.max_properties, 1), 0.0);
  value.assign(dof_count, 0);
  coverage.assign(dof_count, 0);
  sum.assign(dof_count, 0);
  weight_sum.assign(dof_count, 0);
  dofs.assign(dof_count, 0);
  driven.assign(dof_count, 0);
  local.assign(part_count, rig::Mat3{});
  model_space.assign(part_count, rig::Transform{});
  solved.assign(part_count, 0);
  matrices.assign(16 * part_count, 0);
  motion.location = location;
  motion.turn = Turn{0, 0, 0, 0};
}

}  // namespace improv::anim
