#include "anim/selection.h"

namespace improv::anim {

namespace {

// The state machine of one body: its library and its state, and the transitions between them.
struct Machine {
  const ActionLibrary& library;
  BodyState& state;

  std::uint32_t route(std::uint32_t from, std::uint32_t to) const;
  void select(std::uint32_t group, std::uint32_t action, double t, bool has_target,
              lang::Vec3 target);
  void lead(std::uint32_t group, std::uint32_t action, double t, bool has_target,
            lang::Vec3 target);
  void finish(std::uint32_t group, double t);
  void release(std::uint32_t action, double t);
  void advance_to(double t);
};

// Action buffering (paper, "Action Buffering"): the next hop on the way from `from` to `to`.
// Leaving a buffered action goes through its buffer first; so does entering one.
std::uint32_t Machine::route(std::uint32_t from, std::uint32_t to) const {
  if (from == kNone || from == to) return to;
  std::uint32_t out = library.actions[from].buffer;
  if (out != kNone && to != out) return out;
  std::uint32_t in = library.actions[to].buffer;
  if (in != kNone && from != in) return in;
  return to;
}

void Machine::select(std::uint32_t g, std::uint32_t a, double t, bool has_target,
                     lang::Vec3 target) {
  GroupState& group = state.groups[g];
  group.pending = kNone;
  group.pending_time = kNever;
  // Buffers that buffer each other could route for ever; past as many hops as the group has
  // members, go straight to the target.
  std::uint32_t next = group.hops > library.groups[g].member_count ? a : route(group.leader, a);
  if (next != a) {
    group.pending = a;
    group.pending_has_target = has_target;
    group.pending_target = target;
    lead(g, next, t, false, {});
    // Go on once the buffer is fully in.
    group.pending_time = t + library.actions[next].transition;
    return;
  }
  lead(g, a, t, has_target, target);
}

void Machine::lead(std::uint32_t g, std::uint32_t a, double t, bool has_target, lang::Vec3 target) {
  const LibraryGroup& group_def = library.groups[g];
  const LibraryAction& def = library.actions[a];
  GroupState& group = state.groups[g];
  ActionState& action = state.actions[a];
  RootMotion& motion = state.motion;
  const double seconds = def.transition;
  std::uint32_t previous = group.leader;
  if (previous != kNone && previous != a && library.actions[previous].ends()) {
    state.actions[previous].done = true;  // replaced before it finished: it has stopped
    ++state.done_count;
  }
  if (motion.traveller != kNone && library.actions[motion.traveller].group == g) {
    motion.stop_travelling(t);
  }
  if (motion.carrier != kNone && library.actions[motion.carrier].group == g &&
      motion.carrier != a) {
    motion.stop_carrying(t);
  }
  if (motion.turner != kNone && library.actions[motion.turner].group == g && motion.turner != a) {
    motion.stop_turning(t);
  }
  // A fresh instance only when the action is not showing at all: one that still shows (the
  // leader selected again, or one fading out and selected back) goes on, so no DOF jumps.
  if (action.curve.at(t) <= 0) {
    action.instance_start = t;
    action.instance = state.instances;
    action.seed = signal::seed_for(state.seed, state.instances++);
  }
  if (def.tempo > 0) {
    bool running = false;  // the clock is counting a rhythm that shows: keep its phase
    for (std::uint32_t i = 0; i < group_def.member_count; ++i) {
      std::uint32_t m = library.members[group_def.member_first + i];
      if (library.actions[m].tempo > 0 && state.actions[m].curve.at(t) > 0) running = true;
    }
    if (running) {
      group.clock.retarget(t, def.tempo, seconds);
    } else {
      group.clock.restart(t, def.tempo);
    }
  }
  for (std::uint32_t i = 0; i < group_def.member_count; ++i) {
    const std::uint32_t m = library.members[group_def.member_first + i];
    ActionState& member = state.actions[m];
    member.curve = retarget(member.curve, t, m == a ? 1.0 : 0.0, seconds);
    group.retargeted(member.curve);
  }
  group.leader = a;
  action.done = false;
  group.end_time = def.lasts >= 0 ? t + def.lasts : kNever;
  // An imported action's root travel carries the actor from now (selected again while it
  // carries, it goes on).
  if (def.travel != kNone && motion.carrier != a) {
    motion.carry(a, t, library.travels[def.travel], action.instance_start,
                 def.tempo > 0 ? &group.clock : nullptr, seconds);
  }
  if ((def.moves || def.turns) && has_target && motion.steered.moving()) motion.settle(t);
  if (def.moves) {
    if (has_target) {
      motion.walk(a, t, target, def.speed, seconds);
      if (def.lasts < 0) group.end_time = motion.travel.arrival;
    } else if (def.lasts < 0) {
      group.end_time = t;  // nowhere to go: done at once
    }
  }
  if (def.turns) {
    if (has_target) {
      motion.turn_to(a, t, target, def.lasts);
      if (def.lasts < 0) group.end_time = motion.turn.end();
    } else if (def.lasts < 0) {
      group.end_time = t;
    }
  }
}

// The leader ended by itself: it is done, and its group returns to rest (an implicit group,
// which has none, fades it out).
void Machine::finish(std::uint32_t g, double t) {
  GroupState& group = state.groups[g];
  const std::uint32_t rest = library.groups[g].rest;
  group.end_time = kNever;
  if (group.leader == kNone) return;
  ActionState& action = state.actions[group.leader];
  action.done = true;
  ++state.done_count;
  state.motion.let_go(group.leader, t);  // a turn that ends has reached its heading
  if (rest != kNone && rest != group.leader) {
    group.hops = 0;
    select(g, rest, t, false, {});
  } else if (rest == kNone) {
    action.curve = retarget(action.curve, t, 0.0, library.actions[group.leader].transition);
    group.retargeted(action.curve);
    group.leader = kNone;
  }
}

// A release of the leader of a group without a rest action: it fades out, as at the end of
// `for N seconds`; anywhere else it changes nothing (the mind selects the rest action instead).
void Machine::release(std::uint32_t a, double t) {
  GroupState& group = state.groups[library.actions[a].group];
  if (library.groups[library.actions[a].group].rest != kNone || group.leader != a) return;
  ActionState& action = state.actions[a];
  state.motion.let_go(a, t);
  group.end_time = kNever;
  action.curve = retarget(action.curve, t, 0.0, library.actions[a].transition);
  group.retargeted(action.curve);
  group.leader = kNone;
}

void Machine::advance_to(double t) {
  for (;;) {
    std::uint32_t which = kNone;
    bool is_end = false;
    double when = kNever;
    for (std::uint32_t g = 0; g < state.groups.size(); ++g) {
      const GroupState& group = state.groups[g];
      if (group.end_time <= t && group.end_time < when) {
        which = g, is_end = true, when = group.end_time;
      }
      if (group.pending_time <= t && group.pending_time < when) {
        which = g, is_end = false, when = group.pending_time;
      }
    }
    if (which == kNone) return;
    GroupState& group = state.groups[which];
    if (is_end) {
      finish(which, when);
    } else {
      std::uint32_t next = group.pending;
      group.pending = kNone;
      group.pending_time = kNever;
      ++group.hops;
      select(which, next, when, group.pending_has_target, group.pending_target);
    }
  }
}

}  // namespace

void start_at_rest(const ActionLibrary& library, BodyState& state) {
  for (std::uint32_t g = 0; g < library.groups.size(); ++g) {
    const std::uint32_t rest = library.groups[g].rest;
    if (rest == kNone) continue;
    GroupState& group = state.groups[g];
    ActionState& action = state.actions[rest];
    group.leader = rest;
    action.curve = constant_weight(1);
    action.instance_start = 0;
    action.instance = state.instances;
    action.seed = signal::seed_for(state.seed, state.instances++);
    if (library.actions[rest].tempo > 0) group.clock.restart(0, library.actions[rest].tempo);
  }
}

void advance_to(const ActionLibrary& library, BodyState& state, double t) {
  Machine{library, state}.advance_to(t);
}

void apply_selection(const ActionLibrary& library, BodyState& state, const SelectionEvent& event) {
  const std::uint32_t a = library.slot(event.action);
  if (a == kNone) return;  // an action of a group this actor does not use
  Machine machine{library, state};
  machine.advance_to(event.time);
  if (event.release) {
    machine.release(a, event.time);
    return;
  }
  const std::uint32_t g = library.actions[a].group;
  state.groups[g].hops = 0;
  machine.select(g, a, event.time, event.has_target, event.target);
}

void apply_steering(const ActionLibrary& library, BodyState& state, const SteeringEvent& event) {
  advance_to(library, state, event.time);
  state.motion.steer(event.time, event.speed, event.turn_rate);
}

}  // namespace improv::anim
