#pragma once
// A mind's environment: what a mind may read and do. The stage (world/) implements it over its
// blackboard: a mind never sees a body, only what bodies published (locations, done actions), and
// every effect it has goes through here so that one step's changes are committed at once.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "lang/renaming.h"
#include "lang/scene.h"

namespace improv::mind {

using lang::Id;
using lang::kNoId;
using lang::ObjectRef;

// A value at run time: a number, a text, an object (actor, place, action, script) or a
// position. "Nothing" is what an unset property reads as; as a number it is 0. Small (24 bytes:
// the kind beside a position's three floats), since minds copy values all the time.
struct Value {
  enum class Kind : std::uint8_t { nothing, number, text, object, position };
  Kind kind = Kind::nothing;
  struct Ref {
    lang::ObjectKind kind;
    Id id;
  };
  struct Position {
    float x, y, z;  // metres
  };
  union {
    double number = 0;
    std::uint32_t text_id;
    Ref ref;
    Position position;
  };

  static Value of(double n) {
    Value v;
    v.kind = Kind::number;
    v.number = n;
    return v;
  }
  static Value of(Symbol s) {
    Value v;
    v.kind = Kind::text;
    v.text_id = s.id;
    return v;
  }
  static Value of(ObjectRef o) {
    Value v;
    v.kind = Kind::object;
    v.ref = {o.kind, o.id};
    return v;
  }
  static Value at(lang::Vec3 p) {
    Value v;
    v.kind = Kind::position;
    v.position = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
    return v;
  }
  Symbol text() const { return Symbol{text_id}; }
  ObjectRef object() const { return {ref.kind, ref.id}; }
  lang::Vec3 where() const { return {position.x, position.y, position.z}; }
  // As a number: numbers themselves, 0 for nothing, 1 for any text or object.
  double as_number() const { return kind == Kind::number ? number : kind == Kind::nothing ? 0 : 1; }
  friend bool operator==(const Value& a, const Value& b) {
    if (a.kind != b.kind) return false;
    switch (a.kind) {
      case Kind::nothing:
        return true;
      case Kind::number:
        return a.number == b.number;
      case Kind::text:
        return a.text_id == b.text_id;
      case Kind::object:
        return a.object() == b.object();
      case Kind::position:
        return a.position.x == b.position.x && a.position.y == b.position.y &&
               a.position.z == b.position.z;
    }
    return false;
  }
};
static_assert(sizeof(Value) == 24, "docs/ARCHITECTURE.md gives the size of a value");

// Whose property, which, and about whom (my "sympathy toward" player).
struct PropertyKey {
  ObjectRef owner;
  Symbol name;
  ObjectRef argument;
  friend bool operator==(const PropertyKey&, const PropertyKey&) = default;
};

// Something a mind did that observers (the trace) may want to know: the actor it is about, and
// one struct per kind of event. Names are given as scene ids; the stage turns them into text.
// The spans and text are valid only during Environment::emit.
struct Event {
  struct ScriptStart {
    Id group = kNoId;
    Id script = kNoId;
    Id by = kNoId;  // the actor that cued it (kNoId: its own mind)
  };
  struct ScriptStop {
    Id group = kNoId;
    Id script = kNoId;
    bool replaced = false;  // another script of the group replaced it (else it finished)
  };
  struct ActionSelect {
    Id group = kNoId;
    Id action = kNoId;
    double seconds = -1;  // `for`; < 0: until something else is selected
  };
  // An action of a group without a rest action is let go (it fades out).
  struct ActionRelease {
    Id group = kNoId;
    Id action = kNoId;
  };
  // The body has ended an action that lasts, walks or turns.
  struct ActionDone {
    Id group = kNoId;
    Id action = kNoId;
  };
  struct Choice {
    Id rule = kNoId;  // based on (kNoId: weights, or none)
    std::span<const ObjectRef> candidates;
    std::span<const double> weights;  // one per candidate
    ObjectRef picked;
  };
  struct PropertySet {
    PropertyKey property;
    Value value;
  };
  struct Cue {
    ObjectRef what;                         // the cued action or script
    std::span<const ObjectRef> recipients;  // actors
  };
  struct Say {
    std::string_view text;
    double seconds = 0;  // how long the words take
  };
  struct Warning {
    std::string_view text;
  };
  struct WidgetShow {
    std::string_view label;
    const lang::Command::Show* widget = nullptr;  // the widget, as its command gives it
  };
  struct WidgetHide {
    std::string_view label;
  };
  // The user's steering of the actor, as it now is.
  struct Steer {
    double speed = 0;               // m/s
    double degrees_per_second = 0;  // its turning (positive: to the left)
  };

  // The prop (or actor) answered the actor's `take`: it is now held by the actor, or refused.
  struct Take {
    Id prop = kNoId;
    bool granted = false;
  };
  // The actor let go of what it held (`drop`).
  struct Drop {
    Id prop = kNoId;
  };

  // The scene was reloaded while the stage ran (about no actor): what it added, removed and
  // changed.
  struct SceneReload {
    std::span<const lang::Renaming::Declaration> added, removed, changed;
  };

  Id actor = kNoId;
  std::variant<ScriptStart, ScriptStop, ActionSelect, ActionRelease, ActionDone, Choice,
               PropertySet, Cue, Say, Warning, WidgetShow, WidgetHide, Steer, Take, Drop,
               SceneReload>
      what;
};

// The dense part of the blackboard's properties, which minds read directly on their hot path
// (decision rules judge many candidates): one row of `slots` values per actor, action, script
// and place. The blackboard (env/) owns the storage; this is a view of it.
struct PropertyTable {
  const Value* cells = nullptr;
  std::uint32_t slots = 0;
  std::size_t row_base[4] = {0, 0, 0, 0};  // first row of actors, actions, scripts, places

