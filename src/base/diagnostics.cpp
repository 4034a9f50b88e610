#include "base/diagnostics.h"

#include <fmt/format.h>

#include <algorithm>
#include <tuple>

#include "base/utf8.h"

namespace improv {
namespace {

constexpr std::string_view kEllipsis = "…";

// The length of the character at text[at] as rendering steps over it: a well-formed character,
// or one byte that is not UTF-8.
std::size_t step(std::string_view text, std::size_t at) {
  return std::max<std::size_t>(1, utf8::char_length(text, at));
}

// Appends the character at text[at] as it is safe to show: itself, a tab, or U+FFFD for a
// control character or a byte that is not UTF-8.
std::size_t append_shown(std::string& out, std::string_view text, std::size_t at) {
  std::size_t length = utf8::char_length(text, at);
  auto byte = static_cast<unsigned char>(text[at]);
  if (length == 0 || (byte < 0x20 && byte != '\t') || byte == 0x7f) {
    out += utf8::kReplacement;
    return 1;
  }
  out.append(text, at, length);
  return length;
}

// `text` as it is safe to show, cut at a character with "…" after `max_bytes`.
void append_bounded(std::string& out, std::string_view text, std::size_t max_bytes) {
  std::size_t at = 0;
  while (at < text.size() && at + step(text, at) <= max_bytes) at += append_shown(out, text, at);
  if (at < text.size()) out += kEllipsis;
}

// The source line, and under it a caret at byte `caret` (0-based), each after two spaces. A line
// wider than `columns` characters is shown only around the caret, with "…" where it is cut;
// tabs stay so that the caret lines up in any editor or terminal.
void append_excerpt(std::string& out, std::string_view line, std::size_t caret,
                    std::size_t columns) {
  std::size_t total = 0, caret_column = 0;
  for (std::size_t at = 0; at < line.size(); at += step(line, at)) {
    if (at < caret) ++caret_column;
    ++total;
  }
  std::size_t first = 0, last = total;
  if (total > columns) {
    first = caret_column > columns / 2 ? caret_column - columns / 2 : 0;
    last = std::min(total, first + columns);
    first = last - columns;
  }
  std::string marks = "  ";
  out += "  ";
  if (first > 0) {
    out += kEllipsis;
    marks += ' ';
  }
  std::size_t column = 0;
  for (std::size_t at = 0; at < line.size() && column < last; at += step(line, at), ++column) {
    if (column < first) continue;
    append_shown(out, line, at);
    if (column < caret_column) marks += line[at] == '\t' ? '\t' : ' ';
  }
  if (last < total) out += kEllipsis;
  out += '\n';
  out += marks;
  out += "^\n";
}

}  // namespace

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
  std::string out;
  bool in_file = d.pos.file != SourcePos::kNoFile && d.pos.file < sources.size();
  if (in_file) {
    const SourceFile& file = sources.file(d.pos.file);
    append_bounded(out, file.path(), file.path().size());
    out += fmt::format(":{}:{}: ", d.pos.line, d.pos.column);
  }
  out += severity;
  out += ": ";
  append_bounded(out, d.message, kMaxMessageBytes);
  out += '\n';
  if (!in_file) return out;
  const SourceFile& file = sources.file(d.pos.file);
  std::string_view line = file.line(d.pos.line);
  if (line.empty() && d.pos.line > file.line_count()) return out;
  append_excerpt(out, line, d.pos.column - 1, kMaxQuotedColumns);
  return out;
}

std::string Diagnostics::render(const SourceSet& sources, const RenderLimits& limits) const {
  // Each error or warning with the notes that follow it, in file order and within a file in
  // line order (a pass that finds an error late must not show it first); reports at one
  // position keep the order they came in. Notes before any error stand alone.
  auto slot_of = [&](const Diagnostic& d) {
    return d.pos.file < sources.size() ? std::size_t{d.pos.file} : sources.size();
  };
  struct Entry {
    std::size_t first, end;
  };
  std::vector<Entry> entries;
  for (std::size_t i = 0; i < diagnostics_.size(); ++i) {
    if (diagnostics_[i].severity == Severity::note && !entries.empty()) {
      entries.back().end = i + 1;
    } else {
      entries.push_back({i, i + 1});
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [&](const Entry& a, const Entry& b) {
    const Diagnostic &x = diagnostics_[a.first], &y = diagnostics_[b.first];
    return std::tuple(slot_of(x), x.pos.line, x.pos.column) <
           std::tuple(slot_of(y), y.pos.line, y.pos.column);
  });
  // Per file id, how many were shown and how many were not; the last slot is for no file.
  std::vector<int> shown(sources.size() + 1, 0), hidden(sources.size() + 1, 0);
  std::string out;
  for (const Entry& entry : entries) {
    const Diagnostic& lead = diagnostics_[entry.first];
    bool show = true;
    if (lead.severity != Severity::note) {
      std::size_t slot = slot_of(lead);
      show = limits.max_per_file <= 0 || shown[slot] < limits.max_per_file;
      ++(show ? shown : hidden)[slot];
    }
    if (!show) continue;
    for (std::size_t i = entry.first; i < entry.end; ++i) out += render(diagnostics_[i], sources);
  }
  for (std::size_t slot = 0; slot < hidden.size(); ++slot) {
    if (hidden[slot] == 0) continue;
    if (slot < sources.size()) {
      append_bounded(out, sources.file(slot).path(), sources.file(slot).path().size());
      out += ": ";
    }
    out += fmt::format("too many errors ({} more not shown)", hidden[slot]);
    append_bounded(out, limits.more_hint, limits.more_hint.size());
    out += '\n';
  }
  return out;
}

std::uint32_t extent_end(std::string_view line, std::uint32_t column) {
  std::size_t at = column > 0 ? column - 1 : 0;
  if (at >= line.size()) return column;
  if (line[at] == '"') {
    std::size_t close = line.find('"', at + 1);
    return static_cast<std::uint32_t>((close == std::string_view::npos ? line.size() : close + 1) +
                                      1);
  }
  std::size_t end = at;
  auto word = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '\'' || c == '/' || static_cast<unsigned char>(c) >= 0x80;
  };
  while (end < line.size() && word(line[end])) ++end;
  if (end == at) end = at + std::max<std::size_t>(utf8::char_length(line, at), 1);
  return static_cast<std::uint32_t>(end + 1);
}

}  // namespace improv
