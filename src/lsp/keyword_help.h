#pragma once
// What each keyword of the language means, in a line or two of docs/LANGUAGE.md's wording, for
// the language server's hover.

#include <string_view>

namespace improv::lsp {

// The help of `keyword` (any case), or "" for a word that is no keyword.
std::string_view keyword_help(std::string_view keyword);

}  // namespace improv::lsp
