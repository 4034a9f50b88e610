#pragma once
// What one file from an animation tool holds, once imported: its animations, as clips, and for
// a file with a skeleton and a mesh (glTF) the model it makes. io/ reads files into it; the
// language's resolver takes from it what `define ACTION … from` and `define MODEL … from` name.

#include <memory>
#include <vector>

#include "motion/clip.h"
#include "motion/model.h"

namespace improv::motion {

struct Imported {
  // In the file's order; a BVH file has one, a glTF file one an animation (maybe none).
  std::vector<std::shared_ptr<const Clip>> clips;
  // The file's skeleton as a model, for a format that has models (glTF); else none. Its parts
  // are the clips' joints, in the same order and with the same names.
  std::shared_ptr<const Model> model;
};

}  // namespace improv::motion
