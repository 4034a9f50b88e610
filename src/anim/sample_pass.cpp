#include "anim/sample_pass.h"

#include <bit>
#include <span>

#include "signal/interpolant.h"

namespace improv::anim {

void sample_pass(const ActionLibrary& library, BodyState& state, PropertyReader properties) {
  const std::span<const std::uint32_t> showing(state.showing.data(), state.showing_count);
  std::size_t points = 0;
  for (std::uint32_t m : showing) {
    ActionState& action = state.actions[m];
    action.noise_first = static_cast<std::uint32_t>(points);
    for (std::uint16_t bits = library.actions[m].octaves; bits != 0; bits &= bits - 1) {
      state.gather_octaves[points] = static_cast<std::uint8_t>(std::countr_zero(bits));
      state.gather_times[points] = action.local_time;
      state.gather_seeds[points] = action.seed;
      ++points;
    }
  }
  signal::interpolant_gather(points, state.gather_octaves.data(), state.gather_times.data(),
                             state.gather_seeds.data(), state.gather_x.data(),
                             state.gather_y.data(), state.gather_z.data(), state.gather_out.data());

  state.fault = {};
  float noise[signal::kOctaveCount] = {};
  for (std::uint32_t m : showing) {
    const LibraryAction& def = library.actions[m];
    const ActionState& action = state.actions[m];
    std::uint32_t next = action.noise_first;
    for (std::uint16_t bits = def.octaves; bits != 0; bits &= bits - 1) {
      noise[std::countr_zero(bits)] = state.gather_out[next++];
    }
    signal::InterpolantInputs inputs{action.local_time, noise, state.property_values.data()};
    for (std::uint32_t c = def.channel_first; c < def.channel_first + def.channel_count; ++c) {
      const CompiledChannel& channel = library.channels[c];
      float v = channel.constant;
      if (channel.source == CompiledChannel::Source::noise) {
        v = noise[channel.octave];
      } else if (channel.source == CompiledChannel::Source::program) {
        const lang::Program& program = *channel.program;
        for (std::size_t k = 0; k < program.properties.size(); ++k) {
          state.property_values[k] =
              properties.read ? properties.read(properties.context, program.properties[k]) : 0;
        }
        v = static_cast<float>(signal::evaluate_interpolant(program, inputs, &state.fault));
      }
      state.samples[c] = channel.low + channel.span * v;
    }
  }
}

}  // namespace improv::anim
