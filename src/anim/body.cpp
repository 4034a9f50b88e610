// The body of one actor: selection events → weights, clocks, channels, compositing, locomotion,
// FK and IK (paper, "ANIMATION ENGINE"). Everything a step touches is sized in the constructor.
//
// Where the paper and the issue are silent, this is what the body does:
// - An action's interpolants see t as seconds since its instance began; an action with a tempo
//   sees the beats of the group's master clock instead (its phase, tempo.h), which starts at 0
//   when a rhythmic action is selected while no other one shows.
// - Selecting an action that still shows (the leader again, or one fading out) goes on with the
//   same instance, so no DOF jumps; only its `lasts` counts anew. An action that shows no more
//   starts a fresh instance (t from 0, a new noise seed).
// - An action that ends (`lasts`, a walk that arrives, a turn that faces its target) is done at
//   that moment, and its group returns to its rest action (an implicit group, having none, fades
//   it out). One replaced before it ends is done too: it will not end any more.
// - A buffered transition goes on from the buffer once the buffer is fully in (after its own
//   transition time). Internal events like these happen at their own stage times, not at the
//   next step, so the pose never depends on the step rate.
// - dof() of a positional DOF is where the part is (actor's frame, from its rest position),
//   driven or not; of a joint IK turned, the angles IK gave it.

#include "anim/body.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <memory_resource>
#include <vector>

#include "anim/compositor.h"
#include "anim/ease.h"
#include "anim/locomotion.h"
#include "anim/tempo.h"
#include "body/ik.h"
#include "body/skeleton.h"
#include "signal/interpolant.h"
#include "signal/noise.h"

namespace improv::anim {

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
// A body's arena (Body::State::arena) starts this large: a humanoid playing a few dozen actions
// fits in it.
constexpr std::size_t kArenaBytes = 24 * 1024;
constexpr double kNever = std::numeric_limits<double>::infinity();

// One channel, resolved: value = low + span · interpolant.
struct CompiledChannel {
  enum class Source : std::uint8_t { constant, noise, program };
  std::uint32_t dof = kNone;
  float low = 0, span = 0;
  Source source = Source::constant;
  std::uint8_t octave = 0;
  float constant = 0;  // the interpolant's value, for Source::constant
  const lang::Program* program = nullptr;
};

struct ActionSlot {
  lang::Id action = lang::kNoId;
  std::uint32_t group = kNone;  // index into State::groups
  std::uint32_t channel_first = 0, channel_count = 0;
  std::uint32_t buffer = kNone;  // slot of the buffering action
  double tempo = 0;
  double transition = 0.5;  // seconds: this action's, or its group's
  double lasts = -1;
  double speed = 1.2;
  bool moves = false, turns = false;
  std::uint16_t octaves = 0;  // bit k: some channel reads N<k>
  bool ends() const { return lasts >= 0 || moves || turns; }

  // --- state
  WeightCurve curve;
  double instance_start = 0;
  signal::NoiseSeed seed;
  bool done = false;
  float weight = 0;               // at the last step
  double local_time = 0;          // the action's clock at the last step
  std::uint32_t noise_first = 0;  // its first N value in the step's gather
};

struct GroupSlot {
  std::uint32_t member_first = 0, member_count = 0;  // into State::members
  std::uint32_t dof_first = 0, dof_count = 0;        // the DOFs its actions move, State::touched
  std::uint32_t rest = kNone;                        // slot; kNone for an implicit group
  bool rhythmic = false;                             // has an action with a tempo
  // The rotational DOFs of IK chains this group moves (State::chain_covers): its rotations
  // obscure the positional DOFs behind it on those chains.
  std::uint32_t cover_first = 0, cover_count = 0;

  // --- state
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
  TempoClock clock;
};

struct IkEntry {
  std::uint32_t part = 0;
  body::IkChain chain;
};

// A rotational DOF of the chain of IK entry `entry` (State::ik).
struct ChainCover {
  std::uint32_t entry = 0;
  std::uint32_t dof = 0;
};

}  // namespace

