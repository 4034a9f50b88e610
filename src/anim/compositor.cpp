#include "anim/compositor.h"

namespace improv::anim {

void composite_layer(std::span<const std::uint32_t> dofs, const float* sum, const float* weight,
                     float* value, float* coverage) {
  for (std::uint32_t d : dofs) {
    float w = weight[d];
    if (w <= 0) continue;
    float s = sum[d];
    if (w > 1) {
      s /= w;
      w = 1;
    }
    value[d] = value[d] * (1 - w) + s;
    coverage[d] = coverage[d] * (1 - w) + w;
  }
}

}  // namespace improv::anim
