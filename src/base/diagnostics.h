#pragma once
// Errors an author can act on: every one names file, line and column, and renders the way
// compilers print them (FILE:LINE:COL: error: MESSAGE, the source line, a caret) so editors can
// jump there. Errors caused by input are values collected here, never exceptions.

#include <string>
#include <vector>

#include "base/source.h"

namespace improv {

enum class Severity { error, warning, note };

struct Diagnostic {
  Severity severity = Severity::error;
  SourcePos pos;
  std::string message;
};

class Diagnostics {
 public:
  void error(SourcePos pos, std::string message);
  void warning(SourcePos pos, std::string message);
  void note(SourcePos pos, std::string message);

  bool has_errors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return diagnostics_; }

  // Every diagnostic in the order reported, each with its source line and a caret.
  std::string render(const SourceSet& sources) const;
  static std::string render(const Diagnostic& diagnostic, const SourceSet& sources);

 private:
  std::vector<Diagnostic> diagnostics_;
  int error_count_ = 0;
};

}  // namespace improv
