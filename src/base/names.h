#pragma once
// Interned names. Every name in a scene (actions, scripts, parts, properties, ...) is interned
// once at load; afterwards code compares Symbols, never strings.

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace improv {

// An interned name: an index into the Names table that made it. kNone names nothing.
struct Symbol {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::uint32_t id = kNone;

  bool valid() const { return id != kNone; }
  friend bool operator==(Symbol, Symbol) = default;
};

// The table of interned names. Case-sensitive: "Walk" and "walk" are two names.
class Names {
 public:
  Symbol intern(std::string_view text);
  // The symbol for `text` if it was interned, else an invalid Symbol.
  Symbol find(std::string_view text) const;
  const std::string& text(Symbol symbol) const { return texts_[symbol.id]; }
  std::uint32_t size() const { return static_cast<std::uint32_t>(texts_.size()); }
  // Forgets every name interned after the first `size`. No Symbol of theirs may be held
  // anywhere (as for a directive refused before it ran).
  void truncate(std::uint32_t size);

 private:
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::vector<std::string> texts_;
  std::unordered_map<std::string, std::uint32_t, Hash, std::equal_to<>> ids_;
};

}  // namespace improv

template <>
struct std::hash<improv::Symbol> {
  std::size_t operator()(improv::Symbol s) const { return s.id; }
};
