#pragma once
// Every name of a scene as written, for tools (the language server): where each actor, action,
// script, group, property, place, rule, subset, model, part and deformation is declared and
// everywhere it is used, with the extent of each spelling in its file. Built from the syntax
// trees alone, so it works on a scene that does not resolve: a use matches a declaration by its
// text and the kinds the spot it is written in allows.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/source.h"
#include "lang/ast.h"

namespace improv::lang {

enum class NameKind : std::uint8_t {
  actor,
  prop,
  action,
  script,
  group,
  property,
  place,
  rule,
  subset,
  model,
  part,
  deformation,
};

// "actor", "action", ...
std::string_view name_kind_text(NameKind kind);

// The kinds a spot allows, as bits of NameKind.
using NameKinds = std::uint32_t;
constexpr NameKinds kind_bit(NameKind kind) { return 1u << static_cast<unsigned>(kind); }
inline constexpr NameKinds kAnyKind = 0xffffffffu;

// One spelling of a name: a declaration, or a use.
struct NameSite {
  std::string text;              // the name without quotes
  SourcePos pos;                 // where its spelling starts (at the quote of a quoted name)
  std::uint32_t end_column = 0;  // the byte column just past its spelling, on pos.line
  NameKinds kinds = kAnyKind;    // a declaration: its one kind; a use: what may stand there
  bool declaration = false;
  bool quoted = true;
};

class NameIndex {
 public:
  // Every name of `files` (as loaded, with `sources` holding their text).
  static NameIndex build(const std::vector<ast::File>& files, const SourceSet& sources);

  const std::vector<NameSite>& sites() const { return sites_; }
  // The site whose spelling covers (file, line, byte column), or null.
  const NameSite* at(std::uint32_t file, std::uint32_t line, std::uint32_t column) const;
  // The declarations `site` names: itself when it is one; the declarations of its text whose
  // kind the spot allows otherwise (for a property, each place that gives it).
  std::vector<const NameSite*> declarations_of(const NameSite& site) const;
  // Every site of the same name and kind as `site`: its declarations and all uses that may
  // name them (the declarations first).
  std::vector<const NameSite*> references_of(const NameSite& site) const;
  // The declarations, in file and then source order.
  std::vector<const NameSite*> declarations() const;

 private:
  std::vector<NameSite> sites_;
};

}  // namespace improv::lang