struct Body::State {
  const lang::Scene* scene = nullptr;
  std::uint64_t seed = 0;
  std::uint64_t instances = 0;
  lang::Id model = lang::kNoId;
  // The model's skeleton, read-only: shared by the bodies of one model (Body's `like`).
  std::shared_ptr<const body::Skeleton> skeleton;
  // Everything a step reads and writes of this body lies in one arena, allocated once: a crowd's
  // steps then walk each body's memory in a few runs instead of chasing dozens of allocations.
  std::pmr::monotonic_buffer_resource arena{kArenaBytes};
  template <typename T>
  using Array = std::pmr::vector<T>;
  Array<std::uint32_t> slot_of_action{&arena};  // scene action id → slot, kNone
  Array<ActionSlot> actions{&arena};
  Array<GroupSlot> groups{&arena};  // back to front
  Array<std::uint32_t> members{&arena};
  Array<std::uint32_t> touched{&arena};
  // The channels of every action the body plays, read-only after construction: bodies of one
  // model playing the same groups share one copy (Body's `like`), so a crowd's steps find them
  // in the cache.
  std::shared_ptr<const std::vector<CompiledChannel>> channels;
  Array<IkEntry> ik{&arena};
  Array<ChainCover> chain_covers{&arena};  // by group, then by entry
  Array<double> property_values{&arena};   // scratch: one program's properties
  signal::InterpolantFault fault;          // of this step's interpolants
  // Scratch: the step's noise points (signal::interpolant_gather).
  Array<std::uint8_t> gather_octaves{&arena};
  Array<double> gather_times{&arena};
  Array<signal::NoiseSeed> gather_seeds{&arena};
  Array<float> gather_x{&arena}, gather_y{&arena}, gather_z{&arena}, gather_out{&arena};

  // Per DOF.
  Array<float> value{&arena}, coverage{&arena}, sum{&arena}, weight_sum{&arena}, dofs{&arena};
  Array<std::uint8_t> driven{&arena};
  // Per part.
  Array<body::Mat3> local{&arena};
  Array<body::Transform> model_space{&arena};
  Array<std::uint8_t> solved{&arena};  // its rotation came from IK this step
  Array<float> matrices{&arena};

  std::uint32_t done_count = 0;  // how often an action has become done
  double time = 0;
  lang::Vec3 location;  // where the actor stands when no travel moves it
  Travel travel;
  bool travelling = false;
  std::uint32_t traveller = kNone;
  Turn turn;
  std::uint32_t turner = kNone;
  Steered steered;  // the user's steering, while it moves

  lang::Vec3 location_at(double t) const {
    return travelling ? travel.position(t) : steered.moving() ? steered.position(t) : location;
  }
  double heading_at(double t) const {
    return steered.moving() ? steered.heading_at(t) : turn.heading(t);
  }
  // Ends steering and any walk or turn at time t, leaving the actor where it is then.
  void settle(double t) {
    location = location_at(t);
    double h = heading_at(t);
    turn = Turn{t, 0, h, h};
    steered = Steered{};
    travelling = false;
    traveller = kNone;
    turner = kNone;
  }

  void advance_internal(double t);
  void world_matrices();      // fills `matrices` for `time`
  double matrices_time = -1;  // the time `matrices` are for
  void select(std::uint32_t group, std::uint32_t action, double t, bool has_target,
              lang::Vec3 target);
  void lead(std::uint32_t group, std::uint32_t action, double t, bool has_target,
            lang::Vec3 target);
  void finish(std::uint32_t group, double t);
  std::uint32_t route(std::uint32_t from, std::uint32_t to) const;
};

namespace {
bool same(const std::vector<CompiledChannel>& a, const std::vector<CompiledChannel>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const CompiledChannel& x, const CompiledChannel& y) {
                      return x.dof == y.dof && x.low == y.low && x.span == y.span &&
                             x.source == y.source && x.octave == y.octave &&
                             x.constant == y.constant && x.program == y.program;
                    });
}
}  // namespace

