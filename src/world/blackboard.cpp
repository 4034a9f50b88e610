#include "world/blackboard.h"

#include "base/overloaded.h"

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
    : scene_(scene),
      groups_(scene.groups.size()),
      running_(scene.actors.size() * scene.groups.size(), kNoId),
      selections_(scene.actors.size() * scene.groups.size()),
      wrote_(scene.actors.size(), 0),
      steering_(scene.actors.size()),
      holders_(scene.actors.size(), kNoId) {
  slots_ = scene.property_slots;
  row_base_[0] = 0;
  row_base_[1] = row_base_[0] + scene.actors.size();
  row_base_[2] = row_base_[1] + scene.actions.size();
  row_base_[3] = row_base_[2] + scene.scripts.size();
  dense_.resize((row_base_[3] + scene.places.size()) * slots_);
  auto load = [&](lang::ObjectKind kind, Id id, const std::vector<lang::PropertyInit>& inits) {
    for (const lang::PropertyInit& init : inits) {
      PropertyKey key{{kind, id}, init.name, init.argument.value_or(lang::ObjectRef{})};
      if (Value* v = cell(key))
        *v = initial(init);
      else
        others_[key] = initial(init);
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

const Value* Blackboard::cell(const PropertyKey& key) const {
  if (key.argument.kind != lang::ObjectKind::none) return nullptr;
  return table().find(key.owner, scene_.slot_of(key.name));
}

Value* Blackboard::cell(const PropertyKey& key) {
  return const_cast<Value*>(static_cast<const Blackboard&>(*this).cell(key));
}

mind::PropertyTable Blackboard::table() const {
  mind::PropertyTable t;
  t.cells = dense_.data();
  t.slots = slots_;
  for (int i = 0; i < 4; ++i) t.row_base[i] = row_base_[i];
  return t;
}

Value Blackboard::property(const PropertyKey& key) const {
  if (const Value* v = cell(key)) return *v;
  auto found = others_.find(key);
  return found == others_.end() ? Value{} : found->second;
}

void Blackboard::write(const Change& change) {
  if (const auto* property = std::get_if<PropertyChange>(&change);
      property && property->by != kNoId) {
    wrote_[property->by] = 1;
  }
  pending_.push_back(change);
}

const Value* Blackboard::pending(const PropertyKey& key, Id actor) const {
  for (auto c = pending_.rbegin(); c != pending_.rend(); ++c) {
    const auto* property = std::get_if<PropertyChange>(&*c);
    if (property && property->by == actor && property->key == key) return &property->value;
  }
  return nullptr;
}

const std::vector<Change>& Blackboard::commit() {
  committed_.swap(pending_);
  pending_.clear();
  for (const Change& change : committed_) apply(change);
  return committed_;
}

void Blackboard::settle(const Change& change) {
  apply(change);
  committed_.push_back(change);
}

namespace {

// `value` of names.from() in names.to(): nothing when it names what is gone.
Value renamed(const Value& value, const lang::Renaming& names) {
  if (value.kind == Value::Kind::text) return Value::of(names.symbol(Symbol{value.text_id}));
  if (value.kind != Value::Kind::object) return value;
  const lang::ObjectRef object = names.object({value.ref.kind, value.ref.id});
  return object.kind == lang::ObjectKind::none ? Value{} : Value::of(object);
}

}  // namespace

void Blackboard::carry_over(const Blackboard& old, const lang::Renaming& names) {
  old.for_each_property([&](const PropertyKey& key, const Value& value) {
    PropertyKey here{names.object(key.owner), names.symbol(key.name), {}};
    if (here.owner.kind == lang::ObjectKind::none) return;
    if (key.argument.kind != lang::ObjectKind::none) {
      here.argument = names.object(key.argument);
      if (here.argument.kind == lang::ObjectKind::none) return;
    }
    apply(PropertyChange{here, renamed(value, names), kNoId});
  });
  const Id old_groups = static_cast<Id>(old.groups_);
  for (Id a = 0; a < old.steering_.size(); ++a) {
    const Id actor = names.actor(a);
    if (actor == kNoId) continue;
    steering_[actor] = old.steering_[a];
    if (old.holders_[a] != kNoId) holders_[actor] = names.actor(old.holders_[a]);
    for (Id g = 0; g < old_groups; ++g) {
      const Id group = names.group(g);
      if (group == kNoId) continue;
      const Id script = old.running_[a * old_groups + g];
      const Id kept = script == kNoId ? kNoId : names.script(script);
      if (kept != kNoId && scene_.scripts[kept].group == group) {
        running_[actor * groups_ + group] = kept;
      }
      anim::SelectionEvent selection = old.selections_[a * old_groups + g];
      selection.action = names.action(selection.action);
      // An action gone, or moved to another group: the group stays at its rest action.
      if (selection.action != kNoId && scene_.actions[selection.action].group == group) {
        selections_[actor * groups_ + group] = selection;
      }
    }
  }
}

void Blackboard::apply(const Change& change) {
  std::visit(
      Overloaded{
          [&](const PropertyChange& c) {
            if (c.by != kNoId) wrote_[c.by] = 0;
            if (Value* v = cell(c.key)) {
              *v = c.value;
            } else {
              others_[c.key] = c.value;
            }
          },
          [&](const ScriptChange& c) { running_[c.actor * groups_ + c.group] = c.script; },
          [&](const SelectionChange& c) { selections_[c.actor * groups_ + c.group] = c.selection; },
          // For other nodes; the stage keeps who has finished what.
          [](const FinishedChange&) {},
          [&](const SteeringChange& c) { steering_[c.actor] = c.steering; },
          // For the bodies (Stage::step_bodies) and other nodes; no state of the blackboard.
          [](const SpeechChange&) {},
          [&](const HolderChange& c) {
            holders_[c.prop] = c.holder;
            // Scripts and rules read it as the prop's property "holder".
            const PropertyKey key{{lang::ObjectKind::actor, c.prop}, scene_.holder, {}};
            const Value value = c.holder == kNoId
                                    ? Value{}
                                    : Value::of(lang::ObjectRef{lang::ObjectKind::actor, c.holder});
            if (Value* v = cell(key)) {
              *v = value;
            } else if (scene_.holder.valid()) {
              others_[key] = value;
            }
          },
      },
      change);
}

}  // namespace improv::world
