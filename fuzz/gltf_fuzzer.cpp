// The glTF reader under libFuzzer: any bytes as a .gltf or .glb file (binary when they start
// with "glTF"), whose buffer "a.bin" the reader is handed and every other file refused.
// Whatever the bytes, the reader either gives a model whose parts come parents first with
// finite positions and clips whose arrays match their counts with unit rotations, or exactly
// one error; nothing may crash, hang or allocate without bound (small limits here).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "clip_checks.h"
#include "io/gltf_reader.h"

namespace {

bool finite(const improv::motion::Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace improv;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  io::FileReader reader = [](const std::string& uri,
                             std::string& why) -> std::optional<std::string> {
    if (uri == "a.bin") return std::string(200, '\x3f');
    why = "refused";
    return std::nullopt;
  };
  io::GltfLimits limits;
  limits.max_json_values = 20000;
  limits.max_elements = 512;
  limits.max_joints = 64;
  limits.max_frames = 4096;
  limits.max_values = 1 << 16;
  Diagnostics diagnostics;
  auto imported = io::read_gltf("fuzz.gltf", bytes, reader, {}, diagnostics, limits);
  if (!imported) {
    if (diagnostics.error_count() != 1) std::abort();
    return 0;
  }
  if (diagnostics.has_errors() || !imported->model) std::abort();
  const motion::Model& model = *imported->model;
  if (model.parts.empty() || model.parts.size() > limits.max_joints + 1) std::abort();
  for (std::size_t p = 0; p < model.parts.size(); ++p) {
    const motion::Part& part = model.parts[p];
    if ((p == 0) != (part.parent == motion::kNoPart) || (p > 0 && part.parent >= p)) std::abort();
    if (!finite(part.at) || part.name.empty()) std::abort();
  }
  if (model.mesh && model.mesh->nodes.size() != model.parts.size()) std::abort();
  for (const auto& clip : imported->clips) {
    if (clip->joints.size() != model.parts.size()) std::abort();
    fuzz::check_clip(*clip, limits.max_frames);
  }
  return 0;
}
