#include "lang/scene.h"

#include <fmt/format.h>

#include <algorithm>

namespace improv::lang {

Operand operand_of(const Program& program) {
  Operand out;
  if (program.code.size() != 1) return out;
  const Instruction& in = program.code[0];
  if (in.op == Op::number) {
    out.kind = Operand::Kind::number;
    out.number = program.constants[in.index];
  } else if (in.op == Op::subject) {
    out.kind = Operand::Kind::subject;
    out.owner = program.subjects[in.index];
  } else if (in.op == Op::property && !program.properties[in.index].argument) {
    const PropertyRef& ref = program.properties[in.index];
    out.kind = Operand::Kind::property;
    out.owner = ref.owner;
    out.slot = ref.slot;
    out.name = ref.name;
  }
  return out;
}

std::uint32_t stack_depth(const Program& program) {
  std::int64_t depth = 0, deepest = 0;
  for (const Instruction& instruction : program.code) {
    depth += 1 - static_cast<std::int64_t>(arity_of(program, instruction));
    deepest = std::max(deepest, depth);
  }
  return static_cast<std::uint32_t>(deepest);
}

std::string Scene::summary() const {
  auto count = [](std::size_t n, std::string_view one, std::string_view many) {
    return fmt::format("{} {}", n, n == 1 ? one : many);
  };
  std::size_t action_groups = 0, script_groups = 0;
  for (const Group& g : groups) {
    if (g.implicit) continue;
    (g.kind == GroupKind::actions ? action_groups : script_groups)++;
  }
  std::size_t actor_count = 0, prop_count = 0;
  for (const Actor& a : actors) (a.prop ? prop_count : actor_count)++;
  std::size_t place_count =
      std::count_if(places.begin(), places.end(), [](const Place& p) { return !p.builtin; });
  std::size_t model_count =
      std::count_if(models.begin(), models.end(), [](const Model& m) { return !m.builtin; });
  return fmt::format(
      "{}, {}, {} in {}, {} in {}, {}, {}, {}, {}", count(actor_count, "actor", "actors"),
      count(prop_count, "prop", "props"), count(actions.size(), "action", "actions"),
      count(action_groups, "group", "groups"), count(scripts.size(), "script", "scripts"),
      count(script_groups, "group", "groups"),
      count(rules.size(), "decision rule", "decision rules"),
      count(subsets.size(), "subset", "subsets"), count(place_count, "place", "places"),
      count(model_count, "model", "models"));
}

Id Scene::actor_named(std::string_view name) const {
  const Symbol symbol = names.find(name);
  for (Id a = 0; symbol.valid() && a < actors.size(); ++a) {
    if (actors[a].name == symbol) return a;
  }
  return kNoId;
}

void Scene::truncate(Extent to) {
  if (to.commands < commands.size()) commands.resize(to.commands);
  if (to.conditions < conditions.size()) conditions.resize(to.conditions);
  if (to.choices < choices.size()) choices.resize(to.choices);
}

void Scene::truncate_names(Extent to) {
  names.truncate(to.names);
  if (property_slot.size() > to.names) property_slot.resize(to.names);
  property_slots = std::min(property_slots, to.property_slots);
}

}  // namespace improv::lang
