#pragma once
// Errors an author can act on: every one names file, line and column, and renders the way
// compilers print them (FILE:LINE:COL: error: MESSAGE, the source line, a caret) so editors can
// jump there. Errors caused by input are values collected here, never exceptions.
//
// Rendering is bounded whatever the input, the way compilers bound theirs: a file shows at most
// RenderLimits::max_per_file diagnostics and then one line saying how many more there are, a
// message shows at most kMaxMessageBytes, and a source line at most kMaxQuotedColumns around the
// caret. The rendered text is always valid UTF-8 with no control characters but tabs and line
// breaks (anything else shows as U+FFFD), so it is safe on a terminal and in JSON.

#include <string>
#include <string_view>
#include <vector>

#include "base/source.h"

namespace improv {

enum class Severity { error, warning, note };

struct Diagnostic {
  Severity severity = Severity::error;
  SourcePos pos;
  std::string message;
};

// How much of a report Diagnostics::render writes.
struct RenderLimits {
  // Errors and warnings shown per file, the first in line order (those without a file count as
  // one more file); a note is shown when the diagnostic it follows is. After them comes one line
  // per file that had more: "FILE: too many errors (N more not shown)" and `more_hint`. 0: show
  // every one.
  int max_per_file = 20;
  // Appended to each "too many errors" line, e.g. "; --max-errors N shows more".
  std::string_view more_hint;
};

// The byte column just past the word or quoted name that starts at byte column `column` of
// `line` (at least one character past it): how far an editor underlines a diagnostic.
std::uint32_t extent_end(std::string_view line, std::uint32_t column);

class Diagnostics {
 public:
  // A message longer than this is cut (at a character, with "…") when rendered.
  static constexpr std::size_t kMaxMessageBytes = 300;
  // A source line wider than this is quoted only around the caret, with "…" where it is cut.
  static constexpr std::size_t kMaxQuotedColumns = 120;

  void error(SourcePos pos, std::string message);
  void warning(SourcePos pos, std::string message);
  void note(SourcePos pos, std::string message);

  // Counts every error reported, shown or not.
  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return diagnostics_; }

  // The diagnostics in file order and, within a file, in line and column order (each error or
  // warning with the notes reported after it), each with its source line and a caret, within
  // `limits`: e.g. `render(sources, {.max_per_file = 3})` for a reply that must stay small.
  // Each diagnostic renders to at most about 1 KB plus its file's path.
  std::string render(const SourceSet& sources, const RenderLimits& limits = {}) const;
  // One diagnostic (with the caps on its message and source line).
  static std::string render(const Diagnostic& diagnostic, const SourceSet& sources);

 private:
  std::vector<Diagnostic> diagnostics_;
  int error_count_ = 0;
};

}  // namespace improv
