#include "anim/clock_pass.h"

namespace improv::anim {

void clock_pass(const ActionLibrary& library, BodyState& state, double t) {
  std::uint32_t* const showing_first = state.showing_first.data();
  std::uint32_t* const showing_list = state.showing.data();
  std::uint32_t showing = 0;
  for (std::uint32_t g = 0; g < library.groups.size(); ++g) {
    const LibraryGroup& group_def = library.groups[g];
    GroupState& group = state.groups[g];
    showing_first[g] = showing;
    const double phase = group_def.rhythmic ? group.clock.phase(t) : 0;
    const bool settled = group.settled;
    group.settled = t >= group.settles;  // this step sets every weight to its end
    for (std::uint32_t i = 0; i < group_def.member_count; ++i) {
      const std::uint32_t m = library.members[group_def.member_first + i];
      if (settled && m != group.leader) continue;  // its weight stays 0
      const LibraryAction& def = library.actions[m];
      ActionState& action = state.actions[m];
      action.weight = static_cast<float>(action.curve.at(t));
      if (action.weight <= 0 || def.channel_count == 0) continue;
      action.local_time = def.tempo > 0 ? phase : t - action.instance_start;
      showing_list[showing++] = m;
    }
  }
  showing_first[library.groups.size()] = showing;
  state.showing_count = showing;
}

}  // namespace improv::anim
