#include "base/names.h"

namespace improv {

Symbol Names::intern(std::string_view text) {
  auto found = ids_.find(text);
  if (found != ids_.end()) return Symbol{found->second};
  auto id = static_cast<std::uint32_t>(texts_.size());
  texts_.emplace_back(text);
  ids_.emplace(std::string(text), id);
  return Symbol{id};
}

Symbol Names::find(std::string_view text) const {
  auto found = ids_.find(text);
  return found == ids_.end() ? Symbol{} : Symbol{found->second};
}

void Names::truncate(std::uint32_t size) {
  while (texts_.size() > size) {
    ids_.erase(texts_.back());
    texts_.pop_back();
  }
}

}  // namespace improv
