#pragma once
// Where the resolver gets the keyframed motion that `define ACTION "X" from "FILE"` names. The
// language knows no file format: a program hands the resolver a MotionSource (io::MotionFiles
// reads BVH files), and the resolver compiles what it returns into the action, as it compiles
// part lines. A scene that imports motion resolved without one is an error at the `from`.

#include <functional>
#include <memory>
#include <string_view>

#include "base/diagnostics.h"
#include "base/source.h"
#include "motion/clip.h"

namespace improv::lang {

class MotionSource {
 public:
  virtual ~MotionSource() = default;
  // The clip of the file `path` names, as written in the file of `at` (a relative path is
  // relative to that file's folder), or nullptr after reporting why not (at `at`, or in the
  // motion file at its line). The same file named twice is read once.
  virtual std::shared_ptr<const motion::Clip> clip(std::string_view path, SourcePos at,
                                                   Diagnostics& diagnostics) = 0;
};

// What reads the motion files for one load of a scene, made afresh over its sources: a program
// that loads scenes again and again (the language server, the page's editor) is handed one.
using MotionReader = std::function<std::unique_ptr<MotionSource>(SourceSet& sources)>;

}  // namespace improv::lang
