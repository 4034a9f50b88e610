#pragma once
// UTF-8, the one encoding of scene files and of everything Improv writes (the trace, rendered
// diagnostics). One validator for every reader and writer: the lexer rejects names that are not
// UTF-8, the trace and diagnostics replace what is not UTF-8 so their output always is.

#include <cstddef>
#include <string>
#include <string_view>

namespace improv::utf8 {

// The bytes of the well-formed character that starts at `text[at]` (1 to 4), or 0 when the
// bytes there are not one: a stray continuation byte, an overlong form, a surrogate, a code
// point past U+10FFFF, a sequence cut short. `at` must be inside `text`.
std::size_t char_length(std::string_view text, std::size_t at);

// The offset of the first byte that does not start a well-formed character, or npos when all of
// `text` is UTF-8.
std::size_t find_invalid(std::string_view text);

// Appends `text` to `out` with each byte that does not start a well-formed character replaced
// by U+FFFD, the replacement character.
void append_valid(std::string& out, std::string_view text);

// How many UTF-16 code units `text` is (what editors speaking LSP count columns in): one per
// character below U+10000, two above; a byte that does not start a well-formed character counts
// as one (it shows as U+FFFD).
std::size_t utf16_length(std::string_view text);

// The byte offset in `text` of the character that starts `units` UTF-16 code units in; the size
// of `text` when it is shorter, and the character's start when `units` falls inside a surrogate
// pair.
std::size_t offset_of_utf16(std::string_view text, std::size_t units);

// U+FFFD in UTF-8.
inline constexpr std::string_view kReplacement = "\xEF\xBF\xBD";

}  // namespace improv::utf8
