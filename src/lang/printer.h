#pragma once
// The printer: an ast::File back to canonical Improv text. Parsing what it prints gives the
// same tree again (the round trip the tests check), so tools can rewrite scenes safely.

#include <string>

#include "lang/ast.h"

namespace improv::lang {

std::string print(const ast::File& file);
// One declaration of `file`: the one of `kind` at `index` in its vector (an entry of its order).
std::string print(const ast::File& file, ast::File::Kind kind, std::uint32_t index);
std::string print(const ast::Command& command);
std::string print(const ast::Condition& condition);
std::string print(const ast::Expr& expr);
// A name's text as the language quotes it: in double quotes, `"` and `\` escaped.
std::string quoted(std::string_view text);

}  // namespace improv::lang
