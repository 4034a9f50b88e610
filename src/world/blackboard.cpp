#include "world/blackboard.h"

namespace improv::world {
namespace {

Value initial(const lang::PropertyInit& init) {
  switch (init.value.kind) {
    case lang::Value::Kind::number:
    case lang::Value::Kind::truth:
      return Value::of(init.value.number);
    case lang::Value::Kind::text:
      return Value::of(init.value.text);
    case lang::Value::Kind::object:
      return Value::of(init.value.object);
  }
  return {};
}

}  // namespace

Blackboard::Blackboard(const lang::Scene& scene)
    : groups_(scene.groups.size()),
      scripts_(scene.scripts.size()),
      running_(scene.actors.size() * scene.groups.size(), kNoId),
      selections_(scene.actors.size() * scene.groups.size()),
      finished_(scene.actors.size() * scene.scripts.size(), false) {
  auto load = [&](lang::ObjectKind kind, Id id, const std::vector<lang::PropertyInit>& inits) {
    for (const lang::PropertyInit& init : inits) {
      PropertyKey key{{kind, id}, init.name, init.argument.value_or(lang::ObjectRef{})};
      properties_[key] = initial(init);
    }
  };
  for (Id i = 0; i < scene.actors.size(); ++i)
    load(lang::ObjectKind::actor, i, scene.actors[i].properties);
  for (Id i = 0; i < scene.actions.size(); ++i)
    load(lang::ObjectKind::action, i, scene.actions[i].properties);
  for (Id i = 0; i < scene.scripts.size(); ++i)
    load(lang::ObjectKind::script, i, scene.scripts[i].properties);
  // Every action group starts at its rest action, selected at time 0.
  for (Id a = 0; a < scene.actors.size(); ++a) {
    for (Id g = 0; g < scene.groups.size(); ++g) {
      const lang::Group& group = scene.groups[g];
      if (group.kind == lang::GroupKind::actions && !group.implicit && !group.members.empty()) {
        selections_[a * groups_ + g].action = group.members.front();
      }
    }
  }
}

Value Blackboard::property(const PropertyKey& key) const {
  auto found = properties_.find(key);
  return found == properties_.end() ? Value{} : found->second;
}

const std::vector<Change>& Blackboard::commit() {
  committed_.swap(pending_);
  pending_.clear();
  for (const Change& change : committed_) {
    switch (change.kind) {
      case Change::Kind::property:
        properties_[change.key] = change.value;
        break;
      case Change::Kind::script:
        running_[change.actor * groups_ + change.group] = change.script;
        if (change.script != kNoId) finished_[change.actor * scripts_ + change.script] = false;
        break;
      case Change::Kind::action:
        selections_[change.actor * groups_ + change.group] = change.selection;
        break;
      case Change::Kind::finished:
        finished_[change.actor * scripts_ + change.script] = true;
        break;
    }
  }
  return committed_;
}

}  // namespace improv::world
