#include <improv/extensions.h>

#include <algorithm>

#include "world/stage.h"

namespace improv {

std::string_view Actor::name() const {
  return stage_.scene().names.text(stage_.scene().actors[id_].name);
}

double Actor::time() const { return stage_.time(); }

std::string_view Actor::target() const {
  const lang::Scene& scene = stage_.scene();
  switch (it_.kind) {
    case lang::ObjectKind::actor:
      return scene.names.text(scene.actors[it_.id].name);
    case lang::ObjectKind::place:
      return scene.names.text(scene.places[it_.id].name);
    case lang::ObjectKind::action:
      return scene.names.text(scene.actions[it_.id].name);
    case lang::ObjectKind::script:
      return scene.names.text(scene.scripts[it_.id].name);
    default:
      return "";
  }
}

double Actor::number(std::string_view property) const {
  Symbol name = stage_.scene().names.find(property);
  if (!name.valid()) return 0;
  mind::Value v = stage_.property({{lang::ObjectKind::actor, id_}, name, {}}, id_);
  return v.kind == mind::Value::Kind::number ? v.number : 0;
}

bool Actor::set(std::string_view property, double value) {
  Symbol name = stage_.scene().names.find(property);
  if (!name.valid()) return false;
  mind::PropertyKey key{{lang::ObjectKind::actor, id_}, name, {}};
  stage_.set_property(key, mind::Value::of(value), id_);
  stage_.emit({id_, mind::Event::PropertySet{key, mind::Value::of(value)}});
  return true;
}

bool Actor::run(std::string_view action_or_script) {
  const lang::Scene& scene = stage_.scene();
  Symbol name = scene.names.find(action_or_script);
  if (!name.valid()) return false;
  for (lang::Id a = 0; a < scene.actions.size(); ++a) {
    if (scene.actions[a].name == name) {
      stage_.cue(id_, {lang::ObjectKind::action, a}, it_, lang::kNoId);
      return true;
    }
  }
  for (lang::Id s = 0; s < scene.scripts.size(); ++s) {
    if (scene.scripts[s].name == name) {
      stage_.cue(id_, {lang::ObjectKind::script, s}, it_, lang::kNoId);
      return true;
    }
  }
  return false;
}

void Extensions::add_command(std::string name, Command command) {
  natives_.commands.push_back(std::move(name));
  commands_.push_back(std::move(command));
}

void Extensions::add_condition(std::string name, Condition condition) {
  natives_.conditions.push_back(std::move(name));
  conditions_.push_back(std::move(condition));
}

void Extensions::add_signal(std::string name, std::size_t arity, Signal signal) {
  signals_.push_back(std::move(signal));
  lang::NativeSignal native;
  native.name = std::move(name);
  native.arity = arity;
  native.context = &signals_.back();
  native.call = [](const void* context, const double* arguments, std::size_t count) {
    return (*static_cast<const Signal*>(context))(std::span<const double>(arguments, count));
  };
  natives_.signals.push_back(std::move(native));
}

}  // namespace improv
