#pragma once
// What one body's step reads and writes, apart from its read-only ActionLibrary: each action's
// and each group's place in the selection state machine (selection.h), the root's motion, the
// passes' scratch and their outputs (per DOF and per part). The passes of a step
// (anim/body.cpp) are plain functions of (library, state).
//
// Ownership: everything lies in one arena allocated with the body, sized from its library
// once: a crowd's steps then walk each body's memory in a few runs instead of chasing dozens of
// allocations, and a step allocates nothing.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory_resource>
#include <vector>

#include "anim/action_library.h"
#include "anim/ease.h"
#include "anim/mouth.h"
#include "anim/root_motion.h"
#include "anim/tempo.h"
#include "rig/skeleton.h"
#include "signal/interpolant.h"
#include "signal/noise.h"

namespace improv::anim {

// A time that never comes: no end, no pending hop.
inline constexpr double kNever = std::numeric_limits<double>::infinity();

// One action's state, by slot (ActionLibrary::actions).
struct ActionState {
  WeightCurve curve;
  double instance_start = 0;   // stage seconds at which its instance began
  signal::NoiseSeed seed;      // its instance's noise
  std::uint64_t instance = 0;  // which of the body's instances it is (the seed is drawn from it)
  bool done = false;
  float weight = 0;               // at the last step
  double local_time = 0;          // the action's clock at the last step
  std::uint32_t noise_first = 0;  // its first N value in the step's gather
};

// One group's state (ActionLibrary::groups).
struct GroupState {
  std::uint32_t leader = kNone;
  // From this time on every member's weight is where its curve ends: the leader's 1, the
  // others' 0. Once a step has seen that (`settled`), steps visit the leader only.
  double settles = 0;
  bool settled = false;
  void retargeted(const WeightCurve& curve) {
    settles = std::max(settles, curve.start + curve.duration);
    settled = false;
  }
  double end_time = kNever;       // when the leader ends by itself (lasts, arrival, turn)
  std::uint32_t pending = kNone;  // where a buffered transition goes on to
  double pending_time = kNever;
  bool pending_has_target = false;
  lang::Vec3 pending_target;
  std::uint32_t hops = 0;  // buffers passed since the last outside selection
  TempoClock clock;        // the master clock of its rhythmic actions
};

struct BodyState {
  // Sized for `library`; `seed` decorrelates the body's noise from every other's, `location` is
  // where it stands at first.
  BodyState(const ActionLibrary& library, std::uint64_t seed, lang::Vec3 location);
  BodyState(const BodyState&) = delete;
  BodyState& operator=(const BodyState&) = delete;

  std::uint64_t seed = 0;
  std::uint64_t instances = 0;  // action instances begun: the next one's noise seed

  std::pmr::monotonic_buffer_resource arena;
  template <typename T>
  using Array = std::pmr::vector<T>;
  Array<ActionState> actions{&arena};  // by slot
  Array<GroupState> groups{&arena};    // back to front
  // The actions that show this step (weight > 0, some channel), back to front (clock pass):
  // group g's are showing[showing_first[g]] up to showing[showing_first[g + 1]].
  Array<std::uint32_t> showing{&arena};
  Array<std::uint32_t> showing_first{&arena};  // one a group, and one past the last
  std::uint32_t showing_count = 0;
  // Scratch of the sample pass: the step's noise points (signal::interpolant_gather) and one
  // program's properties.
  Array<std::uint8_t> gather_octaves{&arena};
  Array<double> gather_times{&arena};
  Array<signal::NoiseSeed> gather_seeds{&arena};
  Array<float> gather_x{&arena}, gather_y{&arena}, gather_z{&arena}, gather_out{&arena};
  Array<double> property_values{&arena};
  signal::InterpolantFault fault;  // of this step's interpolants (sample_pass)

  // Per DOF: the composite so far (value, coverage), one group's layer (sum, weight_sum), what
  // the body shows (dofs), whether any action or IK has moved it.
  Array<float> value{&arena}, coverage{&arena}, sum{&arena}, weight_sum{&arena}, dofs{&arena};
  Array<std::uint8_t> driven{&arena};
  // Per part.
  Array<rig::Mat3> local{&arena};
  Array<rig::Transform> model_space{&arena};
  Array<std::uint8_t> solved{&arena};  // its rotation came from IK this step
  Array<float> matrices{&arena};       // world matrices, 16 a part (world_pass.h)

  // A reload's ease (Body::carry_over): until eased_until, the composite eases from
  // eased_from (per DOF; NaN where the old body had no such DOF) from time eased_start on.
  Array<float> eased_from{&arena};
  double eased_start = 0, eased_until = -1;
  // The utterance being said (Body::speak): its shapes from `speech_start` (stage seconds) until
  // `speech_end`. Outside the arena: it grows only when an actor says something longer.
  std::vector<MouthShape> speech;
  double speech_start = 0, speech_end = 0;

  std::uint32_t done_count = 0;  // how often an action has become done
  double time = 0;               // of the last step
  double matrices_time = -1;     // the time `matrices` are for
  RootMotion motion;
};

}  // namespace improv::anim
