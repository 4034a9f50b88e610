#include "server/scene_description.h"

#include <fmt/format.h>

#include <charconv>

namespace improv::server {
namespace {

std::string color_of(const motion::Part& part) {
  return part.color.empty() ? "#b0b0b0" : part.color;
}

}  // namespace

std::string model_file_url(lang::Id model, std::string_view uri) {
  return fmt::format("/models/{}/{}", model, uri);
}

const motion::Mesh::File* model_file(const lang::Scene& scene, std::string_view path) {
  constexpr std::string_view kPrefix = "/models/";
  if (path.substr(0, kPrefix.size()) != kPrefix) return nullptr;
  path.remove_prefix(kPrefix.size());
  const std::size_t slash = path.find('/');
  lang::Id model = 0;
  const auto [end, error] = std::from_chars(path.data(), path.data() + slash, model);
  if (slash == std::string_view::npos || error != std::errc{} || end != path.data() + slash ||
      model >= scene.models.size() || !scene.models[model].body.mesh) {
    return nullptr;
  }
  std::string uri;  // percent-decoded
  for (std::size_t i = slash + 1; i < path.size(); ++i) {
    unsigned value = 0;
    if (path[i] == '%' && i + 2 < path.size() &&
        std::from_chars(path.data() + i + 1, path.data() + i + 3, value, 16).ptr ==
            path.data() + i + 3) {
      uri += static_cast<char>(value);
      i += 2;
    } else {
      uri += path[i];
    }
  }
  for (const motion::Mesh::File& file : scene.models[model].body.mesh->files) {
    if (file.uri == uri) return &file;
  }
  return nullptr;
}

nlohmann::json describe_scene(const world::Stage& stage) {
  const lang::Scene& scene = stage.scene();
  using nlohmann::json;
  json actors = json::array();
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    const lang::Actor& actor = scene.actors[a];
    json parts = json::array();
    json mesh;  // null: the page draws the parts' shapes
    if (actor.model != lang::kNoId) {
      const motion::Model& body = scene.models[actor.model].body;
      for (std::size_t i = 0; i < body.parts.size(); ++i) {
        const motion::Part& p = body.parts[i];
        json part = {{"name", p.name},
                     {"parent", p.parent == motion::kNoPart ? -1 : static_cast<int>(p.parent)},
                     {"size", {p.size.x, p.size.y, p.size.z}},
                     {"center", {p.center.x, p.center.y, p.center.z}},
                     {"shape", p.shape.empty() ? "box" : p.shape},
                     {"color", color_of(p)}};
        if (body.mesh && body.mesh->nodes[i] != motion::kNoPart) part["node"] = body.mesh->nodes[i];
        parts.push_back(std::move(part));
      }
      if (body.mesh) mesh = model_file_url(actor.model, body.mesh->files.front().uri);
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
                      {"mesh", mesh},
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
