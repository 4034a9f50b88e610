#include "anim/sample_pass.h"

namespace improv::anim {

void sample_pass(const ActionLibrary& library, BodyState& state) {
  std::uint8_t* const octaves = state.gather_octaves.data();
  double* const times = state.gather_times.data();
  signal::NoiseSeed* const seeds = state.gather_seeds.data();
  std::size_t points = 0;
  for (std::uint32_t i = 0; i < state.showing_count; ++i) {
    const std::uint32_t m = state.showing[i];
    ActionState& action = state.actions[m];
    action.noise_first = static_cast<std::uint32_t>(points);
    for (std::uint16_t bits = library.actions[m].octaves; bits != 0; bits &= bits - 1) {
      octaves[points] = static_cast<std::uint8_t>(std::countr_zero(bits));
      times[points] = action.local_time;
      seeds[points] = action.seed;
      ++points;
    }
  }
  signal::interpolant_gather(points, octaves, times, seeds, state.gather_x.data(),
                             state.gather_y.data(), state.gather_z.data(), state.gather_out.data());
  state.fault = {};
}

}  // namespace improv::anim
