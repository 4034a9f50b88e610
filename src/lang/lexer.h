#pragma once
// The lexer: source text to tokens. Line breaks carry no meaning; `--` starts a comment that
// runs to the end of the line.

#include <string>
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

}  // namespace improv::lang
