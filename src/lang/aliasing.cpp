#include "lang/aliasing.h"

#include <fmt/format.h>

#include <cmath>

namespace improv::lang {

double noise_swings_per_second(const Action& action, std::uint32_t octave) {
  return std::ldexp(1.0, static_cast<int>(octave)) * (action.tempo > 0 ? action.tempo : 1.0);
}

void warn_signals_faster_than_steps(const Scene& scene, double rate, Diagnostics& diagnostics) {
  const double shown = rate / 2;
  for (const Action& action : scene.actions) {
    for (const Channel& channel : action.channels) {
      if (channel.high == channel.low) continue;  // a constant: nothing moves
      std::uint32_t fastest = 0;
      bool noisy = false;
      for (const Instruction& instruction : channel.interpolant.code) {
        if (instruction.op != Op::noise) continue;
        fastest = noisy ? std::max(fastest, instruction.index) : instruction.index;
        noisy = true;
      }
      if (!noisy) continue;
      const double swings = noise_swings_per_second(action, fastest);
      if (swings <= shown) continue;
      // The fastest octave that does show: 2^k · (tempo or 1) ≤ rate / 2.
      int slowest_fine = static_cast<int>(
          std::floor(std::log2(shown / noise_swings_per_second(action, 0)) + 1e-9));
      std::string instead =
          slowest_fine >= 0 ? fmt::format("use N{} or lower, or ", slowest_fine) : "";
      diagnostics.warning(
          channel.pos,
          fmt::format(
              "N{} swings about {:g} times a second, more than half the step rate ({:g} "
              "at {:g} steps a second), so it shows as jitter; {}a step rate of {:g} or more",
              fastest, swings, shown, rate, instead, 2 * swings));
    }
  }
}

}  // namespace improv::lang