Body::Body(const lang::Scene& scene, lang::Id actor, std::uint64_t seed, const Body* like)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.scene = &scene;
  s.seed = seed;
  const lang::Actor& who = scene.actors.at(actor);
  s.model = who.model;
  if (like && like->state_->model == who.model) {
    s.skeleton = like->state_->skeleton;
  } else {
    s.skeleton = std::make_shared<const body::Skeleton>(scene, scene.models.at(who.model));
  }
  s.location = who.position;
  const std::size_t dof_count = s.skeleton->dof_count(), part_count = s.skeleton->part_count();

  s.slot_of_action.assign(scene.actions.size(), kNone);
  std::vector<lang::Id> group_ids;
  for (lang::Id g : who.groups) {
    if (g < scene.groups.size() && scene.groups[g].kind == lang::GroupKind::actions) {
      group_ids.push_back(g);
    }
  }
  std::sort(group_ids.begin(), group_ids.end());  // scene order is back to front
  // Sized once, so that the arena holds each array in one piece.
  std::size_t members_at_most = 0;
  for (lang::Id g : group_ids) members_at_most += scene.groups[g].members.size();
  s.actions.reserve(members_at_most);
  s.members.reserve(members_at_most);
  s.groups.reserve(group_ids.size());
  s.touched.reserve(dof_count * group_ids.size());
  s.ik.reserve(part_count);
  std::vector<std::uint8_t> marked(dof_count, 0);
  std::vector<std::uint8_t> positional_part(part_count, 0);
  std::size_t max_properties = 0;
  std::size_t noise_points = 0;
  std::vector<CompiledChannel> channels;
  for (lang::Id g : group_ids) {
    const lang::Group& group = scene.groups[g];
    GroupSlot slot;
    slot.member_first = static_cast<std::uint32_t>(s.members.size());
    slot.dof_first = static_cast<std::uint32_t>(s.touched.size());
    const std::uint32_t group_index = static_cast<std::uint32_t>(s.groups.size());
    for (lang::Id a : group.members) {
      if (a >= scene.actions.size() || s.slot_of_action[a] != kNone) continue;
      const lang::Action& action = scene.actions[a];
      ActionSlot as;
      as.action = a;
      as.group = group_index;
      as.tempo = action.tempo;
      as.transition = action.transition >= 0 ? action.transition : group.transition;
      as.lasts = action.lasts;
      as.speed = action.speed;
      as.moves = action.moves_to.has_value();
      as.turns = action.turns_toward.has_value();
      as.channel_first = static_cast<std::uint32_t>(channels.size());
      for (const lang::Channel& channel : action.channels) {
        CompiledChannel c;
        c.dof = s.skeleton->find_dof(channel.part, channel.dof);
        if (c.dof == body::kNoIndex) continue;  // a part this model lacks: the resolver warns
        c.low = static_cast<float>(channel.low);
        c.span = static_cast<float>(channel.high - channel.low);
        const lang::Program& program = channel.interpolant;
        if (program.empty()) {
          c.constant = 0;
        } else if (program.code.size() == 1 && program.code[0].op == lang::Op::number) {
          c.constant = static_cast<float>(program.constants[program.code[0].index]);
        } else if (program.code.size() == 1 && program.code[0].op == lang::Op::noise) {
          c.source = CompiledChannel::Source::noise;
          c.octave = static_cast<std::uint8_t>(std::min<std::uint32_t>(program.code[0].index, 9));
        } else {
          c.source = CompiledChannel::Source::program;
          c.program = &program;
          max_properties = std::max(max_properties, program.properties.size());
        }
        if (c.span == 0 && c.source != CompiledChannel::Source::constant) {
          c.source = CompiledChannel::Source::constant;  // a constant angle needs no signal
        }
        if (c.source != CompiledChannel::Source::constant) {
          for (const lang::Instruction& instruction : program.code) {
            if (instruction.op == lang::Op::noise) {
              as.octaves |=
                  static_cast<std::uint16_t>(1u << std::min<std::uint32_t>(instruction.index, 9));
            }
          }
        }
        if (!marked[c.dof]) {
          marked[c.dof] = 1;
          s.touched.push_back(c.dof);
        }
        std::uint32_t kind = c.dof % body::kDofsPerPart;
        if (c.dof < body::kDofsPerPart * part_count && kind >= 3) {
          positional_part[c.dof / body::kDofsPerPart] = 1;
        }
        channels.push_back(c);
      }
      as.channel_count = static_cast<std::uint32_t>(channels.size()) - as.channel_first;
      noise_points += static_cast<std::size_t>(std::popcount(as.octaves));
      if (as.tempo > 0) slot.rhythmic = true;
      s.slot_of_action[a] = static_cast<std::uint32_t>(s.actions.size());
      s.members.push_back(static_cast<std::uint32_t>(s.actions.size()));
      s.actions.push_back(as);
    }
    for (std::uint32_t i = slot.dof_first; i < s.touched.size(); ++i) marked[s.touched[i]] = 0;
    slot.member_count = static_cast<std::uint32_t>(s.members.size()) - slot.member_first;
    slot.dof_count = static_cast<std::uint32_t>(s.touched.size()) - slot.dof_first;
    if (!group.implicit && slot.member_count > 0) slot.rest = s.members[slot.member_first];
    s.groups.push_back(slot);
  }
  if (like && like->state_->channels && same(*like->state_->channels, channels)) {
    s.channels = like->state_->channels;
  } else {
    s.channels = std::make_shared<const std::vector<CompiledChannel>>(std::move(channels));
  }
  for (ActionSlot& as : s.actions) {
    lang::Id buffer = scene.actions[as.action].buffer;
    if (buffer != lang::kNoId && buffer < s.slot_of_action.size()) {
      std::uint32_t b = s.slot_of_action[buffer];
      if (b != kNone && s.actions[b].group == as.group) as.buffer = b;
    }
  }
  // A group starts in its rest action, fully weighted ("The first member is the rest action").
  for (GroupSlot& group : s.groups) {
    if (group.rest == kNone) continue;
    ActionSlot& rest = s.actions[group.rest];
    group.leader = group.rest;
    rest.curve = constant_weight(1);
    rest.instance_start = 0;
    rest.seed = signal::seed_for(seed, s.instances++);
    if (rest.tempo > 0) group.clock.restart(0, rest.tempo);
  }

  for (std::uint32_t p = 1; p < part_count; ++p) {
    if (positional_part[p]) s.ik.push_back({p, body::make_chain(*s.skeleton, p)});
  }
  for (GroupSlot& group : s.groups) {
    group.cover_first = static_cast<std::uint32_t>(s.chain_covers.size());
    for (std::uint32_t i = group.dof_first; i < group.dof_first + group.dof_count; ++i) {
      marked[s.touched[i]] = 1;
    }
    for (std::uint32_t e = 0; e < s.ik.size(); ++e) {
      const body::IkChain& chain = s.ik[e].chain;
      for (std::uint32_t j = 0; j < chain.joint_count; ++j) {
        for (std::uint32_t k = 0; k < 3; ++k) {
          std::uint32_t d = chain.joints[j] * body::kDofsPerPart + k;
          if (marked[d]) s.chain_covers.push_back({e, d});
        }
      }
    }
    for (std::uint32_t i = group.dof_first; i < group.dof_first + group.dof_count; ++i) {
      marked[s.touched[i]] = 0;
    }
    group.cover_count = static_cast<std::uint32_t>(s.chain_covers.size()) - group.cover_first;
  }
  s.gather_octaves.assign(std::max<std::size_t>(noise_points, 1), 0);
  s.gather_times.assign(s.gather_octaves.size(), 0.0);
  s.gather_seeds.assign(s.gather_octaves.size(), signal::NoiseSeed{});
  for (auto* scratch : {&s.gather_x, &s.gather_y, &s.gather_z, &s.gather_out}) {
    scratch->assign(s.gather_octaves.size(), 0.0f);
  }
  s.property_values.assign(std::max<std::size_t>(max_properties, 1), 0.0);
  s.value.assign(dof_count, 0);
  s.coverage.assign(dof_count, 0);
  s.sum.assign(dof_count, 0);
  s.weight_sum.assign(dof_count, 0);
  s.dofs.assign(dof_count, 0);
  s.driven.assign(dof_count, 0);
  s.local.assign(part_count, body::Mat3{});
  s.model_space.assign(part_count, body::Transform{});
  s.solved.assign(part_count, 0);
  s.matrices.assign(16 * part_count, 0);
  s.turn = Turn{0, 0, 0, 0};
  step(0, {});
}

