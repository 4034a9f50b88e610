#include "io/motion_files.h"

#include <fmt/format.h>

#include <filesystem>

namespace improv::io {

std::string MotionFiles::resolve_path(std::string_view path, SourcePos at) const {
  std::filesystem::path p{std::string(path)};
  if (p.is_relative() && at.file < sources_.size()) {
    p = std::filesystem::path(sources_.file(at.file).path()).parent_path() / p;
  }
  return p.lexically_normal().string();
}

std::shared_ptr<const motion::Clip> MotionFiles::clip(std::string_view path, SourcePos at,
                                                      Diagnostics& diagnostics) {
  const std::string resolved = resolve_path(path, at);
  if (auto it = clips_.find(resolved); it != clips_.end()) {
    if (!it->second) diagnostics.error(at, fmt::format("cannot import {} (see above)", path));
    return it->second;
  }
  std::string extension = std::filesystem::path(resolved).extension().string();
  for (char& c : extension) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  std::shared_ptr<const motion::Clip> clip;
  if (extension == ".bvh") {
    std::optional<motion::Clip> read;
    if (!files_) {
      read = read_bvh_file(resolved, at, sources_, diagnostics, limits_);
    } else if (auto text = files_->find(lang::canonical_path(resolved)); text != files_->end()) {
      const std::uint32_t file = sources_.add(resolved, text->second);
      read = read_bvh(file, sources_.file(file).text(), diagnostics, limits_);
    } else {
      diagnostics.error(at, fmt::format("{} is not one of the scene's files", path));
    }
    if (read) clip = std::make_shared<const motion::Clip>(std::move(*read));
  } else {
    diagnostics.error(at,
                      fmt::format("cannot import {}: motion is read from BVH files (.bvh)", path));
  }
  clips_.emplace(resolved, clip);
  return clip;
}

}  // namespace improv::io
