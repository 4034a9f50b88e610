#include "motion/model.h"

namespace improv::motion {

std::uint32_t Model::find_part(const std::string& name) const {
  for (std::uint32_t p = 0; p < parts.size(); ++p) {
    if (parts[p].name == name) return p;
  }
  return kNoPart;
}

}  // namespace improv::motion
