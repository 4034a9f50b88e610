#pragma once
// The `scene` key of a stage's bucket (docs/NETWORK.md): the text of every file of the scene a
// stage runs since a live reload, which the mind node that reloaded it publishes, so that every
// node reloads the same files — not its own copies — and a node that joins later runs them too.
//
// Paths are relative to the folder of the scene's first file, and a reader takes only paths
// that stay inside it; the files are loaded from this text alone (lang::load_scene_from), never
// from disk, so a published scene cannot make a node read one of its files.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/source.h"
#include "lang/loader.h"
#include "net/status.h"

namespace improv::net {

inline constexpr std::string_view kSceneKey = "scene";

// 16 lowercase hex digits: FNV-1a (64 bits) over the bytes of every file in `sources`, in order
// (StageRecord::scene, PublishedScene::scene).
std::string scene_digest(const SourceSet& sources);

struct PublishedScene {
  // The most a value may take: NATS's default largest message (1 MiB) less room for headers.
  static constexpr std::size_t kMaxBytes = 1000 * 1024;
  static constexpr std::size_t kMaxFiles = 256;

  struct File {
    std::string path;  // relative to the first file's folder, made lexically normal
    std::string text;
  };
  std::string scene;              // scene_digest() of the loaded files, as the `stage` key says
  std::vector<std::string> load;  // the files given on the command line, as paths above
  std::vector<File> files;        // every file the scene was loaded from, in SourceSet order

  std::string to_json() const;
  // Nothing when `text` is not a `scene` value of docs/NETWORK.md, or names a path that is not
  // relative or leaves its folder (`..`), or holds more than kMaxFiles files.
  static std::optional<PublishedScene> parse(std::string_view text);

  // The scene that `sources` (loaded from `load`, the command line's files) holds, with paths
  // relative to the folder of load's first file; an error when a file lies outside that folder
  // or the whole is more than kMaxBytes.
  static Result<PublishedScene> of(const SourceSet& sources, const std::vector<std::string>& load);

  // Its files as lang::load_scene_from takes them, placed in folder `root` (this node's folder
  // of the first file), and the paths to load.
  lang::FileOverlay overlay(const std::string& root) const;
  std::vector<std::string> paths(const std::string& root) const;
};

}  // namespace improv::net
