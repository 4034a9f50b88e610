// The BVH reader under libFuzzer: any bytes as a motion file. Whatever the bytes, the reader
// either gives a clip whose every number is finite and whose arrays match its counts, or
// exactly one error; nothing may crash, hang or allocate without bound (small limits here, so
// a count that slips past them would show as a time-out or a leak of memory).

#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "clip_checks.h"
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
  if (diagnostics.has_errors() || clip->joints.size() > limits.max_joints) std::abort();
  fuzz::check_clip(*clip, limits.max_frames);
  return 0;
}
