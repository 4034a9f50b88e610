#pragma once
// JSON text the way the trace writes it (docs/TRACE.md), for every writer of the same messages:
// the trace, the viewer's inspector.

#include <string>
#include <string_view>

#include "lang/scene.h"
#include "mind/environment.h"

namespace improv::world::json {

// `text` as a JSON string, quotes included. Whatever the bytes, the result is valid JSON: control
// characters are escaped and each byte that is not UTF-8 becomes \ufffd (U+FFFD).
void quote(std::string& out, std::string_view text);
// The shortest text that reads back as `value`; null when it is not finite; never -0.
void number(std::string& out, double value);
// The name of a scene object ("" for none).
std::string_view name_of(const lang::Scene& scene, lang::ObjectRef ref);
// A property value: null, a number, a string (texts and objects by name) or [x, y, z].
void value(std::string& out, const lang::Scene& scene, const mind::Value& v);

}  // namespace improv::world::json
