#include "server/web_files.h"

#include <algorithm>

#include "base/read_file.h"

namespace improv::server {
namespace {

namespace fs = std::filesystem;

bool plain(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '~' || c == '@' || c == '+' || c == '-';
}

// The target's path relative to the root, or nothing when it is not a plain path.
std::optional<fs::path> relative_path(std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  if (target.empty() || target == "/") target = "/index.html";
  if (target.front() != '/') return std::nullopt;
  fs::path relative;
  for (std::size_t at = 1; at <= target.size();) {
    std::size_t end = std::min(target.find('/', at), target.size());
    std::string_view segment = target.substr(at, end - at);
    if (segment.empty() || segment.front() == '.' ||
        !std::all_of(segment.begin(), segment.end(), plain)) {
      return std::nullopt;
    }
    relative /= segment;
    at = end + 1;
  }
  return relative;
}

}  // namespace

WebFiles::WebFiles(const fs::path& root) {
  std::error_code error;
  root_ = fs::canonical(root, error);
  if (error) root_.clear();
}

std::optional<fs::path> WebFiles::resolve(std::string_view target) const {
  if (root_.empty()) return std::nullopt;
  auto relative = relative_path(target);
  if (!relative) return std::nullopt;
  std::error_code error;
  fs::path file = fs::canonical(root_ / *relative, error);  // every symlink followed
  if (error) return std::nullopt;
  auto [in_root, in_file] = std::mismatch(root_.begin(), root_.end(), file.begin(), file.end());
  if (in_root != root_.end() || in_file == file.end()) return std::nullopt;  // outside the root
  if (!fs::is_regular_file(file, error)) return std::nullopt;
  return file;
}

std::optional<std::string> WebFiles::read(const fs::path& file) {
  Diagnostics ignored;  // a page's file that cannot be read is not found, whatever the reason
  return read_file(file.string(), {}, ignored);
}

std::string_view WebFiles::content_type(const fs::path& file) {
  std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  return "application/octet-stream";
}

}  // namespace improv::server
