#pragma once
// The editor on the page (`improv serve --edit`, docs/PROTOCOL.md "Editing"): the scene's files
// as text, a check of edited text without applying it (its diagnostics and the names it
// declares, for the page's underlines and completion), and applying it, which saves the file —
// the live reload does the rest. Only the files the scene is loaded from, and only those inside
// the folder of its first file, can be read or written: nothing a page sends names another file.

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "base/source.h"
#include "lang/motion_source.h"

namespace improv::server {

class SceneEditor {
 public:
  // The longest text a page may check or apply (bytes).
  static constexpr std::size_t kMaxText = std::size_t{1} << 20;

  // The scene loaded from `files` (the command line's), its imports read by `motion` (none:
  // an imported action is an error).
  explicit SceneEditor(std::vector<std::string> files, lang::MotionReader motion = {});

  // `{"type":"files","files":[{"path":P,"text":T},…],"keywords":[…]}`: every scene file (.improv)
  // in the folder, P relative to it (the first file first), and the language's keywords.
  nlohmann::json files() const;
  // `{"type":"check","path":P,"diagnostics":[…],"names":[…]}`: the scene as it would load with
  // `text` for file `path`: each diagnostic's path, line, column (bytes, from 1), end column,
  // severity and message; each declared name with its kind. An `error` message when `path` is
  // no file of the scene.
  nlohmann::json check(std::string_view path, std::string_view text) const;
  // Saves `text` as file `path` (a new file renamed over it, as editors do):
  // `{"type":"applied","path":P}`, or an `error` message saying why not.
  nlohmann::json apply(std::string_view path, std::string_view text) const;

 private:
  // The canonical path of the scene's file that `path` (relative to the folder) names, or "".
  std::string file_named(std::string_view path, std::string* error) const;
  // The canonical paths of the scene's files inside the folder, the first file's first.
  std::vector<std::string> scene_files() const;

  std::vector<std::string> entries_;
  lang::MotionReader motion_;
  std::string folder_;  // canonical, ending in '/'
};

}  // namespace improv::server
