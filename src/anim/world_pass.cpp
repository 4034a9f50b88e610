#include "anim/world_pass.h"

#include <cmath>

namespace improv::anim {

void world_pass(const ActionLibrary& library, BodyState& state) {
  const double t = state.time;
  const std::size_t parts = library.skeleton->part_count();
  // The actor's frame in the world: its ground position, turned by its heading about +y. Ry
  // has four non-trivial entries, so each part costs 16 multiplications, not 36.
  lang::Vec3 where = state.motion.location_at(t);
  double heading = state.motion.heading_at(t);
  const float sh = static_cast<float>(std::sin(heading)),
              ch = static_cast<float>(std::cos(heading));
  const float wx = static_cast<float>(where.x), wy = static_cast<float>(where.y),
              wz = static_cast<float>(where.z);
  for (std::size_t p = 0; p < parts; ++p) {
    const auto& m = state.model_space[p].rotation.m;
    const rig::Vec3f& x = state.model_space[p].translation;
    float* out = &state.matrices[16 * p];  // column-major
    for (int column = 0; column < 3; ++column) {
      const float top = m[column], middle = m[3 + column], bottom = m[6 + column];
      out[4 * column + 0] = ch * top + sh * bottom;
      out[4 * column + 1] = middle;
      out[4 * column + 2] = ch * bottom - sh * top;
      out[4 * column + 3] = 0;
    }
    out[12] = ch * x.x + sh * x.z + wx;
    out[13] = x.y + wy;
    out[14] = ch * x.z - sh * x.x + wz;
    out[15] = 1;
  }
  state.matrices_time = t;
}

}  // namespace improv::anim
