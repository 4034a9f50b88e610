#include "lang/loader.h"

#include <fmt/format.h>

#include <filesystem>

#include "base/read_file.h"
#include "lang/aliasing.h"
#include "lang/lexer.h"
#include "lang/parser.h"
#include "lang/prelude.h"
#include "lang/resolver.h"

namespace improv::lang {
namespace {

namespace fs = std::filesystem;

ast::File parse_one(std::string path, std::string text, SourceSet& sources,
                    Diagnostics& diagnostics) {
  std::uint32_t id = sources.add(std::move(path), std::move(text));
  std::vector<Token> tokens = lex(sources.file(id), id, diagnostics);
  return parse_file(tokens, id, diagnostics);
}

void add_prelude(LoadedFiles& loaded, SourceSet& sources, Diagnostics& diagnostics) {
  if (sources.size() != kPreludeFileId) {
    diagnostics.error({}, "internal: the prelude must be the first file of a SourceSet");
  }
  loaded.files.push_back(
      parse_one(std::string(kPreludePath), std::string(prelude_text()), sources, diagnostics));
}

class FileLoader {
 public:
  FileLoader(SourceSet& sources, Diagnostics& diagnostics, LoadedFiles& loaded,
             const FileOverlay* overlay, OnDisk disk)
      : sources_(sources),
        diagnostics_(diagnostics),
        loaded_(loaded),
        overlay_(overlay),
        disk_(disk) {}

  void load(const fs::path& path, SourcePos included_at) {
    fs::path canonical = canonical_path(path.string());
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      if (stack_[i] != canonical) continue;
      std::string cycle;
      for (std::size_t j = i; j < stack_.size(); ++j)
        cycle += stack_[j].filename().string() + " -> ";
      cycle += canonical.filename().string();
      diagnostics_.error(included_at, fmt::format("cycle of includes: {}", cycle));
      return;
    }
    for (const fs::path& done : done_) {
      if (done == canonical) return;
    }
    std::optional<std::string> text;
    if (overlay_) {
      auto open = overlay_->find(canonical.string());
      if (open != overlay_->end()) text = open->second;
    }
    if (!text && disk_ == OnDisk::refused) {
      diagnostics_.error(included_at,
                         fmt::format("{} is not one of the scene's files", path.string()));
      return;
    }
    if (!text) text = read_file(path.string(), included_at, diagnostics_);
    if (!text) return;
    ast::File file = parse_one(path.string(), std::move(*text), sources_, diagnostics_);
    stack_.push_back(canonical);
    for (const ast::IncludeDecl& include : file.includes) {
      fs::path target = path.parent_path() / include.path.text;
      load(target, include.pos);
    }
    stack_.pop_back();
    done_.push_back(canonical);
    loaded_.files.push_back(std::move(file));
  }

 private:
  SourceSet& sources_;
  Diagnostics& diagnostics_;
  LoadedFiles& loaded_;
  const FileOverlay* overlay_;
  OnDisk disk_;
  std::vector<fs::path> stack_;
  std::vector<fs::path> done_;
};

}  // namespace

std::string canonical_path(const std::string& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(path, error);
  if (error) canonical = fs::path(path).lexically_normal();
  return canonical.string();
}

LoadedFiles parse_files(const std::vector<std::string>& paths, SourceSet& sources,
                        Diagnostics& diagnostics, const FileOverlay* overlay, OnDisk disk) {
  LoadedFiles loaded;
  add_prelude(loaded, sources, diagnostics);
  FileLoader loader(sources, diagnostics, loaded, overlay, disk);
  for (const std::string& path : paths) loader.load(path, SourcePos{});
  return loaded;
}

LoadedFiles parse_texts(const std::vector<std::pair<std::string, std::string>>& texts,
                        SourceSet& sources, Diagnostics& diagnostics) {
  LoadedFiles loaded;
  add_prelude(loaded, sources, diagnostics);
  for (const auto& [name, text] : texts)
    loaded.files.push_back(parse_one(name, text, sources, diagnostics));
  return loaded;
}

CheckedScene check_scene(const std::vector<std::string>& paths, SourceSet& sources,
                         Diagnostics& diagnostics, const FileOverlay& overlay,
                         const MotionReader& motion) {
  CheckedScene checked;
  checked.loaded = parse_files(paths, sources, diagnostics, &overlay);
  std::unique_ptr<MotionSource> reader = motion ? motion(sources) : nullptr;
  checked.scene = resolve(checked.loaded.files, diagnostics, nullptr, reader.get());
  if (!diagnostics.has_errors()) warn_signals_faster_than_steps(checked.scene, 60, diagnostics);
  return checked;
}

std::optional<Scene> load_scene(const std::vector<std::string>& paths, SourceSet& sources,
                                Diagnostics& diagnostics, const Natives* natives,
                                MotionSource* motion, LoadedFiles* files) {
  LoadedFiles loaded = parse_files(paths, sources, diagnostics);
  Scene scene = resolve(loaded.files, diagnostics, natives, motion);
  if (files) *files = std::move(loaded);
  if (diagnostics.has_errors()) return std::nullopt;
  return scene;
}

std::optional<Scene> load_scene_from(const std::vector<std::string>& paths,
                                     const FileOverlay& files, SourceSet& sources,
                                     Diagnostics& diagnostics, const Natives* natives,
                                     MotionSource* motion, LoadedFiles* parsed) {
  LoadedFiles loaded = parse_files(paths, sources, diagnostics, &files, OnDisk::refused);
  Scene scene = resolve(loaded.files, diagnostics, natives, motion);
  if (parsed) *parsed = std::move(loaded);
  if (diagnostics.has_errors()) return std::nullopt;
  return scene;
}

std::optional<Scene> load_scene_text(const std::vector<std::pair<std::string, std::string>>& texts,
                                     SourceSet& sources, Diagnostics& diagnostics,
                                     const Natives* natives, MotionSource* motion) {
  LoadedFiles loaded = parse_texts(texts, sources, diagnostics);
  Scene scene = resolve(loaded.files, diagnostics, natives, motion);
  if (diagnostics.has_errors()) return std::nullopt;
  return scene;
}

}  // namespace improv::lang
