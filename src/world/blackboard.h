#pragma once
// The blackboard: all behaviour state of the cast, shared by every mind ("Coordination Of
// Multiple Actors", figure 4). Minds read the committed state; what they write during a step is
// staged as one change set and becomes visible to everyone at once when the step commits. The
// change set is exactly what replication sends to other nodes.

#include <unordered_map>
#include <vector>

#include "anim/body.h"
#include "mind/world.h"

namespace improv::world {

using lang::Id;
using lang::kNoId;
using mind::PropertyKey;
using mind::Value;

// One change of behaviour state.
struct Change {
  enum class Kind : std::uint8_t { property, script, action, finished } kind = Kind::property;
  Id actor = kNoId;
  Id group = kNoId;                // script, action
  Id script = kNoId;               // script (kNoId: the group idles), finished
  PropertyKey key;                 // property
  Value value;                     // property
  anim::SelectionEvent selection;  // action
};

class Blackboard {
 public:
  // Holds the properties every declaration gives (actors, props, actions, scripts).
  explicit Blackboard(const lang::Scene& scene);

  // --- committed state ---------------------------------------------------------------------
  Value property(const PropertyKey& key) const;
  Id running_script(Id actor, Id group) const { return running_[actor * groups_ + group]; }
  const anim::SelectionEvent& selection(Id actor, Id group) const {
    return selections_[actor * groups_ + group];
  }
  bool finished(Id actor, Id script) const { return finished_[actor * scripts_ + script]; }

  // --- staging ------------------------------------------------------------------------------
  void stage(Change change) { pending_.push_back(std::move(change)); }

  // Applies every staged change in the order staged; returns them (valid until the next commit).
  const std::vector<Change>& commit();

 private:
  std::size_t groups_, scripts_;
  std::unordered_map<PropertyKey, Value> properties_;
  std::vector<Id> running_;                       // [actor][group]
  std::vector<anim::SelectionEvent> selections_;  // [actor][group]
  std::vector<bool> finished_;                    // [actor][script]
  std::vector<Change> pending_, committed_;
};

}  // namespace improv::world
