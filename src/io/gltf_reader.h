#pragma once
// A reader of glTF 2.0 files (.gltf JSON, with its buffers embedded as data: URIs or beside it;
// .glb binary) into what the motion layer holds: the file's skeleton as a motion::Model, with
// the mesh files for a viewer to draw, and each animation as a motion::Clip over the same
// joints. Parsing is tinygltf's (Debian's libtinygltf-dev); this adapter owns everything else:
// it reads no file itself (the files a glTF names come through `FileReader`, which may refuse
// them), bounds what it asks tinygltf to hold, and checks every index, count and byte range
// before it reads a value (docs/ARCHITECTURE.md, "Importing motion"; fuzz/gltf_fuzzer.cpp).
//
// The skeleton: the joints of the file's first skin, or without a skin every node of its
// scene; a part each, named as the node is (a duplicate name gets "_2", …), hung on its nearest
// ancestor that is one, parents first. Several top joints hang on a part "root" at the origin.
// The parts' frames are the model's (y up, facing +z, as glTF's), with each node's rest
// rotation and scale left out: a part is placed by its joint's rest position alone. The clips
// follow BVH's convention (motion/clip.h): a joint's rotation is its turn from the rest pose.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "base/diagnostics.h"
#include "base/source.h"
#include "motion/imported.h"

namespace improv::io {

struct GltfLimits {
  std::size_t max_json_values = 1000000;  // every value of the JSON, counted before parsing
  std::size_t max_elements = 65536;       // nodes, accessors, animations, … each
  std::size_t max_joints = 1024;
  std::size_t max_frames = 1000000;
  std::size_t max_values = 16u << 20;  // frames × the nodes an animation moves
  double max_seconds = 3600;           // an animation's last key
};

// Reads the file a glTF names by a relative URI (a buffer, an image): its bytes, or nothing
// with `why` set (not found, outside the model's folder, …).
using FileReader =
    std::function<std::optional<std::string>(const std::string& uri, std::string& why)>;

// What the glTF file `bytes` holds (`name` is its path as the author wrote it, for the
// messages). Nothing, after one error at `at` that starts with the name, when the bytes are
// not a glTF 2.0 file within `limits` or what they hold cannot be a model.
std::optional<motion::Imported> read_gltf(std::string_view name, std::string_view bytes,
                                          const FileReader& read_uri, SourcePos at,
                                          Diagnostics& diagnostics, const GltfLimits& limits = {});

}  // namespace improv::io
