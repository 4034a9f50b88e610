#pragma once
// A file's canonical text (the printer's), keeping its comments. The printer writes trees, and
// trees hold no comments, so the comments between declarations are put back before the
// declaration they precede (those after the last one at the end). A comment inside a
// declaration has no place in the printed text, so such a file is not formatted rather than
// lose it.

#include <optional>
#include <string>

#include "base/diagnostics.h"
#include "base/source.h"

namespace improv::lang {

// The canonical text of `text` (a whole file named `path`), or nothing when it has syntax
// errors or a comment inside a declaration; the reasons go to `diagnostics`, positioned in the
// file that `sources` is given.
std::optional<std::string> format_source(std::string path, std::string text, SourceSet& sources,
                                         Diagnostics& diagnostics);

}  // namespace improv::lang
