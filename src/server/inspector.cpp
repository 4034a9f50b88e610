#include "server/inspector.h"

#include <cmath>
#include <numbers>

#include "world/json.h"

namespace improv::server {
namespace {

using world::json::number;
using world::json::quote;

// Weights and DOFs to four places: enough to see, and short.
void rounded(std::string& out, float value) { number(out, std::round(value * 1e4) / 1e4); }

// The text of the clause that starts at `pos`: its braces and what they hold (to the end of the
// line for an unbraced clause), on one line, at most kClauseText bytes.
constexpr std::size_t kClauseText = 160;

std::string clause_text(const SourceFile& file, const SourcePos& pos) {
  std::string_view text = file.text();
  std::string_view line = file.line(pos.line);
  std::size_t at = static_cast<std::size_t>(line.data() - text.data()) + pos.column - 1;
  std::string out;
  int depth = 0;
  bool quoted = false, braced = at < text.size() && text[at] == '{';
  for (std::size_t i = at; i < text.size() && out.size() < kClauseText; ++i) {
    char c = text[i];
    if (!braced && c == '\n') break;
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (c == ' ' && !out.empty() && out.back() == ' ') continue;
    out += c;
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (c == '{') ++depth;
    if (c == '}' && --depth == 0) break;
  }
  if (out.size() >= kClauseText) {  // cut on a character's first byte: the text stays UTF-8
    while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
    if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
    out += "…";
  }
  return out;
}

void scripts(std::string& out, const world::Stage& stage, lang::Id actor,
             const SourceSet* sources) {
  const lang::Scene& scene = stage.scene();
  const mind::Mind& mind = stage.mind(actor);
  out += "\"scripts\":[";
  for (std::size_t i = 0; i < mind.running_count(); ++i) {
    mind::Mind::Running r = mind.running(i);
    if (i) out += ',';
    out += "{\"group\":";
    quote(out, scene.names.text(scene.groups[r.group].name));
    out += ",\"script\":";
    if (r.script == lang::kNoId) {
      out += "null}";
      continue;
    }
    const lang::Script& script = scene.scripts[r.script];
    quote(out, scene.names.text(script.name));
    out += ",\"clause\":" + std::to_string(r.clause);
    out += ",\"clauses\":" + std::to_string(script.clauses.size());
    if (r.clause < script.clauses.size()) {
      const SourcePos& pos = script.clauses[r.clause].pos;
      if (sources && pos.file < sources->size()) {
        const SourceFile& file = sources->file(pos.file);
        out += ",\"file\":";
        quote(out, file.path());
        out += ",\"line\":" + std::to_string(pos.line);
        out += ",\"text\":";
        quote(out, clause_text(file, pos));
      }
    }
    out += '}';
  }
  out += ']';
}

void weights(std::string& out, const world::Stage& stage, lang::Id actor) {
  const lang::Scene& scene = stage.scene();
  const anim::Body* body = stage.body(actor);
  out += "\"actions\":[";
  bool first = true;
  for (lang::Id g : scene.actors[actor].groups) {
    const lang::Group& group = scene.groups[g];
    if (group.kind != lang::GroupKind::actions || !body) continue;
    if (!first) out += ',';
    first = false;
    out += "{\"group\":";
    quote(out, scene.names.text(group.name));
    out += ",\"weights\":{";
    for (std::size_t m = 0; m < group.members.size(); ++m) {
      if (m) out += ',';
      quote(out, scene.names.text(scene.actions[group.members[m]].name));
      out += ':';
      rounded(out, body->weight(group.members[m]));
    }
    out += "}}";
  }
  out += ']';
}

void properties(std::string& out, const world::Stage& stage, lang::Id actor) {
  const lang::Scene& scene = stage.scene();
  mind::PropertyTable table = stage.blackboard().table();
  const lang::ObjectRef owner{lang::ObjectKind::actor, actor};
  out += "\"properties\":{";
  bool first = true;
  for (std::uint32_t id = 0; id < scene.property_slot.size(); ++id) {
    std::uint32_t slot = scene.property_slot[id];
    if (slot == lang::Scene::kNoSlot) continue;
    const mind::Value* v = table.find(owner, slot);
    if (!v || v->kind == mind::Value::Kind::nothing) continue;
    if (!first) out += ',';
    first = false;
    quote(out, scene.names.text(Symbol{id}));
    out += ':';
    world::json::value(out, scene, *v);
  }
  out += '}';
}

void dofs(std::string& out, const world::Stage& stage, lang::Id actor) {
  const anim::Body* body = stage.body(actor);
  out += "\"dofs\":{";
  bool first = true;
  for (std::size_t d = 0; body && d < body->dof_count(); ++d) {
    if (!body->dof_driven(d)) continue;
    if (!first) out += ',';
    first = false;
    quote(out, body->dof_name(d));
    out += ':';
    rounded(out, body->dof(d));
  }
  out += '}';
}

}  // namespace

std::string inspect_message(const world::Stage& stage, lang::Id actor, const SourceSet* sources) {
  std::string out = "{\"type\":\"inspect\",\"t\":";
  number(out, stage.time());
  out += ",\"actor\":";
  quote(out, stage.scene().names.text(stage.scene().actors[actor].name));
  if (const anim::Body* body = stage.body(actor)) {
    lang::Vec3 at = body->location();
    out += ",\"location\":[";
    rounded(out, static_cast<float>(at.x));
    out += ',';
    rounded(out, static_cast<float>(at.y));
    out += ',';
    rounded(out, static_cast<float>(at.z));
    out += "],\"heading\":";
    rounded(out, static_cast<float>(body->heading() * 180 / std::numbers::pi));
  }
  out += ',';
  scripts(out, stage, actor, sources);
  out += ',';
  weights(out, stage, actor);
  out += ',';
  properties(out, stage, actor);
  out += ',';
  dofs(out, stage, actor);
  out += '}';
  return out;
}

}  // namespace improv::server
