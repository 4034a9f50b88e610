#include "anim/composite_pass.h"

#include <algorithm>
#include <span>

#include "anim/compositor.h"

namespace improv::anim {

void composite_pass(const ActionLibrary& library, BodyState& state) {
  std::fill(state.value.begin(), state.value.end(), 0.0f);
  std::fill(state.coverage.begin(), state.coverage.end(), 0.0f);
  for (std::uint32_t g = 0; g < library.groups.size(); ++g) {
    const LibraryGroup& group = library.groups[g];
    const GroupState& group_state = state.groups[g];
    std::span<const std::uint32_t> dofs(library.touched.data() + group.dof_first, group.dof_count);
    for (std::uint32_t d : dofs) state.sum[d] = state.weight_sum[d] = 0;
    for (std::uint32_t i = 0; i < group.member_count; ++i) {
      const std::uint32_t m = library.members[group.member_first + i];
      if (group_state.settled && m != group_state.leader) continue;  // weighs 0
      const LibraryAction& action = library.actions[m];
      const float w = state.actions[m].weight;
      if (w <= 0 || action.channel_count == 0) continue;
      for (std::uint32_t c = action.channel_first; c < action.channel_first + action.channel_count;
           ++c) {
        const std::uint32_t dof = library.channels[c].dof;
        state.sum[dof] += w * state.samples[c];
        state.weight_sum[dof] += w;
        state.driven[dof] = 1;
      }
    }
    // A group that turns the joints of an IK chain obscures the positional DOFs behind it on
    // that chain, by the weight it turns them with: a head scratch in front of a reach wins.
    const ChainCover* covers = library.chain_covers.data() + group.cover_first;
    for (std::uint32_t i = 0; i < group.cover_count;) {
      const std::uint32_t entry = covers[i].entry;
      float w = 0;
      for (; i < group.cover_count && covers[i].entry == entry; ++i) {
        w = std::max(w, std::min(1.0f, state.weight_sum[covers[i].dof]));
      }
      if (w <= 0) continue;
      const std::size_t base = rig::position_dof(library.ik[entry].part);
      for (std::size_t axis = base; axis < base + 3; ++axis) {
        state.value[axis] *= 1 - w;
        state.coverage[axis] *= 1 - w;
      }
    }
    composite_layer(dofs, state.sum.data(), state.weight_sum.data(), state.value.data(),
                    state.coverage.data());
  }
}

}  // namespace improv::anim
