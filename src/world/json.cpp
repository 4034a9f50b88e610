#include "world/json.h"

#include <fmt/format.h>

#include <cmath>

#include "base/utf8.h"

namespace improv::world::json {

void quote(std::string& out, std::string_view text) {
  out += '"';
  for (std::size_t at = 0; at < text.size();) {
    char c = text[at];
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", c);
        } else if (static_cast<unsigned char>(c) >= 0x80) {
          // Whatever the bytes, the line stays JSON: a byte that is not UTF-8 becomes U+FFFD.
          std::size_t length = utf8::char_length(text, at);
          if (length == 0) {
            out += "\\ufffd";
          } else {
            out.append(text, at, length);
            at += length;
            continue;
          }
        } else {
          out += c;
        }
    }
    ++at;
  }
  out += '"';
}

void number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  if (value == 0) value = 0;  // no -0
  fmt::format_to(std::back_inserter(out), "{}", value);
}

std::string_view name_of(const lang::Scene& scene, lang::ObjectRef ref) {
  switch (ref.kind) {
    case lang::ObjectKind::action:
      return scene.names.text(scene.actions[ref.id].name);
    case lang::ObjectKind::script:
      return scene.names.text(scene.scripts[ref.id].name);
    case lang::ObjectKind::group:
      return scene.names.text(scene.groups[ref.id].name);
    case lang::ObjectKind::rule:
      return scene.names.text(scene.rules[ref.id].name);
    case lang::ObjectKind::subset:
      return scene.names.text(scene.subsets[ref.id].name);
    case lang::ObjectKind::actor:
      return scene.names.text(scene.actors[ref.id].name);
    case lang::ObjectKind::place:
      return scene.names.text(scene.places[ref.id].name);
    case lang::ObjectKind::model:
      return scene.names.text(scene.models[ref.id].name);
    case lang::ObjectKind::none:
      return "";
  }
  return "";
}

void value(std::string& out, const lang::Scene& scene, const mind::Value& v) {
  switch (v.kind) {
    case mind::Value::Kind::nothing:
      out += "null";
      break;
    case mind::Value::Kind::number:
      number(out, v.number);
      break;
    case mind::Value::Kind::text:
      quote(out, scene.names.text(v.text()));
      break;
    case mind::Value::Kind::object:
      quote(out, name_of(scene, v.object()));
      break;
    case mind::Value::Kind::position:
      out += '[';
      number(out, v.position.x);
      out += ',';
      number(out, v.position.y);
      out += ',';
      number(out, v.position.z);
      out += ']';
      break;
  }
}

}  // namespace improv::world::json
