#include "base/diagnostics.h"

#include <fmt/format.h>

namespace improv {

void Diagnostics::error(SourcePos pos, std::string message) {
  diagnostics_.push_back({Severity::error, pos, std::move(message)});
  ++error_count_;
}

void Diagnostics::warning(SourcePos pos, std::string message) {
  diagnostics_.push_back({Severity::warning, pos, std::move(message)});
}

void Diagnostics::note(SourcePos pos, std::string message) {
  diagnostics_.push_back({Severity::note, pos, std::move(message)});
}

std::string Diagnostics::render(const Diagnostic& d, const SourceSet& sources) {
  static constexpr const char* kSeverity[] = {"error", "warning", "note"};
  const char* severity = kSeverity[static_cast<int>(d.severity)];
  if (d.pos.file == SourcePos::kNoFile || d.pos.file >= sources.size()) {
    return fmt::format("{}: {}\n", severity, d.message);
  }
  const SourceFile& file = sources.file(d.pos.file);
  std::string out =
      fmt::format("{}:{}:{}: {}: {}\n", file.path(), d.pos.line, d.pos.column, severity, d.message);
  std::string_view line = file.line(d.pos.line);
  if (line.empty() && d.pos.line > file.line_count()) return out;
  out += "  ";
  out += line;
  out += "\n  ";
  // Keep tabs so the caret lines up under the same column in any editor or terminal.
  for (std::uint32_t i = 0; i + 1 < d.pos.column && i < line.size(); ++i) {
    out += line[i] == '\t' ? '\t' : ' ';
  }
  out += "^\n";
  return out;
}

std::string Diagnostics::render(const SourceSet& sources) const {
  std::string out;
  for (const Diagnostic& d : diagnostics_) out += render(d, sources);
  return out;
}

}  // namespace improv
