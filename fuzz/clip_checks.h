#pragma once
// What every clip an importer gives must be, whatever the bytes it read (the BVH and glTF
// fuzzers): frames within the limit, arrays that match their counts, a positive frame time,
// unit rotations, finite root positions, parents before their children. Aborts otherwise.

#include <cmath>
#include <cstddef>
#include <cstdlib>

#include "motion/clip.h"

namespace improv::fuzz {

inline void check_clip(const motion::Clip& clip, std::size_t max_frames) {
  if (clip.joints.empty() || clip.frame_count < 1 || clip.frame_count > max_frames ||
      clip.rotations.size() != std::size_t{clip.frame_count} * clip.joints.size() ||
      clip.root_positions.size() != clip.frame_count || !(clip.frame_time > 0)) {
    std::abort();
  }
  for (const motion::Quat& q : clip.rotations) {
    const double norm = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    if (!std::isfinite(norm) || std::fabs(norm - 1) > 1e-6) std::abort();
  }
  for (const motion::Vec3& at : clip.root_positions) {
    if (!std::isfinite(at.x) || !std::isfinite(at.y) || !std::isfinite(at.z)) std::abort();
  }
  for (std::size_t j = 1; j < clip.joints.size(); ++j) {
    if (clip.joints[j].parent >= j) std::abort();  // parents come first
  }
}

}  // namespace improv::fuzz
