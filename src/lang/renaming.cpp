#include "lang/renaming.h"

#include <map>
#include <unordered_map>

#include "lang/loader.h"
#include "lang/printer.h"

namespace improv::lang {
namespace {

// The kinds a renaming keeps, in the order of Renaming::ids_.
constexpr ObjectKind kKept[] = {ObjectKind::actor, ObjectKind::action, ObjectKind::script,
                                ObjectKind::group, ObjectKind::place,  ObjectKind::model};

int slot_of(ObjectKind kind) {
  for (int k = 0; k < 6; ++k) {
    if (kKept[k] == kind) return k;
  }
  return -1;
}

const char* kind_word(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::actor:
      return "actor";
    case ObjectKind::action:
      return "action";
    case ObjectKind::script:
      return "script";
    case ObjectKind::group:
      return "group";
    case ObjectKind::place:
      return "place";
    default:
      return "model";
  }
}

// Each declaration of one kind as (name, whether people should hear of it: not the prelude's,
// not a group made for an ungrouped member).
template <typename Declaration, typename Shown>
std::vector<std::pair<Symbol, bool>> names_of(const std::vector<Declaration>& all, Shown shown) {
  std::vector<std::pair<Symbol, bool>> names;
  names.reserve(all.size());
  for (const Declaration& d : all) names.emplace_back(d.name, shown(d));
  return names;
}

std::vector<std::pair<Symbol, bool>> declarations(const Scene& scene, ObjectKind kind) {
  auto always = [](const auto&) { return true; };
  switch (kind) {
    case ObjectKind::actor:
      return names_of(scene.actors, always);
    case ObjectKind::action:
      return names_of(scene.actions, always);
    case ObjectKind::script:
      return names_of(scene.scripts, always);
    case ObjectKind::group:
      return names_of(scene.groups, [](const Group& g) { return !g.implicit; });
    case ObjectKind::place:
      return names_of(scene.places, [](const Place& p) { return !p.builtin; });
    default:
      return names_of(scene.models, [](const Model& m) { return !m.builtin; });
  }
}

}  // namespace

Renaming::Renaming(const Scene& from, Scene& to) : from_(from), to_(to) {
  for (int k = 0; k < 6; ++k) {
    const auto old_names = declarations(from, kKept[k]);
    const auto new_names = declarations(to, kKept[k]);
    std::unordered_map<std::string_view, Id> by_name;
    for (Id i = 0; i < new_names.size(); ++i) by_name.emplace(to.names.text(new_names[i].first), i);
    std::vector<bool> kept(new_names.size(), false);
    ids_[k].assign(old_names.size(), kNoId);
    for (Id i = 0; i < old_names.size(); ++i) {
      const std::string& name = from.names.text(old_names[i].first);
      auto found = by_name.find(name);
      if (found != by_name.end()) {
        ids_[k][i] = found->second;
        kept[found->second] = true;
      } else if (old_names[i].second) {
        removed_.push_back({kind_word(kKept[k]), name});
      }
    }
    for (Id i = 0; i < new_names.size(); ++i) {
      if (!kept[i] && new_names[i].second) {
        added_.push_back({kind_word(kKept[k]), to.names.text(new_names[i].first)});
      }
    }
  }
}

Id Renaming::id(ObjectKind kind, Id id) const {
  const int k = slot_of(kind);
  if (k < 0 || id >= ids_[k].size()) return kNoId;
  return ids_[k][id];
}

ObjectRef Renaming::object(ObjectRef object) const {
  const Id mapped = id(object.kind, object.id);
  if (mapped == kNoId) return {};
  return {object.kind, mapped};
}

Symbol Renaming::symbol(Symbol name) const {
  return name.valid() ? to_.names.intern(from_.names.text(name)) : Symbol{};
}

namespace {

// Each declaration of the kinds a renaming keeps, in `files`, as (kind, name) and its printed
// text, in order.
struct Printed {
  const char* kind;
  std::string name, text;
};

std::vector<Printed> printed(const LoadedFiles& files) {
  std::vector<Printed> out;
  using Kind = ast::File::Kind;
  for (const ast::File& file : files.files) {
    for (const auto& entry : file.order) {
      const Kind kind = entry.first;  // not a structured binding: clang 14 cannot capture one
      const std::uint32_t index = entry.second;
      const auto add = [&](const char* word, const auto& all) {
        out.push_back({word, all[index].name.text, print(file, kind, index)});
      };
      switch (kind) {
        case Kind::action:
          add("action", file.actions);
          break;
        case Kind::script:
          add("script", file.scripts);
          break;
        case Kind::group:
          add("group", file.groups);
          break;
        case Kind::actor:
          add("actor", file.actors);
          break;
        case Kind::place:
          add("place", file.places);
          break;
        case Kind::model:
          add("model", file.models);
          break;
        default:  // not kept by name: rules, subsets, buffers, includes
          break;
      }
    }
  }
  return out;
}

}  // namespace

void Renaming::note_changes(const LoadedFiles& was, const LoadedFiles& now) {
  std::map<std::pair<std::string_view, std::string>, std::string> before;
  for (Printed& p : printed(was)) before[{p.kind, p.name}] = std::move(p.text);
  changed_.clear();
  for (const Printed& p : printed(now)) {
    auto then = before.find({p.kind, p.name});
    if (then != before.end() && then->second != p.text) changed_.push_back({p.kind, p.name});
  }
}

}  // namespace improv::lang
