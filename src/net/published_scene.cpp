#include "net/published_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "base/base64.h"
#include "base/utf8.h"
#include "lang/prelude.h"

namespace improv::net {
namespace {

namespace fs = std::filesystem;

// A path another node may name: relative, lexically normal, inside its folder, UTF-8.
bool safe_path(const std::string& path) {
  if (path.empty() || path.size() > 1024 || utf8::find_invalid(path) != std::string_view::npos ||
      path.find('\0') != std::string::npos) {
    return false;
  }
  const fs::path p(path);
  if (p.is_absolute() || p.has_root_name() || p.lexically_normal().string() != path) return false;
  return std::none_of(p.begin(), p.end(), [](const fs::path& part) {
    return part == ".." || part == "." || part.empty();
  });
}

fs::path canonical(const std::string& path) { return fs::path(lang::canonical_path(path)); }

}  // namespace

std::string scene_digest(const SourceSet& sources) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    for (char c : sources.file(i).text()) {
      hash ^= static_cast<unsigned char>(c);
      hash *= 0x100000001b3ull;
    }
  }
  return fmt::format("{:016x}", hash);
}

std::string PublishedScene::to_json() const {
  nlohmann::json out = {{"scene", scene}, {"load", load}, {"files", nlohmann::json::array()}};
  for (const File& file : files) {
    // A file that is not UTF-8 (a binary glTF model) cannot be a JSON string: it goes as base64.
    if (utf8::find_invalid(file.text) == std::string_view::npos) {
      out["files"].push_back({{"path", file.path}, {"text", file.text}});
    } else {
      out["files"].push_back({{"path", file.path}, {"base64", base64::encode(file.text)}});
    }
  }
  return out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::optional<PublishedScene> PublishedScene::parse(std::string_view text) {
  if (text.size() > kMaxBytes) return std::nullopt;
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  auto scene = doc.find("scene"), load = doc.find("load"), files = doc.find("files");
  if (scene == doc.end() || !scene->is_string() || load == doc.end() || !load->is_array() ||
      load->empty() || files == doc.end() || !files->is_array() || files->size() > kMaxFiles) {
    return std::nullopt;
  }
  PublishedScene out;
  out.scene = scene->get<std::string>();
  for (const nlohmann::json& file : *files) {
    if (!file.is_object()) return std::nullopt;
    auto path = file.find("path"), body = file.find("text"), encoded = file.find("base64");
    if (path == file.end() || !path->is_string() ||
        (body == file.end()) == (encoded == file.end()) ||
        !safe_path(path->get_ref<const std::string&>())) {
      return std::nullopt;
    }
    if (body != file.end()) {
      if (!body->is_string()) return std::nullopt;
      out.files.push_back({path->get<std::string>(), body->get<std::string>()});
    } else {
      if (!encoded->is_string()) return std::nullopt;
      std::optional<std::string> bytes = base64::decode(encoded->get_ref<const std::string&>());
      if (!bytes) return std::nullopt;
      out.files.push_back({path->get<std::string>(), std::move(*bytes)});
    }
  }
  for (const nlohmann::json& path : *load) {
    if (!path.is_string()) return std::nullopt;
    const std::string& name = path.get_ref<const std::string&>();
    if (std::none_of(out.files.begin(), out.files.end(),
                     [&](const File& file) { return file.path == name; })) {
      return std::nullopt;  // a file to load that is not there
    }
    out.load.push_back(name);
  }
  return out;
}

Result<PublishedScene> PublishedScene::of(const SourceSet& sources,
                                          const std::vector<std::string>& load) {
  const fs::path root = canonical(load.front()).parent_path();
  auto relative = [&](const std::string& path) -> std::optional<std::string> {
    const fs::path inside = canonical(path).lexically_relative(root);
    if (!safe_path(inside.string())) return std::nullopt;
    return inside.string();
  };
  PublishedScene out;
  out.scene = scene_digest(sources);
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    const SourceFile& file = sources.file(i);
    if (file.path() == lang::kPreludePath) continue;
    std::optional<std::string> path = relative(file.path());
    if (!path) {
      return Error{ErrorKind::invalid, 0,
                   fmt::format("{} is outside {}, the folder of the scene's first file: a stage on "
                               "NATS reloads only the files in that folder",
                               file.path(), root.string())};
    }
    out.files.push_back({std::move(*path), std::string(file.text())});
  }
  for (const std::string& path : load) out.load.push_back(relative(path).value_or(path));
  if (out.files.size() > kMaxFiles) {
    return Error{ErrorKind::invalid, 0,
                 fmt::format("the scene has {} files, more than the {} a stage on NATS carries",
                             out.files.size(), kMaxFiles)};
  }
  if (const std::size_t bytes = out.to_json().size(); bytes > kMaxBytes) {
    return Error{ErrorKind::invalid, 0,
                 fmt::format("the scene's files take {} KiB, more than the {} KiB a stage on "
                             "NATS carries",
                             (bytes + 1023) / 1024, kMaxBytes / 1024)};
  }
  return out;
}

lang::FileOverlay PublishedScene::overlay(const std::string& root) const {
  lang::FileOverlay texts;
  for (const File& file : files) {
    texts[lang::canonical_path((fs::path(root) / file.path).string())] = file.text;
  }
  return texts;
}

std::vector<std::string> PublishedScene::paths(const std::string& root) const {
  std::vector<std::string> out;
  for (const std::string& path : load) out.push_back((fs::path(root) / path).string());
  return out;
}

}  // namespace improv::net
