#include "server/pose_frame.h"

#include <cstdint>
#include <span>

#include "rig/skeleton.h"

namespace improv::server {

void write_pose_frame(const world::Stage& stage, std::string& frame) {
  frame.clear();
  auto put = [&](const void* data, std::size_t size) {
    frame.append(static_cast<const char*>(data), size);
  };
  const std::uint32_t magic = 0x56504d49, version = 1;  // "IMPV"
  const double t = stage.time();
  const std::size_t actors = stage.cast().size();
  std::uint32_t count = 0;
  for (lang::Id a = 0; a < actors; ++a) count += stage.body(a) != nullptr;
  put(&magic, 4);
  put(&version, 4);
  put(&t, 8);
  put(&count, 4);
  for (lang::Id a = 0; a < actors; ++a) {
    const anim::Body* body = stage.body(a);
    if (!body) continue;
    std::span<const float> matrices = body->part_matrices();
    const std::uint32_t index = a, parts = static_cast<std::uint32_t>(matrices.size() / 16);
    put(&index, 4);
    put(&parts, 4);
    put(matrices.data(), matrices.size() * sizeof(float));
    // The deformations (SMILE, BLINK, ...): the DOFs after the parts' six each.
    const std::size_t first = rig::first_deform_dof(parts);
    const auto deforms = static_cast<std::uint32_t>(body->dof_count() - first);
    put(&deforms, 4);
    for (std::size_t d = first; d < body->dof_count(); ++d) {
      float v = body->dof(d);
      put(&v, 4);
    }
  }
}

}  // namespace improv::server
