#pragma once
// Extending Improv from C++. The paper's language "is written as an extension of the system
// language, [so] as users become more experienced they can easily migrate from scripting
// entirely using the high-level english-style syntax, to extending the system through
// low-level algorithmic control." A program registers commands, conditions and interpolant
// signals here; scripts then use them by name, like built-ins:
//
//   improv::Extensions extensions;
//   extensions.add_command("stretch", [](improv::Actor& actor) { actor.run("Stretch"); });
//   extensions.add_condition("it is night", [](const improv::Actor& a) { return a.time() > 60; });
//   extensions.add_signal("pulse", 1, [](std::span<const double> x) { return x[0] * x[0]; });
//
//   define SCRIPT "s" { { "stretch" } { wait until { "it is night" } } }
//   define ACTION "a" { CHEST 0:10 0 0 { pulse(N0) 0 0 } }
//
// Pass `&extensions.natives()` to lang::load_scene and `&extensions` in StageOptions.
// Ownership: the Extensions must outlive every scene and stage that uses it.

#include <cstddef>
#include <deque>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "lang/natives.h"
#include "lang/scene.h"

namespace improv {

namespace world {
class Stage;
}

// An actor, as a native command or condition sees it: what it may read and do, by name. Names
// are looked up when called (natives are not the hot path).
class Actor {
 public:
  Actor(world::Stage& stage, lang::Id actor, lang::ObjectRef it)
      : stage_(stage), id_(actor), it_(it) {}

  std::string_view name() const;
  // Stage seconds now.
  double time() const;
  // The name of the command's target (`it`), or "" when it has none.
  std::string_view target() const;
  // The actor's numeric property (0 when unset or not a number).
  double number(std::string_view property) const;
  // Sets the actor's property, as `set my "property" to value` would; false when no script or
  // declaration of the scene names that property.
  bool set(std::string_view property, double value);
  // Runs the action or script of that name, as a quoted name in a clause would; false when the
  // scene has none.
  bool run(std::string_view action_or_script);

 private:
  world::Stage& stage_;
  lang::Id id_;
  lang::ObjectRef it_;
};

class Extensions {
 public:
  using Command = std::function<void(Actor&)>;
  using Condition = std::function<double(const Actor&)>;  // truth in [0, 1]
  // Called on the body's hot path: it must not allocate. On a stage of several threads
  // (StageOptions::threads) it is called from them at once, so it must be safe to call so: a
  // pure function of its arguments, as an interpolant is. (Commands and conditions are called
  // on the stage's own thread only.)
  using Signal = std::function<double(std::span<const double>)>;

  void add_command(std::string name, Command command);
  void add_condition(std::string name, Condition condition);
  void add_signal(std::string name, std::size_t arity, Signal signal);

  // The names and signal functions, for lang::load_scene.
  const lang::Natives& natives() const { return natives_; }

  // For the stage.
  void run_command(lang::Id index, Actor& actor) const { commands_[index](actor); }
  double condition(lang::Id index, const Actor& actor) const { return conditions_[index](actor); }

 private:
  lang::Natives natives_;
  std::deque<Command> commands_;  // deques: registering more keeps earlier ones where they are
  std::deque<Condition> conditions_;
  std::deque<Signal> signals_;
};

}  // namespace improv
