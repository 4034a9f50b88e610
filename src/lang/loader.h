#pragma once
// The loader: files on disk (with their includes) to a compiled Scene, reporting every error of
// every file in one pass.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/diagnostics.h"
#include "base/source.h"
#include "lang/ast.h"
#include "lang/motion_source.h"
#include "lang/scene.h"

namespace improv::lang {

struct LoadedFiles {
  std::vector<ast::File> files;  // the prelude first, then each file after the files it includes
};

// Texts that stand in for files on disk (an editor's unsaved buffers), each keyed by its path as
// canonical_path() gives it.
using FileOverlay = std::map<std::string, std::string>;

// The key of `path` in a FileOverlay: std::filesystem::weakly_canonical, or the path made
// lexically normal when that fails.
std::string canonical_path(const std::string& path);

// Where a file that no overlay holds is read from: from disk, or from nowhere — a scene published
// on a stage on NATS (docs/NETWORK.md, the `scene` key) may name only its own files, so that no
// text another node sends can make this one read a file.
enum class OnDisk { read, refused };

// Reads, lexes and parses `paths` and everything they include. An `include "x.improv"` is
// relative to the including file's folder; a file included twice is read once; a cycle of
// includes is an error at the include that closes it. A file that `overlay` (optional) holds is
// read from there instead of from disk; with OnDisk::refused, a file it lacks is an error.
LoadedFiles parse_files(const std::vector<std::string>& paths, SourceSet& sources,
                        Diagnostics& diagnostics, const FileOverlay* overlay = nullptr,
                        OnDisk disk = OnDisk::read);

// Like parse_files, for scenes given as text (tests, the web page, fuzzing): `texts` are
// (name, text) pairs; includes are not followed.
LoadedFiles parse_texts(const std::vector<std::pair<std::string, std::string>>& texts,
                        SourceSet& sources, Diagnostics& diagnostics);

// An editor's view of a scene (the language server, the page's editor): parse_files with
// `overlay`, resolve with a reader from `motion` (may be empty), and — when that found no
// error — the checks of signals too fast for 60 steps a second. The files and the scene, errors
// or not.
struct CheckedScene {
  LoadedFiles loaded;
  Scene scene;
};
CheckedScene check_scene(const std::vector<std::string>& paths, SourceSet& sources,
                         Diagnostics& diagnostics, const FileOverlay& overlay,
                         const MotionReader& motion);

// parse_files + resolve: the scene, or nothing when an error was reported.
// `natives` (optional): the commands, conditions and signals a C++ program added; `motion`
// (optional): the reader of the files actions import motion from (io::MotionFiles); `files`
// (optional) is given the parsed files (what a live reload compares: Renaming::note_changes).
std::optional<Scene> load_scene(const std::vector<std::string>& paths, SourceSet& sources,
                                Diagnostics& diagnostics, const Natives* natives = nullptr,
                                MotionSource* motion = nullptr, LoadedFiles* files = nullptr);
// load_scene of a scene whose files are all in `files` (a scene published on a stage on NATS):
// nothing is read from disk, and `motion` must read its files from `files` too.
std::optional<Scene> load_scene_from(const std::vector<std::string>& paths,
                                     const FileOverlay& files, SourceSet& sources,
                                     Diagnostics& diagnostics, const Natives* natives = nullptr,
                                     MotionSource* motion = nullptr, LoadedFiles* parsed = nullptr);
std::optional<Scene> load_scene_text(const std::vector<std::pair<std::string, std::string>>& texts,
                                     SourceSet& sources, Diagnostics& diagnostics,
                                     const Natives* natives = nullptr,
                                     MotionSource* motion = nullptr);

}  // namespace improv::lang
