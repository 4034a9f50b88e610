#pragma once
// The files from animation tools a scene imports (`define ACTION "X" from "FILE"`, `define MODEL
// "X" from "FILE"`), read for the resolver: the lang::MotionSource that programs hand to
// lang::load_scene. A path is relative to the folder of the file that names it; the file's
// extension says its format (.bvh: io/bvh_reader.h; .glb and .gltf: io/gltf_reader.h; others
// are an error that says which formats there are). Each file is read once, and shared by every
// declaration that names it; a BVH file is added to the SourceSet, so its errors show at its
// lines. The files a glTF names (buffers, images) must lie in its folder, by a relative path.

#include <map>
#include <memory>
#include <string>

#include "base/source.h"
#include "io/bvh_reader.h"
#include "io/gltf_reader.h"
#include "lang/loader.h"
#include "lang/motion_source.h"

namespace improv::io {

class MotionFiles final : public lang::MotionSource {
 public:
  explicit MotionFiles(SourceSet& sources, BvhLimits limits = {})
      : sources_(sources), limits_(limits) {}
  // The files of a scene published on a stage on NATS (lang::load_scene_from): read from
  // `files` (by lang::canonical_path) only, never from disk.
  MotionFiles(SourceSet& sources, const lang::FileOverlay& files, BvhLimits limits = {})
      : sources_(sources), limits_(limits), files_(&files) {}

  std::shared_ptr<const motion::Imported> read(std::string_view path, SourcePos at,
                                               Diagnostics& diagnostics) override;

  // The path `path` names when written in the file of `at`.
  std::string resolve_path(std::string_view path, SourcePos at) const;

 private:
  // The bytes of the file at `resolved` (from the overlay when there is one), or nothing with
  // `why` set.
  std::optional<std::string> bytes(const std::string& resolved, std::string& why) const;

  SourceSet& sources_;
  BvhLimits limits_;
  const lang::FileOverlay* files_ = nullptr;  // the only files to read, when given
  // By resolved path; nullptr for a file that failed (so it is reported once).
  std::map<std::string, std::shared_ptr<const motion::Imported>> read_;
};

}  // namespace improv::io
