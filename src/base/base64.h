#pragma once
// Base64 (RFC 4648, with padding): bytes as text, where only text may go (a JSON string, which
// must be UTF-8, carrying a binary model file).

#include <optional>
#include <string>
#include <string_view>

namespace improv::base64 {

std::string encode(std::string_view bytes);
// The bytes `text` encodes, or nothing when it is not well-formed base64 (a character outside
// the alphabet, a length that is not a multiple of 4, padding anywhere but the end).
std::optional<std::string> decode(std::string_view text);

}  // namespace improv::base64