Body::~Body() = default;
Body::Body(Body&&) noexcept = default;
Body& Body::operator=(Body&&) noexcept = default;

// --- selection: the groups' finite state machines ------------------------------------------

// Action buffering (paper, "Action Buffering"): the next hop on the way from `from` to `to`.
// Leaving a buffered action goes through its buffer first; so does entering one.
std::uint32_t Body::State::route(std::uint32_t from, std::uint32_t to) const {
  if (from == kNone || from == to) return to;
  std::uint32_t out = actions[from].buffer;
  if (out != kNone && to != out) return out;
  std::uint32_t in = actions[to].buffer;
  if (in != kNone && from != in) return in;
  return to;
}

void Body::State::select(std::uint32_t g, std::uint32_t a, double t, bool has_target,
                         lang::Vec3 target) {
  GroupSlot& group = groups[g];
  group.pending = kNone;
  group.pending_time = kNever;
  // Buffers that buffer each other could route for ever; past as many hops as the group has
  // members, go straight to the target.
  std::uint32_t next = group.hops > group.member_count ? a : route(group.leader, a);
  if (next != a) {
    group.pending = a;
    group.pending_has_target = has_target;
    group.pending_target = target;
    lead(g, next, t, false, {});
    // Go on once the buffer is fully in.
    group.pending_time = t + actions[next].transition;
    return;
  }
  lead(g, a, t, has_target, target);
}

