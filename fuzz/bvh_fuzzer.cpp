// The BVH reader under libFuzzer: any bytes as a motion file. Whatever the bytes, the reader
// either gives a clip whose every number is finite and whose arrays match its counts, or
// exactly one error; nothing may crash, hang or allocate without bound (small limits here, so
// a count that slips past them would show as a time-out or a leak of memory).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "io/bvh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace improv;
  SourceSet sources;
  Diagnostics diagnostics;
  const std::uint32_t file =
      sources.add("fuzz.bvh", std::string(reinterpret_cast<const char*>(data), size));
  const io::BvhLimits limits{
      .max_joints = 64, .max_frames = 4096, .max_values = 1 << 16, .max_line_bytes = 1024};
  auto clip = io::read_bvh(file, sources.file(file).text(), diagnostics, limits);
  if (!clip) {
    if (diagnostics.error_count() != 1) std::abort();
    (void)diagnostics.render(sources);
    return 0;
  }
  if (diagnostics.has_errors() || clip->joints.empty() || clip->joints.size() > limits.max_joints ||
      clip->frame_count < 1 ||
      clip->rotations.size() != std::size_t{clip->frame_count} * clip->joints.size() ||
      clip->root_positions.size() != clip->frame_count || !(clip->frame_time > 0)) {
    std::abort();
  }
  for (const motion::Quat& q : clip->rotations) {
    const double norm = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    if (!std::isfinite(norm) || std::fabs(norm - 1) > 1e-6) std::abort();
  }
  for (std::size_t j = 0; j < clip->joints.size(); ++j) {
    if (j > 0 && clip->joints[j].parent >= j) std::abort();  // parents come first
  }
  return 0;
}
