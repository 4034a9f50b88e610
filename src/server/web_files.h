#pragma once
// The page's files as the viewer server serves them: regular files inside the web root (web/),
// and nothing else, however a request spells its path. A target is a plain path of names —
// letters, digits and `._~@+-` — with no empty, `.` or dot-led segment, no percent-encoding and
// no backslash; it is then resolved through every symlink and must still lie inside the root.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace improv::server {

class WebFiles {
 public:
  // The files under `root` (resolved once; a root that does not exist serves nothing).
  explicit WebFiles(const std::filesystem::path& root);

  // The file that a request target (`/`, `/index.html`, `/viewer.js?v=2`) names, as a canonical
  // path inside the root; nothing when the target is not a plain path or names no regular file
  // there. `/` is `/index.html`.
  std::optional<std::filesystem::path> resolve(std::string_view target) const;

  // The file's bytes, or nothing when it cannot be read (or holds more than kMaxFileBytes).
  static std::optional<std::string> read(const std::filesystem::path& file);

  // The Content-Type of a file of the page, by its extension.
  static std::string_view content_type(const std::filesystem::path& file);

 private:
  std::filesystem::path root_;  // canonical; empty when the root does not exist
};

}  // namespace improv::server
