#pragma once
// Where the resolver gets the files that `define ACTION "X" from "FILE"` and `define MODEL "X"
// from "FILE"` name. The language knows no file format: a program hands the resolver a
// MotionSource (io::MotionFiles reads BVH and glTF files), and the resolver compiles what it
// returns into the action or the model, as it compiles part lines. A scene that imports
// resolved without one is an error at the `from`.

#include <functional>
#include <memory>
#include <string_view>

#include "base/diagnostics.h"
#include "base/source.h"
#include "motion/imported.h"

namespace improv::lang {

class MotionSource {
 public:
  virtual ~MotionSource() = default;
  // What the file `path` names holds, as written in the file of `at` (a relative path is
  // relative to that file's folder), or nullptr after reporting why not (at `at`, or in the
  // file at its line). The same file named twice is read once, and returned as the same object.
  virtual std::shared_ptr<const motion::Imported> read(std::string_view path, SourcePos at,
                                                       Diagnostics& diagnostics) = 0;
};

// What reads the motion files for one load of a scene, made afresh over its sources: a program
// that loads scenes again and again (the language server, the page's editor) is handed one.
using MotionReader = std::function<std::unique_ptr<MotionSource>(SourceSet& sources)>;

}  // namespace improv::lang
