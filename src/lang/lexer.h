#pragma once
// The lexer: source text to tokens. Line breaks carry no meaning; `--` starts a comment that
// runs to the end of the line.

#include <string>
#include <string_view>
#include <vector>

#include "base/diagnostics.h"
#include "base/source.h"
#include "lang/token.h"

namespace improv::lang {

// Tokens of `file` (whose id in its SourceSet is `file_id`), always ending with TokenKind::end.
// Malformed input (an unterminated string, a malformed number, a stray character) is reported
// to `diagnostics` and skipped, so the parser still sees the rest of the file.
std::vector<Token> lex(const SourceFile& file, std::uint32_t file_id, Diagnostics& diagnostics);

// The text of a string token without its quotes, with \" and \\ unescaped.
std::string string_value(const Token& token);

// Whether `word` may stand for a name unquoted: one word of letters, digits and `_`, not
// starting with a digit, that is no keyword (in any case), nor N0…N9 or t, which interpolants
// read as noise and time.
bool bare_name(std::string_view word);

}  // namespace improv::lang
