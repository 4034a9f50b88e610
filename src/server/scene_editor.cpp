#include "server/scene_editor.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include "base/read_file.h"
#include "base/utf8.h"
#include "lang/aliasing.h"
#include "lang/loader.h"
#include "lang/name_index.h"
#include "lang/resolver.h"
#include "lang/token.h"
#include "server/messages.h"

namespace improv::server {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// A check's reply stays a few hundred KB at most.
constexpr std::size_t kMaxDiagnostics = 200;
constexpr std::size_t kMaxNames = 5000;

json error_json(std::string_view message) { return json::parse(error_message(message)); }

std::string valid(std::string_view text) {
  std::string out;
  utf8::append_valid(out, text);
  return out;
}

}  // namespace

SceneEditor::SceneEditor(std::vector<std::string> files, lang::MotionReader motion)
    : entries_(std::move(files)), motion_(std::move(motion)) {
  std::error_code error;
  fs::path folder = entries_.empty() ? fs::current_path(error)
                                     : fs::weakly_canonical(entries_.front(), error).parent_path();
  folder_ = folder.string();
  if (folder_.empty() || folder_.back() != '/') folder_ += '/';
}

std::vector<std::string> SceneEditor::scene_files() const {
  SourceSet sources;
  Diagnostics diagnostics;
  lang::parse_files(entries_, sources, diagnostics);
  std::vector<std::string> paths;
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    std::error_code error;
    const fs::path file = sources.file(i).path();
    if (file.extension() != ".improv" || !fs::is_regular_file(file, error)) continue;  // prelude
    const std::string path = lang::canonical_path(sources.file(i).path());
    if (path.starts_with(folder_) && std::find(paths.begin(), paths.end(), path) == paths.end()) {
      paths.push_back(path);
    }
  }
  // The first file first, then the others as the loader read them.
  if (!entries_.empty()) {
    const std::string first = lang::canonical_path(entries_.front());
    auto at = std::find(paths.begin(), paths.end(), first);
    if (at != paths.end()) std::rotate(paths.begin(), at, at + 1);
  }
  return paths;
}

std::string SceneEditor::file_named(std::string_view path, std::string* error) const {
  const std::vector<std::string> files = scene_files();
  if (path.empty() || path.size() > 4096 || path.find('\0') != std::string_view::npos) {
    *error = "no such file of the scene";
    return "";
  }
  const std::string wanted = lang::canonical_path(folder_ + std::string(path));
  if (std::find(files.begin(), files.end(), wanted) == files.end()) {
    *error =
        fmt::format("\"{}\" is no file of the scene in {}", valid(path.substr(0, 200)), folder_);
    return "";
  }
  return wanted;
}

json SceneEditor::files() const {
  json list = json::array();
  for (const std::string& path : scene_files()) {
    Diagnostics diagnostics;
    auto text = read_file(path, {}, diagnostics);
    if (!text) continue;
    list.push_back({{"path", path.substr(folder_.size())}, {"text", valid(*text)}});
  }
  json keywords = json::array();
  for (std::string_view word : lang::keyword_texts()) keywords.push_back(std::string(word));
  return {{"type", "files"}, {"files", list}, {"keywords", keywords}};
}

json SceneEditor::check(std::string_view path, std::string_view text) const {
  std::string why;
  const std::string file = file_named(path, &why);
  if (file.empty()) return error_json(why);
  if (text.size() > kMaxText) return error_json("the text is too long to check");
  lang::FileOverlay overlay{{file, std::string(text)}};
  SourceSet sources;
  Diagnostics diagnostics;
  const lang::LoadedFiles loaded =
      lang::check_scene(entries_, sources, diagnostics, overlay, motion_).loaded;
  json list = json::array();
  for (const Diagnostic& d : diagnostics.all()) {
    if (list.size() >= kMaxDiagnostics) break;
    if (d.pos.file >= sources.size()) continue;
    const SourceFile& source = sources.file(d.pos.file);
    const std::string where = lang::canonical_path(source.path());
    list.push_back({{"path", where.starts_with(folder_) ? where.substr(folder_.size()) : where},
                    {"line", d.pos.line},
                    {"column", d.pos.column},
                    {"end", extent_end(source.line(d.pos.line), d.pos.column)},
                    {"severity", d.severity == Severity::error     ? "error"
                                 : d.severity == Severity::warning ? "warning"
                                                                   : "note"},
                    {"message", valid(d.message.substr(0, 2000))}});
  }
  json names = json::array();
  std::set<std::pair<std::string, std::string_view>> seen;
  const lang::NameIndex index = lang::NameIndex::build(loaded.files, sources);
  for (const lang::NameSite* site : index.declarations()) {
    if (names.size() >= kMaxNames) break;
    for (unsigned bit = 0; bit < 32; ++bit) {
      if ((site->kinds & (1u << bit)) == 0) continue;
      const std::string_view kind = lang::name_kind_text(static_cast<lang::NameKind>(bit));
      if (seen.insert({site->text, kind}).second) {
        names.push_back({{"name", valid(site->text)}, {"kind", std::string(kind)}});
      }
      break;
    }
  }
  return {{"type", "check"},
          {"path", file.substr(folder_.size())},
          {"diagnostics", list},
          {"names", names}};
}

json SceneEditor::apply(std::string_view path, std::string_view text) const {
  std::string why;
  const std::string file = file_named(path, &why);
  if (file.empty()) return error_json(why);
  if (text.size() > kMaxText) return error_json("the text is too long to save");
  const std::string temporary = fmt::format("{}.improv-edit-{}", file, getpid());
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  bool written = out && std::fwrite(text.data(), 1, text.size(), out) == text.size();
  if (out && std::fclose(out) != 0) written = false;
  std::error_code error;
  if (written) fs::rename(temporary, file, error);
  if (!written || error) {
    fs::remove(temporary, error);
    return error_json(fmt::format("cannot save {}", file.substr(folder_.size())));
  }
  return {{"type", "applied"}, {"path", file.substr(folder_.size())}};
}

}  // namespace improv::server