void Body::State::lead(std::uint32_t g, std::uint32_t a, double t, bool has_target,
                       lang::Vec3 target) {
  GroupSlot& group = groups[g];
  ActionSlot& action = actions[a];
  const double seconds = action.transition;
  std::uint32_t previous = group.leader;
  if (previous != kNone && previous != a) {
    ActionSlot& old = actions[previous];
    if (old.ends()) {
      old.done = true;  // replaced before it finished: it has stopped
      ++done_count;
    }
  }
  if (traveller != kNone && actions[traveller].group == g) {
    location = location_at(t);
    travelling = false;
    traveller = kNone;
  }
  if (turner != kNone && actions[turner].group == g && turner != a) {
    double h = heading_at(t);
    turn = Turn{t, 0, h, h};
    turner = kNone;
  }
  // A fresh instance only when the action is not showing at all: one that still shows (the
  // leader selected again, or one fading out and selected back) goes on, so no DOF jumps.
  if (action.curve.at(t) <= 0) {
    action.instance_start = t;
    action.seed = signal::seed_for(seed, instances++);
  }
  if (action.tempo > 0) {
    bool running = false;  // the clock is counting a rhythm that shows: keep its phase
    for (std::uint32_t i = 0; i < group.member_count; ++i) {
      std::uint32_t m = members[group.member_first + i];
      if (actions[m].tempo > 0 && actions[m].curve.at(t) > 0) running = true;
    }
    if (running) {
      group.clock.retarget(t, action.tempo, seconds);
    } else {
      group.clock.restart(t, action.tempo);
    }
  }
  for (std::uint32_t i = 0; i < group.member_count; ++i) {
    ActionSlot& member = actions[members[group.member_first + i]];
    member.curve = retarget(member.curve, t, &member == &action ? 1.0 : 0.0, seconds);
    group.retargeted(member.curve);
  }
  group.leader = a;
  action.done = false;
  group.end_time = action.lasts >= 0 ? t + action.lasts : kNever;
  if ((action.moves || action.turns) && has_target && steered.moving()) settle(t);
  if (action.moves) {
    if (has_target) {
      lang::Vec3 here = location_at(t);
      travel = travel_to(t, here, target, action.speed, seconds);
      travelling = true;
      traveller = a;
      turn = turn_toward(t, heading_at(t), here, target, -1);
      if (action.lasts < 0) group.end_time = travel.arrival;
    } else if (action.lasts < 0) {
      group.end_time = t;  // nowhere to go: done at once
    }
  }
  if (action.turns) {
    if (has_target) {
      turn = turn_toward(t, heading_at(t), location_at(t), target, action.lasts);
      turner = a;
      if (action.lasts < 0) group.end_time = turn.end();
    } else if (action.lasts < 0) {
      group.end_time = t;
    }
  }
}

// The leader ended by itself: it is done, and its group returns to rest (an implicit group,
// which has none, fades it out).
void Body::State::finish(std::uint32_t g, double t) {
  GroupSlot& group = groups[g];
  group.end_time = kNever;
  if (group.leader == kNone) return;
  ActionSlot& action = actions[group.leader];
  action.done = true;
  ++done_count;
  if (traveller == group.leader) {
    location = location_at(t);
    travelling = false;
    traveller = kNone;
  }
  if (turner == group.leader) turner = kNone;  // the turn has reached its heading
  if (group.rest != kNone && group.rest != group.leader) {
    group.hops = 0;
    select(g, group.rest, t, false, {});
  } else if (group.rest == kNone) {
    action.curve = retarget(action.curve, t, 0.0, action.transition);
    group.retargeted(action.curve);
    group.leader = kNone;
  }
}