  // The committed value, or nullptr when the property is not in the table (it then lives in
  // the blackboard's other map).
  const Value* find(ObjectRef owner, std::uint32_t slot) const {
    if (slot >= slots) return nullptr;
    std::size_t row;
    switch (owner.kind) {
      case lang::ObjectKind::actor:
        row = row_base[0];
        break;
      case lang::ObjectKind::action:
        row = row_base[1];
        break;
      case lang::ObjectKind::script:
        row = row_base[2];
        break;
      case lang::ObjectKind::place:
        row = row_base[3];
        break;
      default:
        return nullptr;
    }
    return &cells[(row + owner.id) * slots + slot];
  }
};

class Environment {
 public:
  explicit Environment(const lang::Scene& scene) : scene_(scene) {}
  virtual ~Environment() = default;

  const lang::Scene& scene() const { return scene_; }
  // The dense properties as `reader` may read them directly: the committed table, or, while
  // `reader` has writes of its own written this step, an empty one, which sends every read through
  // property(). (An empty table, the default, always does.)
  const PropertyTable& table(Id reader) const {
    return wrote_ && reader != kNoId && wrote_[reader] ? kNoTable : table_;
  }
  // Stage seconds now.
  virtual double time() const = 0;
  // The actor the user controls, or kNoId.
  virtual Id player() const = 0;
  // Every actor and prop of the cast, in scene order.
  virtual std::span<const Id> cast() const = 0;

  // Committed behaviour state. A property as `reader` sees it: its own writes of this step
  // (a mind reads what it has set, as any sequential program does), else the committed value;
  // kNoId reads the committed value.
  virtual Value property(const PropertyKey& key, Id reader) const = 0;
  virtual std::optional<lang::Vec3> location(ObjectRef object) const = 0;
  virtual bool done(Id actor, ObjectRef action_or_script) const = 0;
  virtual Id running_script(Id actor, Id group) const = 0;

  // Effects: visible to every mind when the step commits.
  virtual void set_property(const PropertyKey& key, const Value& value, Id by) = 0;
  virtual void select_action(Id actor, Id action, std::optional<ObjectRef> target) = 0;
  // The group of `action`, which has no rest action, lets it go (it fades out).
  virtual void release_action(Id actor, Id action) = 0;
  virtual void publish_script(Id actor, Id group, Id script) = 0;
  virtual void finish_script(Id actor, Id script) = 0;
  // Selects `what` (a script or action) in `actor` now, with `it` as its target; from another
  // actor's cue or a user's directive.
  virtual void cue(Id actor, ObjectRef what, ObjectRef it, Id by) = 0;
  // The user's steering of `actor` (`steer forward`, `steer left`, ...): one of its two axes,
  // walking or turning, changes; the other stays.
  virtual void steer(Id actor, lang::Steer how) = 0;

  // Holding (`take`, `drop`; docs/LANGUAGE.md §8.9). Who holds `prop` (an actor or prop) as the
  // actor that asks may know it: the committed holder, less what that actor dropped this step;
  // kNoId for nobody.
  virtual Id holder(Id prop) const {
    (void)prop;
    return kNoId;
  }
  // `actor` asks `prop` to be held by it. The answer comes later (Mind::answer_take), at the
  // commit of this step or, with a network arbiter, of a later one. Without a stage, none comes.
  virtual void take(Id actor, Id prop) { (void)actor, (void)prop; }
  // `actor`, which holds `prop`, lets it go: nobody holds it from the commit on.
  virtual void drop(Id actor, Id prop) { (void)actor, (void)prop; }

  // Speech (`say`, written at `where`): `actor` starts saying `text` in its voice. True when the
  // stage's speaker says it: the mind then hears how long it takes at the start of the next step
  // (Mind::spoken); false when there is no speaker (the mind estimates the length itself).
  virtual bool speak(Id actor, Symbol text, SourcePos where) {
    (void)actor, (void)text, (void)where;
    return false;
  }

  virtual void emit(const Event& event) = 0;
  // `actor`'s script or body divided by zero at `where` (it gave 0): a warning, once a place.
  // Without a stage to say it to (a test's env), nothing.
  virtual void divided_by_zero(Id actor, SourcePos where) { (void)actor, (void)where; }

  // Natives a C++ program added (lang::Natives): a command runs for `actor`, a condition says
  // how true it is for `actor`, with `it` as the target. Without natives they do nothing / 0.
  virtual void native_command(Id index, Id actor, ObjectRef it) {
    (void)index, (void)actor, (void)it;
  }
  virtual double native_condition(Id index, Id actor, ObjectRef it) {
    (void)index, (void)actor, (void)it;
    return 0;
  }

 protected:
  PropertyTable table_;
  const std::uint8_t* wrote_ = nullptr;  // [actor]: has written a property this step

 private:
  static inline const PropertyTable kNoTable{};
  const lang::Scene& scene_;
};

}  // namespace improv::mind

template <>
struct std::hash<improv::mind::PropertyKey> {
  std::size_t operator()(const improv::mind::PropertyKey& k) const {
    std::size_t h = (std::size_t{static_cast<std::uint8_t>(k.owner.kind)} << 56) ^ k.owner.id;
    h = h * 1000003u ^ k.name.id;
    h = h * 1000003u ^
        ((std::size_t{static_cast<std::uint8_t>(k.argument.kind)} << 40) ^ k.argument.id);
    return h;
  }
};
