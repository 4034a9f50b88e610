#pragma once
// The blackboard: all behaviour state of the cast, shared by every mind ("Coordination Of
// Multiple Actors", figure 4). Minds read the committed state; what they write during a step is
// held as one change set and becomes visible to everyone at once when the step commits. The
// change set is exactly what replication sends to other nodes. A mind reads its own pending
// writes, as any sequential program does (pending()); never another mind's before the commit.

#include <memory>
#include <optional>
#include <unordered_map>
#include <variant>
#include <vector>

#include "anim/body.h"
#include "mind/environment.h"

namespace improv::world {

using lang::Id;
using lang::kNoId;
using mind::PropertyKey;
using mind::Value;

// One change of behaviour state, one struct per kind (Change below). The change set of a step
// is a run of these, in the order written; it is what replication will send.

// A property: `by` is the actor whose mind (or directive to it) wrote it; it reads its own
// writes before the commit (Blackboard::pending).
struct PropertyChange {
  PropertyKey key;
  Value value;
  Id by = kNoId;
};
// The script now running in an actor's group (kNoId: the group idles).
struct ScriptChange {
  Id actor = kNoId;
  Id group = kNoId;
  Id script = kNoId;
};
// An action selected in (or released by) an actor's group, as its body will apply it.
struct SelectionChange {
  Id actor = kNoId;
  Id group = kNoId;
  anim::SelectionEvent selection;
  // From another node (Stage::apply_remote): the instance of the action that the body there
  // gave it, which a body here takes on (anim::Body::take_on) so that both show the same.
  std::optional<anim::InstanceRecord> instance;
};
// A script of the actor ran to its end (for other nodes: the stage keeps who has finished what).
struct FinishedChange {
  Id actor = kNoId;
  Id script = kNoId;
};
// The actor's whole steering from now on.
struct SteeringChange {
  Id actor = kNoId;
  anim::SteeringEvent steering;
};
// Who holds a prop (or actor) from now on (`take`, `drop`): `holder` kNoId for nobody. `by` is
// the actor whose take was granted or who dropped it, on this node; kNoId for a change from
// elsewhere (another node, a network arbiter's answer), which this node does not send on.
struct HolderChange {
  Id prop = kNoId;
  Id holder = kNoId;
  double time = 0;  // stage seconds of the step that made it
  Id by = kNoId;
};
// The actor began to say something: from stage time `start`, for `seconds`, its MOUTH takes
// `mouth`'s shapes (lip sync; world::Speaker). Its body plays it, here and on other nodes.
struct SpeechChange {
  Id actor = kNoId;
  double start = 0, seconds = 0;
  std::shared_ptr<const std::vector<anim::MouthShape>> mouth;
};
using Change = std::variant<PropertyChange, ScriptChange, SelectionChange, FinishedChange,
                            SteeringChange, HolderChange, SpeechChange>;

class Blackboard {
 public:
  // Holds the properties every declaration gives (actors, props, actions, scripts).
  explicit Blackboard(const lang::Scene& scene);

  // --- committed state ---------------------------------------------------------------------
  Value property(const PropertyKey& key) const;
  // The dense table of properties, for minds to read directly.
  mind::PropertyTable table() const;
  Id running_script(Id actor, Id group) const { return running_[actor * groups_ + group]; }
  const anim::SelectionEvent& selection(Id actor, Id group) const {
    return selections_[actor * groups_ + group];
  }
  const anim::SteeringEvent& steering(Id actor) const { return steering_[actor]; }
  // Who holds `prop` (an actor or prop), kNoId for nobody; also its property "holder".
  Id holder(Id prop) const { return holders_[prop]; }

  // Every committed property that has a value, in no particular order.
  template <typename F>
  void for_each_property(F&& f) const;

  // The committed state of `old`, a blackboard of names.from(), wherever its names are kept
  // here (a scene reloaded while its stage runs: docs/ARCHITECTURE.md, "Live reload"): property
  // values (over the new scene's declared ones), running scripts, selections, steering and
  // holders. A value that names what is gone becomes nothing. Nothing may be pending.
  void carry_over(const Blackboard& old, const lang::Renaming& names);

  // --- staging ------------------------------------------------------------------------------
  void write(const Change& change);
  // Whether `actor` has written a property this step (then its reads look at pending() first).
  bool wrote(Id actor) const { return wrote_[actor] != 0; }
  const std::uint8_t* wrote_flags() const { return wrote_.data(); }  // [actor], for minds
  // `actor` has written a property this step that is held elsewhere until it is written here
  // before the commit (a StepLog of one of the stage's threads): from now on its reads look at
  // its pending writes first. Each thread marks only the actors it steps.
  void will_write(Id actor) { wrote_[actor] = 1; }
  // The latest value `actor` wrote for `key` this step, or nullptr.
  const Value* pending(const PropertyKey& key, Id actor) const;

  // Applies every pending change in the order written; returns them (valid until the next commit).
  const std::vector<Change>& commit();
  // Applies `change` to the committed state now and adds it to what the last commit applied:
  // the stage's answers to the takes of a step, made at its commit, once the step's drops are in.
  void settle(const Change& change);
  // What the last commit applied, as commit() returned it (valid until the next commit).
  const std::vector<Change>& committed() const { return committed_; }

 private:
  // The cell of a property without an argument in the dense table, or nullptr when it has an
  // argument or a name that got no slot at load (those live in `others_`).
  void apply(const Change& change);
  Value* cell(const PropertyKey& key);
  const Value* cell(const PropertyKey& key) const;

  const lang::Scene& scene_;
  std::size_t groups_;
  std::uint32_t slots_;       // slots per row, fixed at construction
  std::size_t row_base_[4];   // first row of actors, actions, scripts, places
  std::vector<Value> dense_;  // [row][slot]
  std::unordered_map<PropertyKey, Value> others_;
  std::vector<Id> running_;                       // [actor][group]
  std::vector<anim::SelectionEvent> selections_;  // [actor][group]
  std::vector<std::uint8_t> wrote_;               // [actor]: wrote a property this step
  std::vector<anim::SteeringEvent> steering_;     // [actor]
  std::vector<Id> holders_;                       // [actor]: who holds it (kNoId: nobody)
  std::vector<Change> pending_, committed_;
};

template <typename F>
void Blackboard::for_each_property(F&& f) const {
  const lang::ObjectKind kinds[4] = {lang::ObjectKind::actor, lang::ObjectKind::action,
                                     lang::ObjectKind::script, lang::ObjectKind::place};
  const std::size_t rows = slots_ == 0 ? 0 : dense_.size() / slots_;
  for (std::uint32_t name = 0; name < scene_.names.size(); ++name) {
    const std::uint32_t slot = scene_.slot_of(Symbol{name});
    if (slot >= slots_) continue;
    for (std::size_t row = 0; row < rows; ++row) {
      const Value& value = dense_[row * slots_ + slot];
      if (value.kind == Value::Kind::nothing) continue;
      int k = 3;
      while (k > 0 && row < row_base_[k]) --k;
      f(PropertyKey{{kinds[k], static_cast<Id>(row - row_base_[k])}, Symbol{name}, {}}, value);
    }
  }
  for (const auto& [key, value] : others_) {
    if (value.kind != Value::Kind::nothing) f(key, value);
  }
}

}  // namespace improv::world
