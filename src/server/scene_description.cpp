#include "server/scene_description.h"

namespace improv::server {
namespace {

std::string color_of(const motion::Part& part) {
  return part.color.empty() ? "#b0b0b0" : part.color;
}

}  // namespace

nlohmann::json describe_scene(const world::Stage& stage) {
  const lang::Scene& scene = stage.scene();
  using nlohmann::json;
  json actors = json::array();
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    const lang::Actor& actor = scene.actors[a];
    json parts = json::array();
    if (actor.model != lang::kNoId) {
      for (const motion::Part& p : scene.models[actor.model].body.parts) {
        parts.push_back({{"name", p.name},
                         {"parent", p.parent == motion::kNoPart ? -1 : static_cast<int>(p.parent)},
                         {"size", {p.size.x, p.size.y, p.size.z}},
                         {"center", {p.center.x, p.center.y, p.center.z}},
                         {"shape", p.shape.empty() ? "box" : p.shape},
                         {"color", color_of(p)}});
      }
    }
    json groups = json::array();
    for (lang::Id g : actor.groups) {
      const lang::Group& group = scene.groups[g];
      json members = json::array();
      for (lang::Id m : group.members) {
        members.push_back(scene.names.text(group.kind == lang::GroupKind::actions
                                               ? scene.actions[m].name
                                               : scene.scripts[m].name));
      }
      groups.push_back({{"name", scene.names.text(group.name)},
                        {"kind", group.kind == lang::GroupKind::actions ? "actions" : "scripts"},
                        {"implicit", group.implicit},
                        {"members", members}});
    }
    json properties = json::object();
    for (const lang::PropertyInit& init : actor.properties) {
      if (init.argument) continue;
      if (init.value.kind == lang::Value::Kind::number) {
        properties[scene.names.text(init.name)] = init.value.number;
      }
    }
    actors.push_back({{"name", scene.names.text(actor.name)},
                      {"index", a},
                      {"player", a == scene.player},
                      {"prop", actor.prop},
                      {"at", {actor.position.x, actor.position.y, actor.position.z}},
                      {"parts", parts},
                      {"groups", groups},
                      {"properties", properties}});
  }
  json places = json::array();
  for (const lang::Place& p : scene.places) {
    places.push_back({{"name", scene.names.text(p.name)}, {"at", {p.at.x, p.at.y, p.at.z}}});
  }
  return {{"type", "hello"},
          {"version", 1},
          {"rate", stage.rate()},
          {"actors", actors},
          {"places", places}};
}

}  // namespace improv::server
