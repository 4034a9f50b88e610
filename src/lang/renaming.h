#pragma once
// How the names of one scene are found in another: a scene reloaded while its stage runs
// (docs/ARCHITECTURE.md, "Live reload") keeps the state of whatever keeps its name. Each actor,
// action, script, group, place and model of `from` maps to the one of `to` with the same name
// (kNoId when `to` has none), and each name (a property's, a text's) to the same text in `to`.

#include <string>
#include <vector>

#include "lang/scene.h"

namespace improv::lang {
struct LoadedFiles;
}

namespace improv::lang {

class Renaming {
 public:
  // Both scenes must outlive this; a name `to` lacks is interned there when first asked for (a
  // text a script set, a property a directive made).
  Renaming(const Scene& from, Scene& to);

  const Scene& from() const { return from_; }
  const Scene& to() const { return to_; }

  // The id in `to` of what `id` names in `from`, or kNoId: gone (kinds other than actor,
  // action, script, group, place and model are never kept).
  Id id(ObjectKind kind, Id id) const;
  Id actor(Id a) const { return id(ObjectKind::actor, a); }
  Id action(Id a) const { return id(ObjectKind::action, a); }
  Id script(Id s) const { return id(ObjectKind::script, s); }
  Id group(Id g) const { return id(ObjectKind::group, g); }
  // `object` in `to`: kind none when it is gone (or was none).
  ObjectRef object(ObjectRef object) const;
  Symbol symbol(Symbol name) const;

  // What changed, for people: `to`'s declarations that `from` lacks, and the other way round,
  // each as its kind ("actor", "action", "script", "group", "place", "model") and name, in
  // scene order. The prelude's declarations and the groups made for ungrouped members are never
  // among them.
  struct Declaration {
    const char* kind;
    std::string name;
  };
  const std::vector<Declaration>& added() const { return added_; }
  const std::vector<Declaration>& removed() const { return removed_; }
  // Declarations of both, of those kinds, whose text changed (as the printer writes them: not
  // their comments or layout), in `now`'s order; `was` and `now` are the files `from` and `to`
  // were resolved from. Empty until note_changes() is called.
  void note_changes(const LoadedFiles& was, const LoadedFiles& now);
  const std::vector<Declaration>& changed() const { return changed_; }

 private:
  const Scene& from_;
  Scene& to_;
  // By kind (actor, action, script, group, place, model), [id in from]: the id in to.
  std::vector<Id> ids_[6];
  std::vector<Declaration> added_, removed_, changed_;
};

}  // namespace improv::lang
