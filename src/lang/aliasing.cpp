#include "lang/aliasing.h"

#include <fmt/format.h>

#include <cmath>

namespace improv::lang {

double noise_swings_per_second(const Action& action, std::uint32_t octave) {
  return std::ldexp(1.0, static_cast<int>(octave)) * (action.tempo > 0 ? action.tempo : 1.0);
}

void warn_signals_faster_than_steps(const Scene& scene, double rate, Diagnostics& diagnostics) {
  const double shown = rate / 2;
  // `what` names the signal when it is not a part line (which the position points at).
  auto check = [&](const Action& action, const Program& program, SourcePos pos,
                   std::string_view what) {
    std::uint32_t fastest = 0;
    bool noisy = false;
    for (const Instruction& instruction : program.code) {
      if (instruction.op != Op::noise) continue;
      fastest = noisy ? std::max(fastest, instruction.index) : instruction.index;
      noisy = true;
    }
    if (!noisy) return;
    const double swings = noise_swings_per_second(action, fastest);
    if (swings <= shown) return;
    // The fastest octave that does show: 2^k · (tempo or 1) ≤ rate / 2.
    int slowest_fine =
        static_cast<int>(std::floor(std::log2(shown / noise_swings_per_second(action, 0)) + 1e-9));
    std::string instead =
        slowest_fine >= 0 ? fmt::format("use N{} or lower, or ", slowest_fine) : "";
    diagnostics.warning(
        pos, fmt::format("{}N{} swings about {:g} times a second, more than half the step rate "
                         "({:g} at {:g} steps a second), so it shows as jitter; {}a step rate of "
                         "{:g} or more",
                         what, fastest, swings, shown, rate, instead, 2 * swings));
  };
  for (const Action& action : scene.actions) {
    for (const Channel& channel : action.channels) {
      if (channel.high == channel.low) continue;  // a constant: nothing moves
      check(action, channel.interpolant, channel.pos, "");
    }
    if (action.weighted_by) check(action, *action.weighted_by, action.pos, "in its weight, ");
  }
}

}  // namespace improv::lang
