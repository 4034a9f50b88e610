#pragma once
// The parser: one recursive-descent parser for the whole Improv language, tokens to ast::File.
// Syntax errors are reported to the Diagnostics and the parser resynchronises at the next
// top-level declaration, so one pass reports every error of a file.

#include <vector>

#include "base/diagnostics.h"
#include "lang/ast.h"
#include "lang/token.h"

namespace improv::lang {

// Parses a whole file. `tokens` must end with TokenKind::end (as lex() returns them).
ast::File parse_file(const std::vector<Token>& tokens, std::uint32_t file_id,
                     Diagnostics& diagnostics);

// Parses a sequence of clause commands, as a directive or a widget sends them
// (`"Wave_left"`, `set my "mood" to .3`, `do "Tell Joke"`). Empty on a syntax error.
std::vector<ast::CommandPtr> parse_commands(const std::vector<Token>& tokens,
                                            Diagnostics& diagnostics);

}  // namespace improv::lang
