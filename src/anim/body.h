#pragma once
// One actor's body (the paper's Animation Engine for one actor): it turns the stream of action
// selections that the mind published on the blackboard into degrees of freedom, locally. Its
// pose at stage time t is a pure function of (model, action library, the selection events with
// their times, its noise seed, t, and the property values interpolants read), so any node can
// compute the same body ("Virtual Simultaneity").
//
// Ownership: a Body keeps a reference to the Scene, which must outlive it. It allocates only in
// its constructor; apply() and step() allocate nothing in steady state.

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "anim/mouth.h"
#include "lang/renaming.h"
#include "lang/scene.h"

namespace improv::anim {

// One selection, as the blackboard carries it: `action` was selected in its group at `time`.
struct SelectionEvent {
  lang::Id action = lang::kNoId;  // an action of the scene, selected in its group
  double time = 0;                // stage seconds at which it was selected
  bool has_target = false;        // the action's `it` (do "X" to T, "X" toward T)
  lang::Vec3 target;              // world position of the target at selection time, metres
  // Not a selection but a release: `action`'s group lets it go. In a group without a rest
  // action (one made for an ungrouped action) it fades out, as at the end of `for N seconds`;
  // elsewhere the mind selects the rest action instead, and a release changes nothing.
  bool release = false;
};

// An action instance as a body began it (Body::instance).
struct InstanceRecord {
  double start = 0;          // stage seconds at which it began
  std::uint64_t number = 0;  // which of the body's instances it is: its noise seed is drawn from it
  std::uint64_t begun = 0;   // how many instances the body had begun by then, in all
};

// The user's steering (`steer`), as the blackboard carries it: from `time` on, the actor walks
// at `speed` m/s along its heading (negative: backwards) and turns at `turn_rate` rad/s (positive:
// to its left). Zero for both stops it where it is. Walking and turning actions (`moves to`,
// `turns toward`) take over from steering when they start.
struct SteeringEvent {
  double time = 0;
  double speed = 0;
  double turn_rate = 0;  // rad/s
};

// How interpolants read the actor's properties (`my "energy"`): a plain function pointer with a
// context, so a step costs no allocation. Returns the property's numeric value (0 when unset).
struct PropertyReader {
  void* context = nullptr;
  double (*read)(void* context, const lang::PropertyRef& property) = nullptr;
};

class Body {
 public:
  // The body of scene.actors[actor], which must have a model. `seed` decorrelates this actor's
  // noise from every other actor's (the stage derives it from its seed and the actor's name).
  // `like`, another body of the scene, shares what the two have the same and never changes
  // (the compiled action library of a model playing the same groups, else the model's
  // skeleton), so that a crowd's bodies fit the caches; it need not outlive this body.
  Body(const lang::Scene& scene, lang::Id actor, std::uint64_t seed, const Body* like = nullptr);
  ~Body();
  Body(Body&&) noexcept;
  Body& operator=(Body&&) noexcept;

  // Selections, in stage-time order (time >= the last step's time). Selecting an action that
  // still shows goes on with its instance (no DOF jumps), its `lasts` counting anew; one that
  // shows no more starts afresh.
  void apply(const SelectionEvent& event);
  void apply(const SteeringEvent& event);
  // The actor says something from stage time `start` for `seconds` (speech, world/speaker.h):
  // until then plus `seconds` its MOUTH deformation, if its model has one, follows `mouth` (in
  // time order, seconds from `start`) as the layer behind every group, so an action that moves
  // MOUTH still shows over it. A new utterance replaces the one before. Allocates only when
  // `mouth` is longer than any before.
  void speak(double start, double seconds, std::span<const MouthShape> mouth);

  // Advances the body to stage time `t` (>= the previous t): group weights and the tempo clock,
  // every active action's DOF expressions, compositing back to front, locomotion, IK, FK.
  void step(double t, PropertyReader properties);
  // Hints that step() comes soon, for a stage that steps thousands of bodies in turn, each too
  // far from the last for the caches to have it: `level` 2 starts loading the body's own
  // record, 1 its arrays (which need the record), 0 the actions its groups lead (which need
  // the arrays). Issue them a few bodies apart, 2 first.
  void prefetch(int level) const;

  // --- what the body shows --------------------------------------------------------------------
  // Every DOF of the model in a fixed order: "R_UP_ARM.pitch" (degrees), "R_HAND.x" (metres,
  // in the actor's frame, from where the part is in the rest pose), "SMILE" (a deformation
  // weight). Like angles, positions are 0 in the rest pose.
  std::size_t dof_count() const;
  std::string_view dof_name(std::size_t index) const;
  float dof(std::size_t index) const;
  // Whether any action has touched DOF `index` since the start (untouched DOFs rest at 0).
  bool dof_driven(std::size_t index) const;

  // The weight (opacity, 0..1) of `action` in its group now: its selection's, times its
  // `weighted by` program when it has one and shows.
  float weight(lang::Id action) const;

  // A non-looping action (one with `lasts`, or a turn that has reached its heading, or a
  // locomotion that has arrived) has finished since it was last selected.
  bool done(lang::Id action) const;
  // Where the last step's interpolants divided by zero (which gave 0), or nullptr: one place
  // when several did.
  const SourcePos* divided_by_zero() const;
  // Counts the times an action has become done: while it stays the same, done() has turned
  // true for no action (so a stage need not ask about each).
  std::uint32_t done_count() const;
  // How many action instances the body has begun (each one's noise seed is drawn from its
  // number in this count).
  std::uint64_t instances() const;
  // The current instance of `action` (begun: instances() now). A body that follows another
  // node's (net replication) takes on, after each selection it is sent, the instance the other
  // body gave it, so that both show it with the same start and noise — a body that joined late,
  // too, which never saw the selection that began it.
  InstanceRecord instance(lang::Id action) const;
  void take_on(lang::Id action, const InstanceRecord& instance);

  // For the body of the same actor in a scene reloaded while the stage runs, once it has been
  // given the old selections and their instances (docs/ARCHITECTURE.md, "Live reload"): it
  // stands and moves where `old` (of names.from()) does at stage time `t` — its walk, turn and
  // steering go on — and for kReloadEase seconds from `t` its pose eases from the old one's to
  // its own, DOF by DOF of the same name, so that nothing jumps. Allocates.
  void carry_over(const Body& old, const lang::Renaming& names, double t);
  static constexpr double kReloadEase = 0.5;  // seconds

  // Where the actor stands (the root's ground position, metres) and which way it faces
  // (radians about +y; 0 faces +z).
  lang::Vec3 location() const;
  double heading() const;

  // World transform of each part of the model (index as in scene.models[model].parts): a 4x4
  // column-major matrix, metres.
  std::span<const float> part_matrices() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace improv::anim
