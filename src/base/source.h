#pragma once
// Source text the way diagnostics need it: files by id, positions as line and column.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace improv {

// A place in a source file. Lines and columns count from 1; column counts bytes. A position
// with file == kNoFile (the default) names no file, e.g. a directive typed by a user.
struct SourcePos {
  static constexpr std::uint32_t kNoFile = 0xffffffffu;
  std::uint32_t file = kNoFile;
  std::uint32_t line = 1;
  std::uint32_t column = 1;
};

// One loaded file (or a string given a name, like "<directive>"). Owns its text.
class SourceFile {
 public:
  SourceFile(std::string path, std::string text);

  const std::string& path() const { return path_; }
  std::string_view text() const { return text_; }
  // The text of line `line` (1-based) without its line break; empty outside the file.
  std::string_view line(std::uint32_t line) const;
  std::uint32_t line_count() const { return static_cast<std::uint32_t>(line_starts_.size()); }

 private:
  std::string path_;
  std::string text_;
  std::vector<std::uint32_t> line_starts_;  // byte offset of each line's first character
};

// All files of one load. Ids are stable indices; files are never removed.
class SourceSet {
 public:
  std::uint32_t add(std::string path, std::string text);
  const SourceFile& file(std::uint32_t id) const { return *files_[id]; }
  std::uint32_t size() const { return static_cast<std::uint32_t>(files_.size()); }

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;  // unique_ptr: text views stay valid on add
};

}  // namespace improv
