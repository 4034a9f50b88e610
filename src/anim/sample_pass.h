#pragma once
// The second pass of a body's step: the noise every showing action reads, gathered in one batch
// (signal::interpolant_gather, each action's octaves at its clock with its instance's seed).
// Then each showing action's channels — low + span · interpolant — are sampled by
// sample_action as the composite pass (composite_pass.h) sums them (an imported action's curves
// and slerped part rotations read at its clock, with the lines layered over them added): inline and
// handed over one by one, so the values never go through a buffer between the two. Interpolants
// read the actor's properties through `properties`. No allocation, no lookup by name.

#include <array>
#include <bit>
#include <cstdint>

#include "anim/action_library.h"
#include "anim/body.h"
#include "anim/body_state.h"
#include "signal/interpolant.h"

namespace improv::anim {

// Gathers the noise of every action the clock pass found showing; clears BodyState::fault.
void sample_pass(const ActionLibrary& library, BodyState& state);

// The noise showing action `slot` reads (after sample_pass), by octave; the octaves it does not
// read are left as they are.
inline void unpack_noise(const ActionLibrary& library, const BodyState& state, std::uint32_t slot,
                         float* noise) {
  const float* gathered = state.gather_out.data() + state.actions[slot].noise_first;
  for (std::uint16_t bits = library.actions[slot].octaves; bits != 0; bits &= bits - 1) {
    noise[std::countr_zero(bits)] = *gathered++;
  }
}

// Reads the properties `program` reads into BodyState::property_values, in its order.
inline void read_properties(const lang::Program& program, PropertyReader properties,
                            double* values) {
  for (std::size_t k = 0; k < program.properties.size(); ++k) {
    values[k] = properties.read ? properties.read(properties.context, program.properties[k]) : 0;
  }
}

// How much of its selection weight showing action `slot` shows (after sample_pass): its
// `weighted by` program at the action's clock, clamped to [0, 1] (NaN as 0); 1 when it has none.
inline float weight_factor(const ActionLibrary& library, BodyState& state, std::uint32_t slot,
                           PropertyReader properties) {
  const LibraryAction& def = library.actions[slot];
  if (!def.weight) return 1;
  float noise[signal::kOctaveCount] = {};
  unpack_noise(library, state, slot, noise);
  read_properties(*def.weight, properties, state.property_values.data());
  const signal::InterpolantInputs inputs{state.actions[slot].local_time, noise,
                                         state.property_values.data()};
  const double v = signal::evaluate_interpolant(*def.weight, inputs, &state.fault);
  return v > 0 ? (v < 1 ? static_cast<float>(v) : 1.0f) : 0.0f;
}

// Samples the channels of showing action `slot` (after sample_pass) in the library's order,
// calling use(dof, value) for each. An interpolant that divides by zero notes where in
// BodyState::fault.
template <typename Use>
inline void sample_action(const ActionLibrary& library, BodyState& state, std::uint32_t slot,
                          PropertyReader properties, Use&& use) {
  const LibraryAction& def = library.actions[slot];
  const ActionState& action = state.actions[slot];
  float noise[signal::kOctaveCount] = {};  // the octaves it does not read stay 0
  unpack_noise(library, state, slot, noise);
  double* const property_values = state.property_values.data();
  const signal::InterpolantInputs inputs{action.local_time, noise, property_values};
  const CompiledChannel* const end =
      library.channels.data() + def.channel_first + def.channel_count;
  float carried = 0;  // the channels before this one that it adds to (CompiledChannel::adds)
  // An imported part's three angles come from one slerp: sampled at its pitch channel, read by
  // all three.
  std::uint32_t turned = kNone;
  std::array<float, 3> turned_angles{};
  // Where the action's clock falls among the frames, found once for the tracks of one clip
  // (which share their frame count, rate and looping) rather than once a track.
  motion::FramePosition at;
  std::size_t at_frames = 0;
  double at_rate = 0;
  bool at_loops = false;
  auto locate = [&](std::size_t frames, double rate, bool loops) -> const motion::FramePosition& {
    if (frames != at_frames || rate != at_rate || loops != at_loops) {
      at = motion::frame_position(frames, rate, loops, action.local_time);
      at_frames = frames, at_rate = rate, at_loops = loops;
    }
    return at;
  };
  for (const CompiledChannel* channel = end - def.channel_count; channel != end; ++channel) {
    float v = channel->constant;
    if (channel->source == CompiledChannel::Source::noise) {
      v = noise[channel->octave];
    } else if (channel->source == CompiledChannel::Source::curve) {
      const motion::Curve& curve = library.curves[channel->curve];
      v = curve.values.empty()
              ? 0
              : curve.sample_at(locate(curve.values.size(), curve.frames_per_second, curve.loops));
    } else if (channel->source == CompiledChannel::Source::rotation) {
      if (channel->curve != turned) {
        turned = channel->curve;
        const rig::RotationCurve& rotation = library.rotations[turned];
        turned_angles =
            rotation.keys.empty()
                ? std::array<float, 3>{0, 0, 0}
                : rotation.sample_at(
                      locate(rotation.keys.size(), rotation.frames_per_second, rotation.loops));
      }
      v = turned_angles[channel->axis];
    } else if (channel->source == CompiledChannel::Source::program) {
      const lang::Program& program = *channel->program;
      read_properties(program, properties, property_values);
      v = static_cast<float>(signal::evaluate_interpolant(program, inputs, &state.fault));
    }
    const float value = carried + channel->low + channel->span * v;
    if (channel + 1 != end && channel[1].adds) {
      carried = value;
      continue;
    }
    carried = 0;
    use(channel->dof, value);
  }
}

}  // namespace improv::anim
