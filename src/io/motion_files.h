#pragma once
// The motion files a scene's actions import (`define ACTION "X" from "FILE"`), read for the
// resolver: the lang::MotionSource that programs hand to lang::load_scene. A path is relative
// to the folder of the file that names it; the file's extension says its format (.bvh, read by
// io/bvh_reader.h; others are an error that says which formats there are). Each file is read
// once, added to the SourceSet so that its errors show at its lines, and shared by every
// action that names it.

#include <map>
#include <memory>
#include <string>

#include "base/source.h"
#include "io/bvh_reader.h"
#include "lang/loader.h"
#include "lang/motion_source.h"

namespace improv::io {

class MotionFiles final : public lang::MotionSource {
 public:
  explicit MotionFiles(SourceSet& sources, BvhLimits limits = {})
      : sources_(sources), limits_(limits) {}
  // The motion files of a scene published on a stage on NATS (lang::load_scene_from): read
  // from `files` (by lang::canonical_path) only, never from disk.
  MotionFiles(SourceSet& sources, const lang::FileOverlay& files, BvhLimits limits = {})
      : sources_(sources), limits_(limits), files_(&files) {}

  std::shared_ptr<const motion::Clip> clip(std::string_view path, SourcePos at,
                                           Diagnostics& diagnostics) override;

  // The path `path` names when written in the file of `at`.
  std::string resolve_path(std::string_view path, SourcePos at) const;

 private:
  SourceSet& sources_;
  BvhLimits limits_;
  const lang::FileOverlay* files_ = nullptr;  // the only files to read, when given
  // By resolved path; nullptr for a file that failed (so it is reported once).
  std::map<std::string, std::shared_ptr<const motion::Clip>> clips_;
};

}  // namespace improv::io
