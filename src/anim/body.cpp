// The body of one actor (paper, "ANIMATION ENGINE"): the orchestration of its parts, each in a
// file of its own, as ozz-animation lays out its runtime —
//   action_library  what the actor's model and groups compile to: read-only, shared by a crowd
//   body_state      what changes: the selection state, the root's motion, the passes' buffers
//   selection       the groups' state machines: selections, releases, ends, buffered hops
// and a step made of passes, in order —
//   clock_pass      every action's weight (ease) and clock (its instance's, or the tempo's)
//   sample_pass     the noise gather; each showing action's channel values (sample_action)
//   composite_pass  each group's weighted sum of those, composited back to front per DOF
//   kinematics_pass FK of the rotations, IK over them, the DOFs the body shows
//   world_pass      (when a viewer asks) the parts' world matrices, placed by the root motion.
// Everything a step touches is sized in the constructor.

#include "anim/body.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "anim/action_library.h"
#include "anim/body_state.h"
#include "anim/clock_pass.h"
#include "anim/composite_pass.h"
#include "anim/kinematics_pass.h"
#include "anim/sample_pass.h"
#include "anim/selection.h"
#include "anim/world_pass.h"

namespace improv::anim {

struct Body::State {
  State(std::shared_ptr<const ActionLibrary> shared, std::uint64_t seed, lang::Vec3 location)
      : library(std::move(shared)), body(*library, seed, location) {}
  std::shared_ptr<const ActionLibrary> library;
  BodyState body;
};

namespace {
// The library of scene.actors[actor]: `like`'s when it fits, else a new one (which shares
// `like`'s skeleton when they are of the same model).
std::shared_ptr<const ActionLibrary> library_for(const lang::Scene& scene, lang::Id actor,
                                                 const std::shared_ptr<const ActionLibrary>* like) {
  if (like && (*like)->fits(scene, actor)) return *like;
  return std::make_shared<const ActionLibrary>(scene, actor, like ? like->get() : nullptr);
}
// The composite `t` seconds into a reload's ease: from the old body's towards this one's,
// smoothly (3s² - 2s³).
void ease_from_reload(BodyState& body, double t) {
  const double s = std::clamp((t - body.eased_start) / Body::kReloadEase, 0.0, 1.0);
  const float w = static_cast<float>(s * s * (3 - 2 * s));
  for (std::size_t d = 0; d < body.value.size(); ++d) {
    const float from = body.eased_from[d];
    if (!std::isnan(from)) body.value[d] = from + (body.value[d] - from) * w;
  }
}

}  // namespace

Body::Body(const lang::Scene& scene, lang::Id actor, std::uint64_t seed, const Body* like)
    : state_(std::make_unique<State>(
          library_for(scene, actor, like ? &like->state_->library : nullptr), seed,
          scene.actors.at(actor).position)) {
  start_at_rest(*state_->library, state_->body);
  step(0, {});
}

void Body::carry_over(const Body& old, const lang::Renaming& names, double t) {
  const ActionLibrary& library = *state_->library;
  const ActionLibrary& was = *old.state_->library;
  BodyState& body = state_->body;
  const BodyState& before = old.state_->body;
  // The root moves on as it did; what drives it is the same action's slot here, if it is kept.
  auto slot_here = [&](std::uint32_t slot) {
    return slot == kNone ? kNone : library.slot(names.action(was.actions[slot].action));
  };
  body.motion = before.motion;
  body.motion.traveller = slot_here(before.motion.traveller);
  body.motion.turner = slot_here(before.motion.turner);
  body.motion.carrier = slot_here(before.motion.carrier);
  if (before.motion.carrier != kNone) {  // its travel is the new library's, if it has one
    const std::uint32_t travel =
        body.motion.carrier == kNone ? kNone : library.actions[body.motion.carrier].travel;
    if (travel == kNone) {
      body.motion.carrier = before.motion.carrier;  // stopped where the old travel has it at t
      body.motion.stop_carrying(t);
    } else {
      body.motion.carried.travel = &library.travels[travel];
    }
  }
  if (before.motion.traveller != kNone && body.motion.traveller == kNone)
    body.motion.stop_travelling(t);
  if (before.motion.turner != kNone && body.motion.turner == kNone) body.motion.stop_turning(t);
  // A group led by the same action as before ends when it would have (an arrival, a `lasts`).
  for (std::size_t g = 0; g < body.groups.size(); ++g) {
    GroupState& group = body.groups[g];
    if (group.leader == kNone) continue;
    const lang::Id action = library.actions[group.leader].action;
    for (const GroupState& other : before.groups) {
      if (other.leader != kNone && names.action(was.actions[other.leader].action) == action) {
        group.end_time = other.end_time;
      }
    }
  }
  body.eased_from.assign(body.value.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t d = 0; d < body.value.size(); ++d) {
    const std::string_view name = library.skeleton->dof_name(d);
    if (d < before.value.size() && was.skeleton->dof_name(d) == name) {  // the usual case
      body.eased_from[d] = before.value[d];
      continue;
    }
    for (std::size_t e = 0; e < before.value.size(); ++e) {
      if (was.skeleton->dof_name(e) == name) body.eased_from[d] = before.value[e];
    }
  }
  body.eased_start = t;
  body.eased_until = t + kReloadEase;
  body.speech = before.speech;  // the words it is saying go on
  body.speech_start = before.speech_start;
  body.speech_end = before.speech_end;
}

Body::~Body() = default;
Body::Body(Body&&) noexcept = default;
Body& Body::operator=(Body&&) noexcept = default;

void Body::apply(const SteeringEvent& event) {
  apply_steering(*state_->library, state_->body, event);
}

void Body::apply(const SelectionEvent& event) {
  apply_selection(*state_->library, state_->body, event);
}

void Body::prefetch(int level) const {
  const State& s = *state_;
  auto lines = [](const void* data, std::size_t bytes) {
    const char* p = static_cast<const char*>(data);
    for (std::size_t at = 0; at < bytes; at += 64) __builtin_prefetch(p + at);
  };
  if (level >= 2) {
    lines(&s, sizeof(State));
  } else if (level == 1) {
    lines(s.body.groups.data(), s.body.groups.size() * sizeof(GroupState));
  } else {
    for (const GroupState& group : s.body.groups) {
      if (group.leader != kNone) lines(&s.body.actions[group.leader], sizeof(ActionState));
    }
  }
}

void Body::speak(double start, double seconds, std::span<const MouthShape> mouth) {
  BodyState& body = state_->body;
  body.speech.assign(mouth.begin(), mouth.end());
  body.speech_start = start;
  body.speech_end = start + seconds;
}

void Body::step(double t, PropertyReader properties) {
  const ActionLibrary& library = *state_->library;
  BodyState& body = state_->body;
  advance_to(library, body, t);
  body.time = t;
  clock_pass(library, body, t);
  sample_pass(library, body);
  composite_pass(library, body, properties);  // samples each action's channels as it sums them
  if (t < body.eased_until) ease_from_reload(body, t);
  kinematics_pass(library, body);
  // World matrices are for viewers: computed when asked for (part_matrices), not every step.
  body.matrices_time = -1;
}

// --- what the body shows -----------------------------------------------------------------------

std::size_t Body::dof_count() const { return state_->body.dofs.size(); }
std::string_view Body::dof_name(std::size_t index) const {
  return state_->library->skeleton->dof_name(index);
}
float Body::dof(std::size_t index) const { return state_->body.dofs[index]; }
bool Body::dof_driven(std::size_t index) const { return state_->body.driven[index] != 0; }

float Body::weight(lang::Id action) const {
  const std::uint32_t slot = state_->library->slot(action);
  return slot == kNone ? 0 : state_->body.actions[slot].weight;
}

std::uint32_t Body::done_count() const { return state_->body.done_count; }

std::uint64_t Body::instances() const { return state_->body.instances; }

InstanceRecord Body::instance(lang::Id action) const {
  const std::uint32_t slot = state_->library->slot(action);
  if (slot == kNone) return {0, 0, state_->body.instances};
  const ActionState& a = state_->body.actions[slot];
  return {a.instance_start, a.instance, state_->body.instances};
}

void Body::take_on(lang::Id action, const InstanceRecord& instance) {
  BodyState& body = state_->body;
  body.instances = instance.begun;
  const std::uint32_t slot = state_->library->slot(action);
  if (slot == kNone) return;
  ActionState& a = body.actions[slot];
  a.instance_start = instance.start;
  a.instance = instance.number;
  a.seed = signal::seed_for(body.seed, instance.number);
}

const SourcePos* Body::divided_by_zero() const { return state_->body.fault.divided_by_zero; }

bool Body::done(lang::Id action) const {
  const std::uint32_t slot = state_->library->slot(action);
  return slot != kNone && state_->body.actions[slot].done;
}

lang::Vec3 Body::location() const { return state_->body.motion.location_at(state_->body.time); }
double Body::heading() const { return state_->body.motion.heading_at(state_->body.time); }

std::span<const float> Body::part_matrices() const {
  // Computed lazily, once per step: so part_matrices() may write the state's cache, and a Body
  // read from two threads at once must be read through one.
  BodyState& body = state_->body;
  if (body.matrices_time != body.time) world_pass(*state_->library, body);
  return body.matrices;
}

}  // namespace improv::anim
