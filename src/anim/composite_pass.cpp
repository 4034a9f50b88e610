#include "anim/composite_pass.h"

#include <algorithm>
#include <span>

#include "anim/compositor.h"
#include "anim/sample_pass.h"

namespace improv::anim {

void composite_pass(const ActionLibrary& library, BodyState& state, PropertyReader properties) {
  // The buffers by pointer, held in registers: `driven` is bytes, which may alias anything, so
  // each store to it would otherwise reload every vector's data pointer from the state.
  float* const value = state.value.data();
  float* const coverage = state.coverage.data();
  float* const sum = state.sum.data();
  float* const weight_sum = state.weight_sum.data();
  std::uint8_t* const driven = state.driven.data();
  std::fill(value, value + state.value.size(), 0.0f);
  std::fill(coverage, coverage + state.coverage.size(), 0.0f);
  // Speech is the layer behind the back group: the mouth's shape at this moment of the words.
  if (library.mouth != kNone && state.time < state.speech_end && !state.speech.empty()) {
    const double into = state.time - state.speech_start;
    auto after = std::upper_bound(state.speech.begin(), state.speech.end(), into,
                                  [](double at, const MouthShape& s) { return at < s.t; });
    value[library.mouth] = after == state.speech.begin() ? 0.0f : std::prev(after)->open;
    driven[library.mouth] = 1;
  }
  for (std::uint32_t g = 0; g < library.groups.size(); ++g) {
    const LibraryGroup& group = library.groups[g];
    std::span<const std::uint32_t> dofs(library.touched.data() + group.dof_first, group.dof_count);
    for (std::uint32_t d : dofs) sum[d] = weight_sum[d] = 0;
    const std::uint32_t last = state.showing_first[g + 1];
    for (std::uint32_t i = state.showing_first[g]; i < last; ++i) {
      const std::uint32_t m = state.showing[i];
      // `weighted by`: the selection weight scaled by the action's own program; what
      // Body::weight, the trace and plots report from here on.
      const float w = state.actions[m].weight *= weight_factor(library, state, m, properties);
      sample_action(library, state, m, properties, [&](std::uint32_t dof, float sample) {
        sum[dof] += w * sample;
        weight_sum[dof] += w;
        driven[dof] = 1;
      });
    }
    // A group that turns the joints of an IK chain obscures the positional DOFs behind it on
    // that chain, by the weight it turns them with: a head scratch in front of a reach wins.
    const ChainCover* covers = library.chain_covers.data() + group.cover_first;
    for (std::uint32_t i = 0; i < group.cover_count;) {
      const std::uint32_t entry = covers[i].entry;
      float w = 0;
      for (; i < group.cover_count && covers[i].entry == entry; ++i) {
        w = std::max(w, std::min(1.0f, weight_sum[covers[i].dof]));
      }
      if (w <= 0) continue;
      const std::size_t base = rig::position_dof(library.ik[entry].part);
      for (std::size_t axis = base; axis < base + 3; ++axis) {
        value[axis] *= 1 - w;
        coverage[axis] *= 1 - w;
      }
    }
    composite_layer(dofs, sum, weight_sum, value, coverage);
  }
}

}  // namespace improv::anim
