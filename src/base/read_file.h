#pragma once
// Reading a file an author names (a scene, an `include`, a file of directives): regular files
// only, and never more than kMaxFileBytes, so no name (`/dev/zero`, a pipe, a folder) can make
// Improv read without end or wait for ever.

#include <cstddef>
#include <optional>
#include <string>

#include "base/diagnostics.h"

namespace improv {

// The most a file Improv reads may hold: 16 MiB (a 100,000-line scene is about 3 MiB).
inline constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;

// Motion and model files from animation tools (a long motion-capture take) may be larger.
inline constexpr std::size_t kMaxMotionFileBytes = std::size_t{256} << 20;

// The whole text of the regular file at `path`, or nothing after reporting at `at` why not:
// "cannot read PATH: no such file" (or: it is a folder, it is not a regular file, it is larger
// than `max_bytes` (16 MiB), or the system's reason). Reads at most max_bytes + 1 bytes whatever
// the file is, and opens it without blocking, so a file swapped for a pipe after the check does
// not hang the reader.
std::optional<std::string> read_file(const std::string& path, SourcePos at,
                                     Diagnostics& diagnostics,
                                     std::size_t max_bytes = kMaxFileBytes);

}  // namespace improv