// Internal events (an action's end, a buffer's continuation) happen at their own times, in
// order, whatever the step times are.
void Body::State::advance_internal(double t) {
  for (;;) {
    std::uint32_t which = kNone;
    bool is_end = false;
    double when = kNever;
    for (std::uint32_t g = 0; g < groups.size(); ++g) {
      if (groups[g].end_time <= t && groups[g].end_time < when) {
        which = g, is_end = true, when = groups[g].end_time;
      }
      if (groups[g].pending_time <= t && groups[g].pending_time < when) {
        which = g, is_end = false, when = groups[g].pending_time;
      }
    }
    if (which == kNone) return;
    GroupSlot& group = groups[which];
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

void Body::apply(const SteeringEvent& event) {
  State& s = *state_;
  s.advance_internal(event.time);
  s.settle(event.time);
  s.steered = Steered{event.time, s.location, s.turn.to, event.speed, event.turning};
}

void Body::apply(const SelectionEvent& event) {
  State& s = *state_;
  if (event.action >= s.slot_of_action.size()) return;
  std::uint32_t a = s.slot_of_action[event.action];
  if (a == kNone) return;  // an action of a group this actor does not use
  s.advance_internal(event.time);
  if (event.release) {
    GroupSlot& group = s.groups[s.actions[a].group];
    if (group.rest != kNone || group.leader != a) return;
    ActionSlot& action = s.actions[a];
    if (s.traveller == a) {
      s.location = s.location_at(event.time);
      s.travelling = false;
      s.traveller = kNone;
    }
    if (s.turner == a) s.turner = kNone;
    group.end_time = kNever;
    action.curve = retarget(action.curve, event.time, 0.0, action.transition);
    group.retargeted(action.curve);
    group.leader = kNone;
    return;
  }
  s.groups[s.actions[a].group].hops = 0;
  s.select(s.actions[a].group, a, event.time, event.has_target, event.target);
}

// --- the step ----------------------------------------------------------------------------------

void Body::prefetch(int stage) const {
  const State& s = *state_;
  auto lines = [](const void* data, std::size_t bytes) {
    const char* p = static_cast<const char*>(data);
    for (std::size_t at = 0; at < bytes; at += 64) __builtin_prefetch(p + at);
  };
  if (stage >= 2) {
    lines(&s, sizeof(State));
  } else if (stage == 1) {
    lines(s.groups.data(), s.groups.size() * sizeof(GroupSlot));
    lines(s.members.data(), s.members.size() * sizeof(std::uint32_t));
  } else {
    for (const GroupSlot& group : s.groups) {
      if (group.leader != kNone) lines(&s.actions[group.leader], sizeof(ActionSlot));
    }
  }
}

void Body::step(double t, PropertyReader properties) {
  State& s = *state_;
  s.advance_internal(t);
  s.time = t;
  s.fault = {};
  std::fill(s.value.begin(), s.value.end(), 0.0f);
  std::fill(s.coverage.begin(), s.coverage.end(), 0.0f);
  // 1. Weights and clocks of every action, and the noise points the showing ones read.
  std::size_t points = 0;
  for (GroupSlot& group : s.groups) {
    double phase = group.rhythmic ? group.clock.phase(t) : 0;
    const bool settled = group.settled;
    group.settled = t >= group.settles;  // this step sets every weight to its end
    for (std::uint32_t i = 0; i < group.member_count; ++i) {
      const std::uint32_t m = s.members[group.member_first + i];
      if (settled && m != group.leader) continue;  // its weight stays 0
      ActionSlot& action = s.actions[m];
      action.weight = static_cast<float>(action.curve.at(t));
      if (action.weight <= 0 || action.channel_count == 0) continue;
      // The action's clock: seconds since its instance began, or the beats of the master
      // clock when it has a tempo (tempo.h).
      action.local_time = action.tempo > 0 ? phase : t - action.instance_start;
      action.noise_first = static_cast<std::uint32_t>(points);
      for (std::uint16_t bits = action.octaves; bits != 0; bits &= bits - 1) {
        s.gather_octaves[points] = static_cast<std::uint8_t>(std::countr_zero(bits));
        s.gather_times[points] = action.local_time;
        s.gather_seeds[points] = action.seed;
        ++points;
      }
    }
  }
  signal::interpolant_gather(points, s.gather_octaves.data(), s.gather_times.data(),
                             s.gather_seeds.data(), s.gather_x.data(), s.gather_y.data(),
                             s.gather_z.data(), s.gather_out.data());

  // 2. Channels, each group's weighted sum, composited back to front.
  float noise[signal::kOctaveCount] = {};
  const CompiledChannel* channel_table = s.channels->data();
  for (const GroupSlot& group : s.groups) {
    std::span<const std::uint32_t> dofs(s.touched.data() + group.dof_first, group.dof_count);
    for (std::uint32_t d : dofs) s.sum[d] = s.weight_sum[d] = 0;
    for (std::uint32_t i = 0; i < group.member_count; ++i) {
      const std::uint32_t m = s.members[group.member_first + i];
      if (group.settled && m != group.leader) continue;  // weighs 0
      const ActionSlot& action = s.actions[m];
      const float w = action.weight;
      if (w <= 0 || action.channel_count == 0) continue;
      std::uint32_t next = action.noise_first;
      for (std::uint16_t bits = action.octaves; bits != 0; bits &= bits - 1) {
        noise[std::countr_zero(bits)] = s.gather_out[next++];
      }
      signal::InterpolantInputs inputs{action.local_time, noise, s.property_values.data()};
      for (std::uint32_t c = 0; c < action.channel_count; ++c) {
        const CompiledChannel& channel = channel_table[action.channel_first + c];
        float v = channel.constant;
        if (channel.source == CompiledChannel::Source::noise) {
          v = noise[channel.octave];
        } else if (channel.source == CompiledChannel::Source::program) {
          const lang::Program& program = *channel.program;
          for (std::size_t k = 0; k < program.properties.size(); ++k) {
            s.property_values[k] =
                properties.read ? properties.read(properties.context, program.properties[k]) : 0;
          }
          v = static_cast<float>(signal::evaluate_interpolant(program, inputs, &s.fault));
        }
        s.sum[channel.dof] += w * (channel.low + channel.span * v);
        s.weight_sum[channel.dof] += w;
        s.driven[channel.dof] = 1;
      }
    }
    // A group that turns the joints of an IK chain obscures the positional DOFs behind it on
    // that chain, by the weight it turns them with: a head scratch in front of a reach wins.
    for (std::uint32_t i = 0; i < group.cover_count;) {
      const std::uint32_t entry = s.chain_covers[group.cover_first + i].entry;
      float w = 0;
      for (; i < group.cover_count && s.chain_covers[group.cover_first + i].entry == entry; ++i) {
        w = std::max(w, std::min(1.0f, s.weight_sum[s.chain_covers[group.cover_first + i].dof]));
      }
      if (w <= 0) continue;
      const std::size_t base = body::kDofsPerPart * s.ik[entry].part + 3;
      for (std::size_t axis = base; axis < base + 3; ++axis) {
        s.value[axis] *= 1 - w;
        s.coverage[axis] *= 1 - w;
      }
    }
    composite_layer(dofs, s.sum.data(), s.weight_sum.data(), s.value.data(), s.coverage.data());
  }

  // Rotations, then the root's position, then forward kinematics of the rotational pose.
  const std::size_t parts = s.skeleton->part_count();
  for (std::size_t p = 0; p < parts; ++p) {
    const float* angles = &s.value[body::kDofsPerPart * p];
    s.local[p] =
        body::rotation_from_angles(s.skeleton->pitch_sign(p) * angles[0], angles[1], angles[2]);
    s.solved[p] = 0;
  }
  if (parts > 0) {
    // The composite of the root's positions is an offset from its rest position (skeleton.h).
    body::Vec3f rest = s.skeleton->rest_offset(0);
    const float* root = &s.value[3];
    body::forward_kinematics(*s.skeleton, s.local, rest + body::Vec3f{root[0], root[1], root[2]},
                             s.model_space);
  }
  // Positional DOFs over rotational ones: what is behind a positional DOF is where the
  // rotations put the part, so at coverage 0 IK has nothing to do and at coverage 1 it reaches
  // the target; in between the target slides continuously (compositor.h).
  for (const IkEntry& entry : s.ik) {
    std::size_t base = body::kDofsPerPart * entry.part + 3;
    const float* cover = &s.coverage[base];
    if (cover[0] <= 0 && cover[1] <= 0 && cover[2] <= 0) continue;
    // The composite `v` holds coverage-weighted offsets from the rest position; what it does
    // not cover is where the rotations put the part (`now`).
    body::Vec3f now = s.model_space[entry.part].translation;
    body::Vec3f rest = s.skeleton->rest_position(entry.part);
    const float* v = &s.value[base];
    body::Vec3f target{v[0] + cover[0] * rest.x + (1 - cover[0]) * now.x,
                       v[1] + cover[1] * rest.y + (1 - cover[1]) * now.y,
                       v[2] + cover[2] * rest.z + (1 - cover[2]) * now.z};
    const bool fixed[3] = {cover[0] > 0, cover[1] > 0, cover[2] > 0};
    target = body::reachable_target(entry.chain, s.model_space, target, fixed);
    body::solve_ik(*s.skeleton, entry.chain, target, s.local, s.model_space);
    for (std::uint32_t j = 0; j < entry.chain.joint_count; ++j) {
      const std::uint32_t joint = entry.chain.joints[j];
      s.solved[joint] = 1;
      // IK turned these joints: their angles are part of the pose now (the trace shows them).
      for (std::uint32_t k = 0; k < 3; ++k) s.driven[body::kDofsPerPart * joint + k] = 1;
    }
  }

  // What the body shows: angles (from IK where it turned a joint), positions, deformations.
  for (std::size_t p = 0; p < parts; ++p) {
    float* out = &s.dofs[body::kDofsPerPart * p];
    const float* in = &s.value[body::kDofsPerPart * p];
    if (s.solved[p]) {
      auto angles = body::angles_from_rotation(s.local[p]);
      out[0] = s.skeleton->pitch_sign(p) * angles[0], out[1] = angles[1], out[2] = angles[2];
    } else {
      out[0] = in[0], out[1] = in[1], out[2] = in[2];
    }
    body::Vec3f position = s.model_space[p].translation - s.skeleton->rest_position(p);
    out[3] = position.x, out[4] = position.y, out[5] = position.z;
  }
  for (std::size_t d = body::kDofsPerPart * parts; d < s.dofs.size(); ++d) s.dofs[d] = s.value[d];

  // World matrices are for viewers: computed when asked for (part_matrices), not every step.
  s.matrices_time = -1;
}

void Body::State::world_matrices() {
  State& s = *this;
  const double t = s.time;
  const std::size_t parts = s.skeleton->part_count();
  // The actor's frame in the world: its ground position, turned by its heading about +y. Ry
  // has four non-trivial entries, so each part costs 16 multiplications, not 36.
  lang::Vec3 where = s.location_at(t);
  double heading = s.heading_at(t);
  const float sh = static_cast<float>(std::sin(heading)),
              ch = static_cast<float>(std::cos(heading));
  const float wx = static_cast<float>(where.x), wy = static_cast<float>(where.y),
              wz = static_cast<float>(where.z);
  for (std::size_t p = 0; p < parts; ++p) {
    const auto& m = s.model_space[p].rotation.m;
    const body::Vec3f& x = s.model_space[p].translation;
    float* out = &s.matrices[16 * p];  // column-major
    for (int column = 0; column < 3; ++column) {
      const float top = m[column], middle = m[3 + column], bottom = m[6 + column];
      out[4 * column + 0] = ch * top + sh * bottom;
      out[4 * column + 1] = middle;
      out[4 * column + 2] = ch * bottom - sh * top;
      out[4 * column + 3] = 0;
    }
    out[12] = ch * x.x + sh * x.z + wx;
    out[13] = x.y + wy;
    out[14] = ch * x.z - sh * x.x + wz;
    out[15] = 1;
  }
  s.matrices_time = t;
}

// --- what the body shows -----------------------------------------------------------------------

std::size_t Body::dof_count() const { return state_->dofs.size(); }
std::string_view Body::dof_name(std::size_t index) const {
  return state_->skeleton->dof_name(index);
}
float Body::dof(std::size_t index) const { return state_->dofs[index]; }
bool Body::dof_driven(std::size_t index) const { return state_->driven[index] != 0; }

float Body::weight(lang::Id action) const {
  const State& s = *state_;
  if (action >= s.slot_of_action.size() || s.slot_of_action[action] == kNone) return 0;
  return s.actions[s.slot_of_action[action]].weight;
}

std::uint32_t Body::done_count() const { return state_->done_count; }

const SourcePos* Body::divided_by_zero() const { return state_->fault.divided_by_zero; }

bool Body::done(lang::Id action) const {
  const State& s = *state_;
  if (action >= s.slot_of_action.size() || s.slot_of_action[action] == kNone) return false;
  return s.actions[s.slot_of_action[action]].done;
}

lang::Vec3 Body::location() const { return state_->location_at(state_->time); }
double Body::heading() const { return state_->heading_at(state_->time); }

std::span<const float> Body::part_matrices() const {
  // Computed lazily, once per step: so part_matrices() may write the state's cache, and a Body
  // read from two threads at once must be read through one.
  if (state_->matrices_time != state_->time) state_->world_matrices();
  return state_->matrices;
}

}  // namespace improv::anim
