#include "io/motion_files.h"

#include <fmt/format.h>

#include <filesystem>

#include "base/read_file.h"

namespace improv::io {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return text;
}

// Whether `uri`, named by a glTF file, is a plain relative path inside the file's folder: no
// scheme, no root, no `..`, no backslash.
bool inside_folder(const std::string& uri) {
  if (uri.empty() || uri.front() == '/' || uri.find('\\') != std::string::npos ||
      uri.find(':') != std::string::npos) {
    return false;
  }
  for (const auto& segment : std::filesystem::path(uri)) {
    if (segment == "..") return false;
  }
  return true;
}

}  // namespace

std::string MotionFiles::resolve_path(std::string_view path, SourcePos at) const {
  std::filesystem::path p{std::string(path)};
  if (p.is_relative() && at.file < sources_.size()) {
    p = std::filesystem::path(sources_.file(at.file).path()).parent_path() / p;
  }
  return p.lexically_normal().string();
}

std::optional<std::string> MotionFiles::bytes(const std::string& resolved, std::string& why) const {
  if (files_) {
    if (auto text = files_->find(lang::canonical_path(resolved)); text != files_->end()) {
      return text->second;
    }
    why = "it is not one of the scene's files";
    return std::nullopt;
  }
  Diagnostics reason;
  std::optional<std::string> text = read_file(resolved, {}, reason, kMaxMotionFileBytes);
  if (!text) {
    why = reason.all().empty() ? "it cannot be read" : reason.all().front().message;
    if (auto at = why.find(": "); why.rfind("cannot read ", 0) == 0 && at != std::string::npos) {
      why = why.substr(at + 2);  // "cannot read PATH: no such file" → "no such file"
    }
  }
  return text;
}

std::shared_ptr<const motion::Imported> MotionFiles::read(std::string_view path, SourcePos at,
                                                          Diagnostics& diagnostics) {
  const std::string resolved = resolve_path(path, at);
  if (auto it = read_.find(resolved); it != read_.end()) {
    if (!it->second) diagnostics.error(at, fmt::format("cannot import {} (see above)", path));
    return it->second;
  }
  const std::string extension = lower(std::filesystem::path(resolved).extension().string());
  std::shared_ptr<const motion::Imported> imported;
  if (extension == ".bvh") {
    std::optional<motion::Clip> clip;
    if (!files_) {
      clip = read_bvh_file(resolved, at, sources_, diagnostics, limits_);
    } else if (auto text = files_->find(lang::canonical_path(resolved)); text != files_->end()) {
      const std::uint32_t file = sources_.add(resolved, text->second);
      clip = read_bvh(file, sources_.file(file).text(), diagnostics, limits_);
    } else {
      diagnostics.error(at, fmt::format("{} is not one of the scene's files", path));
    }
    if (clip) {
      motion::Imported bvh;
      bvh.clips.push_back(std::make_shared<const motion::Clip>(std::move(*clip)));
      imported = std::make_shared<const motion::Imported>(std::move(bvh));
    }
  } else if (extension == ".glb" || extension == ".gltf") {
    std::string why;
    if (std::optional<std::string> text = bytes(resolved, why)) {
      // In the sources, so that a live reload watches it and a stage on NATS carries it.
      const std::uint32_t file = sources_.add(resolved, std::move(*text));
      const std::filesystem::path folder = std::filesystem::path(resolved).parent_path();
      FileReader read_uri = [&](const std::string& uri,
                                std::string& refused) -> std::optional<std::string> {
        if (!inside_folder(uri)) {
          refused = "a model's files must lie in its folder, named by a relative path";
          return std::nullopt;
        }
        const std::string named = (folder / uri).lexically_normal().string();
        std::optional<std::string> text = bytes(named, refused);
        if (text) sources_.add(named, *text);
        return text;
      };
      if (auto gltf = read_gltf(path, sources_.file(file).text(), read_uri, at, diagnostics)) {
        imported = std::make_shared<const motion::Imported>(std::move(*gltf));
      }
    } else {
      diagnostics.error(at, fmt::format("cannot import {}: {}", path, why));
    }
  } else {
    diagnostics.error(at, fmt::format("cannot import {}: motion is read from BVH files (.bvh) and "
                                      "glTF files (.glb, .gltf); an FBX file can be converted to "
                                      "glTF with Blender or FBX2glTF",
                                      path));
  }
  read_.emplace(resolved, imported);
  return imported;
}

}  // namespace improv::io
