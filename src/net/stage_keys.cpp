#include "net/stage_keys.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "base/utf8.h"

namespace improv::net {
namespace {

using nlohmann::json;

bool kept(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;  // lowercase is not the encoding: one name, one key
}

// The kinds a key may name, as docs/NETWORK.md spells them.
const char* kind_word(lang::ObjectKind kind) {
  switch (kind) {
    case lang::ObjectKind::actor:
      return "actor";
    case lang::ObjectKind::action:
      return "action";
    case lang::ObjectKind::script:
      return "script";
    case lang::ObjectKind::place:
      return "place";
    case lang::ObjectKind::group:
      return "group";
    default:
      return nullptr;
  }
}

std::optional<lang::ObjectKind> kind_of(std::string_view word) {
  for (lang::ObjectKind kind :
       {lang::ObjectKind::actor, lang::ObjectKind::action, lang::ObjectKind::script,
        lang::ObjectKind::place, lang::ObjectKind::group}) {
    if (word == kind_word(kind)) return kind;
  }
  return std::nullopt;
}

Symbol name_of(const lang::Scene& scene, lang::ObjectRef object) {
  switch (object.kind) {
    case lang::ObjectKind::actor:
      return scene.actors[object.id].name;
    case lang::ObjectKind::action:
      return scene.actions[object.id].name;
    case lang::ObjectKind::script:
      return scene.scripts[object.id].name;
    case lang::ObjectKind::place:
      return scene.places[object.id].name;
    case lang::ObjectKind::group:
      return scene.groups[object.id].name;
    default:
      return {};
  }
}

std::vector<std::string_view> split(std::string_view key) {
  std::vector<std::string_view> parts;
  std::size_t from = 0;
  while (true) {
    std::size_t dot = key.find('.', from);
    parts.push_back(key.substr(from, dot == std::string_view::npos ? dot : dot - from));
    if (dot == std::string_view::npos) return parts;
    from = dot + 1;
  }
}

template <typename Names>
void index(const lang::Scene& scene, const std::vector<Names>& objects,
           std::vector<std::string>& encoded, std::unordered_map<std::string, lang::Id>& ids) {
  for (lang::Id i = 0; i < objects.size(); ++i) {
    std::string name(scene.names.text(objects[i].name));
    encoded.push_back(encode_name(name));
    ids.emplace(std::move(name), i);  // a name given twice: the first holds it
  }
}

std::optional<double> number(const json& object, const char* field) {
  auto found = object.find(field);
  if (found == object.end() || !found->is_number()) return std::nullopt;
  return found->get<double>();
}

std::optional<lang::Vec3> vec3(const json& value) {
  if (!value.is_array() || value.size() != 3) return std::nullopt;
  for (const json& x : value) {
    if (!x.is_number()) return std::nullopt;
  }
  return lang::Vec3{value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

}  // namespace

bool valid_stage_name(std::string_view stage) {
  if (stage.empty() || stage.size() > 64) return false;
  for (char c : stage) {
    if (!kept(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

std::string bucket_name(std::string_view stage) { return "improv_" + std::string(stage); }

std::string direct_subject(std::string_view stage) {
  return "improv." + std::string(stage) + ".direct";
}

std::string direct_subject(std::string_view stage, std::string_view actor) {
  return direct_subject(stage) + "." + encode_name(actor);
}

std::string cue_subject(std::string_view stage, std::string_view actor) {
  return "improv." + std::string(stage) + ".cue." + encode_name(actor);
}

std::string events_subject(std::string_view stage, std::string_view actor) {
  return "improv." + std::string(stage) + ".events." + subject_token(actor);
}

std::string subject_token(std::string_view name) {
  if (name.empty()) return "=";
  std::string out(name);
  for (char& c : out) {
    if (!kept(static_cast<unsigned char>(c))) c = '_';
  }
  return out;
}

std::string encode_name(std::string_view name) {
  if (name.empty()) return "=";
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(name.size());
  for (char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (kept(byte)) {
      out += c;
    } else {
      out += '=';
      out += kHex[byte >> 4];
      out += kHex[byte & 15];
    }
  }
  return out;
}

std::optional<std::string> decode_name(std::string_view encoded) {
  if (encoded == "=") return std::string();
  if (encoded.empty()) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < encoded.size(); ++i) {
    const char c = encoded[i];
    if (c == '=') {
      if (i + 2 >= encoded.size()) return std::nullopt;
      const int high = hex_digit(encoded[i + 1]), low = hex_digit(encoded[i + 2]);
      if (high < 0 || low < 0) return std::nullopt;
      const auto byte = static_cast<unsigned char>(high * 16 + low);
      if (kept(byte)) return std::nullopt;  // a kept byte is written as itself
      out += static_cast<char>(byte);
      i += 2;
    } else if (kept(static_cast<unsigned char>(c))) {
      out += c;
    } else {
      return std::nullopt;
    }
  }
  return out;
}

StageKeys::StageKeys(lang::Scene& scene) : scene_(scene) {
  index(scene, scene.actors, actors_, actor_ids_);
  index(scene, scene.groups, groups_, group_ids_);
  index(scene, scene.scripts, scripts_, script_ids_);
  index(scene, scene.actions, actions_, action_ids_);
  index(scene, scene.places, places_, place_ids_);
}

const std::string& StageKeys::encoded_symbol(Symbol name) const {
  auto [at, fresh] = symbols_.try_emplace(name.id);
  if (fresh) at->second = encode_name(scene_.names.text(name));
  return at->second;
}

std::string StageKeys::object_segment(lang::ObjectRef object) const {
  std::string out = kind_word(object.kind);
  out += '.';
  switch (object.kind) {
    case lang::ObjectKind::actor:
      return out + actors_[object.id];
    case lang::ObjectKind::action:
      return out + actions_[object.id];
    case lang::ObjectKind::script:
      return out + scripts_[object.id];
    case lang::ObjectKind::place:
      return out + places_[object.id];
    case lang::ObjectKind::group:
      return out + groups_[object.id];
    default:
      return out;
  }
}

lang::Id StageKeys::lookup(lang::ObjectKind kind, const std::string& name) const {
  const std::unordered_map<std::string, lang::Id>* ids = nullptr;
  switch (kind) {
    case lang::ObjectKind::actor:
      ids = &actor_ids_;
      break;
    case lang::ObjectKind::action:
      ids = &action_ids_;
      break;
    case lang::ObjectKind::script:
      ids = &script_ids_;
      break;
    case lang::ObjectKind::place:
      ids = &place_ids_;
      break;
    case lang::ObjectKind::group:
      ids = &group_ids_;
      break;
    default:
      return lang::kNoId;
  }
  auto found = ids->find(name);
  return found == ids->end() ? lang::kNoId : found->second;
}

std::string StageKeys::selection_key(lang::Id actor, lang::Id group) const {
  return "actor." + actors_[actor] + ".selection." + groups_[group];
}
std::string StageKeys::script_key(lang::Id actor, lang::Id group) const {
  return "actor." + actors_[actor] + ".script." + groups_[group];
}
std::string StageKeys::steering_key(lang::Id actor) const {
  return "actor." + actors_[actor] + ".steering";
}
namespace {

// The most mouth shapes an utterance's value may give: some 15 a second, for an hour.
constexpr std::size_t kMaxMouthShapes = 65536;

// The utterance of `actor` that an `actor.<A>.speech` value says, or nothing.
std::optional<world::Change> speech_change(lang::Id actor, const json& doc) {
  const auto t = number(doc, "t"), seconds = number(doc, "seconds");
  auto mouth = doc.find("mouth");
  if (!t || !seconds || *seconds < 0 || mouth == doc.end() || !mouth->is_array() ||
      mouth->size() > kMaxMouthShapes) {
    return std::nullopt;
  }
  auto shapes = std::make_shared<std::vector<anim::MouthShape>>();
  shapes->reserve(mouth->size());
  for (const json& shape : *mouth) {
    if (!shape.is_array() || shape.size() != 2 || !shape[0].is_number() || !shape[1].is_number()) {
      return std::nullopt;
    }
    const double at = shape[0].get<double>(), open = shape[1].get<double>();
    // In time order, within the utterance, and open from 0 to 1 (anim::Body::speak's terms).
    if (!std::isfinite(at) || at < 0 || at > *seconds || !(open >= 0 && open <= 1) ||
        (!shapes->empty() && at < shapes->back().t)) {
      return std::nullopt;
    }
    shapes->push_back({at, static_cast<float>(open)});
  }
  return world::SpeechChange{actor, *t, *seconds, std::move(shapes)};
}

}  // namespace

std::string StageKeys::speech_key(lang::Id actor) const {
  return "actor." + actors_[actor] + ".speech";
}
std::string StageKeys::finished_key(lang::Id actor, lang::Id script) const {
  return "actor." + actors_[actor] + ".finished." + scripts_[script];
}
std::string StageKeys::property_key(const mind::PropertyKey& key) const {
  std::string out = object_segment(key.owner) + ".property." + encoded_symbol(key.name);
  if (key.argument.kind != lang::ObjectKind::none && kind_word(key.argument.kind)) {
    out += '.';
    out += object_segment(key.argument);
  }
  return out;
}

std::string StageKeys::holder_key(lang::Id prop) const { return "holder." + actors_[prop]; }

std::string StageKeys::selection_value(const anim::SelectionEvent& selection,
                                       const std::optional<anim::InstanceRecord>& instance) const {
  json out = {{"t", selection.time},
              {"action", scene_.names.text(scene_.actions[selection.action].name)},
              {"release", selection.release}};
  if (selection.has_target) {
    out["target"] = {selection.target.x, selection.target.y, selection.target.z};
  }
  if (instance) {
    out["instance"] = instance->number;
    out["since"] = instance->start;
    out["begun"] = instance->begun;
  }
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string StageKeys::script_value(lang::Id script) const {
  json out = {{"script", nullptr}};
  if (script != lang::kNoId) out["script"] = scene_.names.text(scene_.scripts[script].name);
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string StageKeys::steering_value(const anim::SteeringEvent& steering) const {
  json out = {{"t", steering.time},
              {"speed", steering.speed},
              {"turning", steering.turn_rate * 180 / std::numbers::pi}};
  return out.dump();
}

std::string StageKeys::finished_value(double time) const { return json{{"t", time}}.dump(); }

std::string StageKeys::speech_value(const world::SpeechChange& speech) const {
  json mouth = json::array();
  for (const anim::MouthShape& shape : *speech.mouth) {
    // The float's shortest text (0.4, not 0.4000000059604645), which reads back as the same float.
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, shape.open).ptr;
    double open = 0;
    std::from_chars(text, end, open);
    mouth.push_back({shape.t, open});
  }
  return json{{"t", speech.start}, {"seconds", speech.seconds}, {"mouth", std::move(mouth)}}.dump();
}

std::string StageKeys::property_value(const mind::Value& value) const {
  json v;
  switch (value.kind) {
    case mind::Value::Kind::nothing:
      break;
    case mind::Value::Kind::number:
      v = value.number;
      break;
    case mind::Value::Kind::text:
      v = scene_.names.text(value.text());
      break;
    case mind::Value::Kind::object: {
      const lang::ObjectRef object = value.object();
      const char* kind = kind_word(object.kind);
      if (kind) v = json{{kind, std::string(scene_.names.text(name_of(scene_, object)))}};
      break;
    }
    case mind::Value::Kind::position:
      v = json{{"position", {value.position.x, value.position.y, value.position.z}}};
      break;
  }
  json out = {{"value", v}};
  if (!node_.empty()) out["node"] = node_;
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string StageKeys::holder_value(lang::Id holder, double time) const {
  json out = {{"holder", nullptr}, {"t", time}};
  if (holder != lang::kNoId) out["holder"] = scene_.names.text(scene_.actors[holder].name);
  if (!node_.empty()) out["node"] = node_;
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

namespace {

// {"script":"Listen To Joke"}: an object as a property's value spells it; null for none.
json object_json(const lang::Scene& scene, lang::ObjectRef object) {
  const char* kind = kind_word(object.kind);
  if (!kind || object.id == lang::kNoId) return nullptr;
  return json{{kind, std::string(scene.names.text(name_of(scene, object)))}};
}

}  // namespace

std::string StageKeys::cue_value(const world::RemoteCue& cue) const {
  json out = {{"what", object_json(scene_, cue.what)},
              {"it", object_json(scene_, cue.it)},
              {"by", cue.by == lang::kNoId
                         ? json(nullptr)
                         : json(std::string(scene_.names.text(scene_.actors[cue.by].name)))}};
  return out.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<world::RemoteCue> StageKeys::decode_cue(lang::Id actor,
                                                      std::string_view value) const {
  const json doc = json::parse(value, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  // An object `{"kind":"name"}` of the scene, or none for null (when `optional`).
  auto object = [&](const char* field, bool optional) -> std::optional<lang::ObjectRef> {
    auto at = doc.find(field);
    if (at == doc.end() || at->is_null()) {
      return optional ? std::optional<lang::ObjectRef>(lang::ObjectRef{}) : std::nullopt;
    }
    if (!at->is_object() || at->size() != 1 || !at->begin().value().is_string()) {
      return std::nullopt;
    }
    const std::optional<lang::ObjectKind> kind = kind_of(at->begin().key());
    if (!kind) return std::nullopt;
    const lang::Id id = lookup(*kind, at->begin().value().get<std::string>());
    if (id == lang::kNoId) return std::nullopt;
    return lang::ObjectRef{*kind, id};
  };
  const std::optional<lang::ObjectRef> what = object("what", false), it = object("it", true);
  if (!what || !it) return std::nullopt;
  if (what->kind != lang::ObjectKind::script && what->kind != lang::ObjectKind::action) {
    return std::nullopt;
  }
  world::RemoteCue cue{actor, *what, *it, lang::kNoId};
  if (auto by = doc.find("by"); by != doc.end() && by->is_string()) {
    cue.by = lookup(lang::ObjectKind::actor, by->get<std::string>());
    if (cue.by == lang::kNoId) return std::nullopt;
  }
  return cue;
}

std::optional<world::Change> StageKeys::decode(std::string_view key, std::string_view value,
                                               bool* here) {
  if (here) *here = false;
  const std::vector<std::string_view> parts = split(key);
  if (parts.size() < 2) return std::nullopt;
  const json doc = json::parse(value, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  if (here && !node_.empty()) {
    auto node = doc.find("node");
    *here = node != doc.end() && node->is_string() && node->get_ref<const std::string&>() == node_;
  }
  if (parts[0] == "holder") {
    const std::optional<std::string> prop_name = decode_name(parts[1]);
    const auto t = number(doc, "t");
    auto holder = doc.find("holder");
    if (parts.size() != 2 || !prop_name || !t || holder == doc.end()) return std::nullopt;
    world::HolderChange change{lookup(lang::ObjectKind::actor, *prop_name), lang::kNoId, *t,
                               lang::kNoId};
    if (change.prop == lang::kNoId) return std::nullopt;
    if (holder->is_string()) {
      change.holder = lookup(lang::ObjectKind::actor, holder->get<std::string>());
      if (change.holder == lang::kNoId) return std::nullopt;
    } else if (!holder->is_null()) {
      return std::nullopt;
    }
    return change;
  }
  if (parts.size() < 3) return std::nullopt;
  const std::optional<lang::ObjectKind> owner_kind = kind_of(parts[0]);
  const std::optional<std::string> owner_name = decode_name(parts[1]);
  if (!owner_kind || !owner_name) return std::nullopt;
  const lang::Id owner = lookup(*owner_kind, *owner_name);
  if (owner == lang::kNoId) return std::nullopt;
  const std::string_view what = parts[2];

  if (what == "property" && (parts.size() == 4 || parts.size() == 6)) {
    const std::optional<std::string> name = decode_name(parts[3]);
    if (!name) return std::nullopt;
    world::PropertyChange change;
    change.key.owner = {*owner_kind, owner};
    change.key.name = scene_.names.intern(*name);
    if (parts.size() == 6) {
      const std::optional<lang::ObjectKind> kind = kind_of(parts[4]);
      const std::optional<std::string> argument = decode_name(parts[5]);
      if (!kind || !argument) return std::nullopt;
      const lang::Id id = lookup(*kind, *argument);
      if (id == lang::kNoId) return std::nullopt;
      change.key.argument = {*kind, id};
    }
    auto v = doc.find("value");
    if (v == doc.end()) return std::nullopt;
    if (v->is_number()) {
      change.value = mind::Value::of(v->get<double>());
    } else if (v->is_boolean()) {
      change.value = mind::Value::of(v->get<bool>() ? 1.0 : 0.0);
    } else if (v->is_string()) {
      const std::string& text = v->get_ref<const std::string&>();
      if (utf8::find_invalid(text) != std::string::npos) return std::nullopt;
      change.value = mind::Value::of(scene_.names.intern(text));
    } else if (v->is_object() && v->size() == 1) {
      const auto only = v->begin();
      const std::string& field = only.key();
      const json& inner = only.value();
      if (field == "position") {
        std::optional<lang::Vec3> at = vec3(inner);
        if (!at) return std::nullopt;
        change.value = mind::Value::at(*at);
      } else {
        const std::optional<lang::ObjectKind> kind = kind_of(field);
        if (!kind || !inner.is_string()) return std::nullopt;
        const lang::Id id = lookup(*kind, inner.get<std::string>());
        if (id == lang::kNoId) return std::nullopt;
        change.value = mind::Value::of(lang::ObjectRef{*kind, id});
      }
    } else if (!v->is_null()) {
      return std::nullopt;
    }
    return change;
  }

  if (*owner_kind != lang::ObjectKind::actor) return std::nullopt;
  if (what == "steering" && parts.size() == 3) {
    const auto t = number(doc, "t"), speed = number(doc, "speed"), turning = number(doc, "turning");
    if (!t || !speed || !turning) return std::nullopt;
    return world::SteeringChange{owner, {*t, *speed, *turning * std::numbers::pi / 180}};
  }
  if (what == "speech" && parts.size() == 3) return speech_change(owner, doc);
  if (parts.size() != 4) return std::nullopt;
  const std::optional<std::string> last = decode_name(parts[3]);
  if (!last) return std::nullopt;
  if (what == "selection") {
    const lang::Id group = lookup(lang::ObjectKind::group, *last);
    const auto t = number(doc, "t");
    auto action = doc.find("action");
    if (group == lang::kNoId || !t || action == doc.end() || !action->is_string()) {
      return std::nullopt;
    }
    world::SelectionChange change{owner, group, {}, {}};
    change.selection.action = lookup(lang::ObjectKind::action, action->get<std::string>());
    if (change.selection.action == lang::kNoId ||
        scene_.actions[change.selection.action].group != group) {
      return std::nullopt;
    }
    change.selection.time = *t;
    auto release = doc.find("release");
    change.selection.release =
        release != doc.end() && release->is_boolean() && release->get<bool>();
    if (auto target = doc.find("target"); target != doc.end()) {
      std::optional<lang::Vec3> at = vec3(*target);
      if (!at) return std::nullopt;
      change.selection.has_target = true;
      change.selection.target = *at;
    }
    auto instance = doc.find("instance"), begun = doc.find("begun");
    const std::optional<double> since = number(doc, "since");
    if (instance != doc.end() && instance->is_number_unsigned() && begun != doc.end() &&
        begun->is_number_unsigned() && since) {
      change.instance =
          anim::InstanceRecord{*since, instance->get<std::uint64_t>(), begun->get<std::uint64_t>()};
    }
    return change;
  }
  if (what == "script") {
    const lang::Id group = lookup(lang::ObjectKind::group, *last);
    auto script = doc.find("script");
    if (group == lang::kNoId || script == doc.end()) return std::nullopt;
    world::ScriptChange change{owner, group, lang::kNoId};
    if (script->is_string()) {
      change.script = lookup(lang::ObjectKind::script, script->get<std::string>());
      if (change.script == lang::kNoId) return std::nullopt;
    } else if (!script->is_null()) {
      return std::nullopt;
    }
    return change;
  }
  if (what == "finished") {
    const lang::Id script = lookup(lang::ObjectKind::script, *last);
    if (script == lang::kNoId) return std::nullopt;
    return world::FinishedChange{owner, script};
  }
  return std::nullopt;
}

}  // namespace improv::net
