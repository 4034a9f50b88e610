#pragma once
// The compiled action library of one model playing one set of groups (paper, "ANIMATION
// ENGINE"; ozz-animation's runtime data): every action the actor's groups hold, its channels
// resolved to the model's DOFs and their interpolants sorted into constants, single noise
// octaves and programs; the groups back to front with the DOFs each moves; and the IK chains
// of every part an action places.
//
// Ownership: read-only once built, and shared (through a shared_ptr) by every body of the same
// model playing the same groups, so that a crowd's steps find it in the cache. It points into
// the Scene (the channels' programs) and shares the model's Skeleton; the Scene must outlive
// it. What changes as a body plays lies in its BodyState (body_state.h), never here.

#include <cstdint>
#include <memory>
#include <vector>

#include "lang/scene.h"
#include "motion/curve.h"
#include "motion/root_travel.h"
#include "rig/ik.h"
#include "rig/rotation_curve.h"
#include "rig/skeleton.h"

namespace improv::anim {

// No slot: an action the library does not hold, a group without a rest action, no leader.
inline constexpr std::uint32_t kNone = 0xffffffffu;

// One channel, resolved: value = low + span · interpolant, or for Source::curve the value of an
// imported curve at the action's clock, for Source::rotation one angle of an imported part's
// slerped rotation (low 0, span 1).
struct CompiledChannel {
  enum class Source : std::uint8_t { constant, noise, program, curve, rotation };
  std::uint32_t dof = kNone;  // index into the skeleton's DOFs
  float low = 0, span = 0;
  Source source = Source::constant;
  // The channel adds to the one before it (same DOF) rather than standing alone: a procedural
  // line layered over an imported curve (noise on the head of a motion-captured walk).
  bool adds = false;
  std::uint8_t octave = 0;  // N<octave>, for Source::noise
  std::uint8_t axis = 0;    // 0 pitch, 1 roll, 2 yaw, for Source::rotation
  // Index into ActionLibrary::curves for Source::curve, into ActionLibrary::rotations for
  // Source::rotation.
  std::uint32_t curve = 0;
  float constant = 0;                      // the interpolant's value, for Source::constant
  const lang::Program* program = nullptr;  // for Source::program; points into the Scene
};

// One action as the body plays it. Its index in ActionLibrary::actions is its slot.
struct LibraryAction {
  lang::Id action = lang::kNoId;
  std::uint32_t group = kNone;                         // index into ActionLibrary::groups
  std::uint32_t channel_first = 0, channel_count = 0;  // into ActionLibrary::channels
  std::uint32_t buffer = kNone;                        // slot of the buffering action
  double tempo = 0;                                    // cycles a second; 0: none
  double transition = 0.5;                             // seconds: this action's, or its group's
  double lasts = -1;                                   // seconds; negative: until replaced
  double speed = 1.2;                                  // m/s, for `moves to`
  bool moves = false, turns = false;
  std::uint32_t travel = kNone;  // into ActionLibrary::travels: its file's root travel
  std::uint16_t octaves = 0;     // bit k: some channel (or the weight) reads N<k>
  // `weighted by { EXPR }`: evaluated at the action's clock each step it shows, clamped to
  // [0, 1], it scales the selection weight (composite_pass.h). Null: the selection weight alone.
  // Points into the Scene.
  const lang::Program* weight = nullptr;
  bool ends() const { return lasts >= 0 || moves || turns; }
};

// One group, back to front in ActionLibrary::groups.
struct LibraryGroup {
  std::uint32_t member_first = 0, member_count = 0;  // into ActionLibrary::members
  std::uint32_t dof_first = 0, dof_count = 0;  // the DOFs its actions move, ActionLibrary::touched
  std::uint32_t rest = kNone;                  // slot; kNone for an implicit group
  bool rhythmic = false;                       // has an action with a tempo
  // The rotational DOFs of IK chains this group moves (ActionLibrary::chain_covers): its
  // rotations obscure the positional DOFs behind it on those chains.
  std::uint32_t cover_first = 0, cover_count = 0;
};

// A part whose position some action sets, and the IK chain that reaches for it.
struct IkEntry {
  std::uint32_t part = 0;
  rig::IkChain chain;
};

// A rotational DOF of the chain of IK entry `entry` (ActionLibrary::ik).
struct ChainCover {
  std::uint32_t entry = 0;
  std::uint32_t dof = 0;
};

struct ActionLibrary {
  // The library of scene.actors[actor] (which must have a model). `like`, when of the same
  // model, lends its skeleton. Allocates; done once per model and set of groups.
  ActionLibrary(const lang::Scene& scene, lang::Id actor, const ActionLibrary* like = nullptr);

  // Whether this is the library ActionLibrary(scene, actor) would build: the same model
  // playing the same groups.
  bool fits(const lang::Scene& scene, lang::Id actor) const;

  // The slot of scene action `action`, kNone for one of a group the actor does not use.
  std::uint32_t slot(lang::Id action) const {
    return action < slot_of_action.size() ? slot_of_action[action] : kNone;
  }

  lang::Id model = lang::kNoId;
  std::vector<lang::Id> scene_groups;  // the scene's action groups played, back to front
  // The model's skeleton, read-only: shared by the libraries of one model.
  std::shared_ptr<const rig::Skeleton> skeleton;
  // The model's deformation MOUTH, which speech opens (Body::speak); kNone when it has none.
  std::uint32_t mouth = kNone;
  std::vector<std::uint32_t> slot_of_action;  // scene action id → slot, kNone
  std::vector<LibraryAction> actions;         // by slot
  std::vector<LibraryGroup> groups;           // back to front
  std::vector<std::uint32_t> members;         // slots, group by group
  std::vector<std::uint32_t> touched;         // DOFs, group by group
  std::vector<CompiledChannel> channels;      // action by action
  std::vector<motion::Curve> curves;          // imported actions' curves (rig/retarget.h)
  std::vector<rig::RotationCurve> rotations;  // imported actions' part rotations (the same)
  std::vector<motion::RootTravel> travels;    // imported actions' root travel (the same)
  std::vector<IkEntry> ik;                    // by part
  std::vector<ChainCover> chain_covers;       // by group, then by entry
  std::size_t noise_points = 0;               // at most this many noise values a step reads
  std::size_t max_properties = 0;             // the most properties one channel's program reads
};

}  // namespace improv::anim
