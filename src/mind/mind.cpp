#include "mind/mind.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/overloaded.h"
#include "mind/decision.h"
#include "mind/evaluator.h"

namespace improv::mind {
namespace {

// A script whose clauses all pass at once and repeat would loop forever inside one step; past
// this many clause entries in one step its group waits for the next step (the actor's other
// groups go on).
constexpr int kMaxClausesPerStep = 256;
// All the work one actor may do in one step, whatever the path (its scripts' clauses, the
// scripts it starts, the cues it sends, directives): past it, the rest of its step waits for
// the next step. Scripts that cue or start each other in a ring cannot freeze the stage.
constexpr int kWorkPerStep = 1024;
// Widgets one actor may show at once: every page that connects is sent them all.
constexpr std::size_t kMaxWidgets = 64;
// Scripts that start scripts that start scripts, all in one step, nest no deeper than this:
// bounded work, and a bounded stack.
constexpr int kMaxStartDepth = 32;
// Stage times are multiples of the step; compare them with room for rounding.
constexpr double kTimeEpsilon = 1e-9;
// Headless speech: about 150 words a minute.
constexpr double kWordsPerSecond = 2.5;

}  // namespace

Mind::Mind(const lang::Scene& scene, Id actor, std::uint64_t seed)
    : scene_(scene),
      actor_(actor),
      random_(seed),
      selected_(scene.groups.size(), kNoId),
      completed_(scene.names.find("completed")) {
  for (Id group : scene.actors[actor].groups) {
    if (scene.groups[group].kind == lang::GroupKind::scripts) {
      Runner runner;
      runner.group = group;
      runners_.push_back(runner);
    }
  }
}

Mind::Runner* Mind::runner_for(Id group) {
  for (Runner& runner : runners_) {
    if (runner.group == group) return &runner;
  }
  return nullptr;
}

void Mind::warn(World& world, std::string text) { world.emit({actor_, Event::Warning{text}}); }

void Mind::begin_step(World& world) {
  if (world.time() == work_time_) return;
  work_time_ = world.time();
  work_ = 0;
  was_looping_ = looping_;
  looping_ = false;
}

void Mind::warn_loop(World& world, std::string text) {
  begin_step(world);
  // Once for a run of steps that all loop: a scene that loops for good says so once.
  if (!looping_ && !was_looping_) warn(world, std::move(text));
  looping_ = true;
}

bool Mind::spend(World& world, Symbol doer) {
  begin_step(world);
  if (work_ < kWorkPerStep) {
    ++work_;
    return true;
  }
  std::string who = doer.valid() ? "\"" + scene_.names.text(doer) + "\"" : "a directive";
  warn_loop(world, who + " loops without waiting: " + std::to_string(kWorkPerStep) +
                       " clauses, script starts and cues in one step; the rest waits for the "
                       "next step");
  return false;
}

void Mind::start_groups(World& world) {
  // A prop runs nothing unless it is given scripts (`uses`, `starts with`, a cue, a directive).
  const lang::Actor& actor = scene_.actors[actor_];
  if (actor.prop && !actor.explicit_groups) return;
  for (Runner& runner : runners_) {
    const lang::Group& group = scene_.groups[runner.group];
    if (!group.implicit && !group.members.empty()) {
      start_script(world, runner, group.members.front(), {}, kNoId);
    }
  }
}

void Mind::start_with(World& world) {
  const lang::Actor& actor = scene_.actors[actor_];
  for (std::uint32_t i = 0; i < actor.starts_count; ++i) {
    execute(world, scene_.commands[actor.starts_first + i], nullptr, true);
  }
}

void Mind::step(World& world) {
  double now = world.time();
  for (std::size_t i = 0; i < timers_.size();) {
    Timer timer = timers_[i];
    if (timer.time > now + kTimeEpsilon) {
      ++i;
      continue;
    }
    timers_.erase(timers_.begin() + static_cast<std::ptrdiff_t>(i));
    switch (timer.kind) {
      case Timer::Kind::rest_action: {
        const lang::Group& group = scene_.groups[timer.group];
        if (selected_[timer.group] != timer.what) break;  // something else was selected since
        if (!group.implicit && !group.members.empty()) {
          select_action(world, group.members.front(), {}, -1);
        } else {
          selected_[timer.group] = kNoId;
          world.release_action(actor_, timer.what);
          world.emit({actor_, Event::ActionRelease{timer.group, timer.what}});
        }
        break;
      }
      case Timer::Kind::stop_script: {
        Runner* runner = runner_for(timer.group);
        if (runner && runner->script == timer.what) {
          stop_script(world, *runner, false);
          const lang::Group& group = scene_.groups[timer.group];
          if (!group.implicit && group.members.front() != timer.what) {
            start_script(world, *runner, group.members.front(), {}, kNoId);
          }
        }
        break;
      }
      case Timer::Kind::said:
        world.set_property({{lang::ObjectKind::script, timer.what}, completed_, {}}, Value::of(1.0),
                           actor_);
        break;
    }
  }
  for (Runner& runner : runners_) advance(world, runner);
}

void Mind::start_script(World& world, Runner& runner, Id script, ObjectRef it, Id by) {
  // Scripts that start each other at once (a group's first script running another of its
  // group, which finishes at once and so brings the first back) would recurse without end in
  // one step; past a depth, the start waits: the group idles until the next selection.
  if (start_depth_ >= kMaxStartDepth) {
    warn_loop(world, "scripts start each other without waiting; \"" +
                         scene_.names.text(scene_.scripts[script].name) + "\" is not started");
    return;
  }
  if (!spend(world, scene_.scripts[script].name)) return;
  struct Depth {
    int& depth;
    explicit Depth(int& d) : depth(++d) {}
    ~Depth() { --depth; }
  } depth(start_depth_);
  if (runner.script != kNoId) stop_script(world, runner, true);
  runner.script = script;
  ++runner.generation;
  runner.clause = 0;
  runner.entered = false;
  runner.repeat = false;
  runner.it = it;
  runner.clear_holds();
  world.publish_script(actor_, runner.group, script);
  world.emit({actor_, Event::ScriptStart{runner.group, script, by}});
  advance(world, runner);
}

void Mind::stop_script(World& world, Runner& runner, bool replaced) {
  world.emit({actor_, Event::ScriptStop{runner.group, runner.script, replaced}});
  if (!replaced) world.finish_script(actor_, runner.script);
  runner.script = kNoId;
  runner.clear_holds();
  world.publish_script(actor_, runner.group, kNoId);
}

bool Mind::holding(World& world, Runner& runner) {
  if (!runner.untimed) return world.time() + kTimeEpsilon < runner.until;
  Context context{world, actor_, runner.it, random_, scratch_};
  for (const Hold& hold : runner.holds) {
    if (hold.speech != kNoId) {
      if (world.time() + kTimeEpsilon < hold.until) return true;
      // Committed: other scripts waiting for "completed" see it while this one runs.
      if (world.property({{lang::ObjectKind::script, hold.speech}, completed_, {}}, kNoId)
              .as_number() < kHolds) {
        return true;
      }
    } else if (hold.condition != kNoId) {
      if (truth(hold.condition, context) < kHolds) return true;
    } else if (world.time() + kTimeEpsilon < hold.until) {
      return true;
    }
  }
  return false;
}

void Mind::advance(World& world, Runner& runner) {
  if (runner.entries_time != world.time()) {  // a new step
    runner.entries_time = world.time();
    runner.entries = 0;
  }
  while (runner.script != kNoId) {
    const lang::Script& script = scene_.scripts[runner.script];
    if (runner.clause >= script.clauses.size()) {
      // Past its last clause: the group goes back to its first member; when that one ends
      // too, the group idles until something is selected.
      Id finished = runner.script;
      stop_script(world, runner, false);
      const lang::Group& group = scene_.groups[runner.group];
      if (!group.implicit && group.members.front() != finished) {
        start_script(world, runner, group.members.front(), {}, kNoId);
      }
      return;
    }
    if (!runner.entered) {
      if (++runner.entries > kMaxClausesPerStep) {
        warn_loop(world, "script \"" + scene_.names.text(script.name) +
                             "\" repeats without waiting; it goes on next step");
        return;
      }
      if (!spend(world, script.name)) return;
      runner.entered = true;
      runner.clear_holds();
      runner.repeat = false;
      const lang::Clause& clause = script.clauses[runner.clause];
      const std::uint32_t generation = runner.generation;
      for (std::uint32_t i = 0; i < clause.count; ++i) {
        execute(world, scene_.commands[clause.first + i], &runner, false);
        // The clause started a script in this group (another, or this one again), which has
        // already run on from its own first clause: this instance's clause is over.
        if (runner.generation != generation) return;
      }
    }
    if (holding(world, runner)) return;
    runner.clause = runner.repeat ? 0 : runner.clause + 1;
    runner.entered = false;
  }
}

double Mind::duration(World& world, const lang::DurationSpec& spec, ObjectRef it) {
  if (spec.seconds.empty()) return -1;
  Context context{world, actor_, it, random_, scratch_};
  double low = evaluate(spec.seconds, context).as_number();
  double seconds = low;
  if (!spec.seconds_high.empty()) {
    double high = evaluate(spec.seconds_high, context).as_number();
    seconds = random_.between(std::min(low, high), std::max(low, high));
  }
  return std::max(0.0, seconds * spec.unit);
}

void Mind::select_action(World& world, Id action, ObjectRef it, double seconds) {
  const lang::Action& definition = scene_.actions[action];
  Id group = definition.group;
  selected_[group] = action;
  // An action that walks or turns toward something names it in its definition (`moves to
  // center`, `turns toward it`); `it` there is the target the command gave.
  const std::optional<lang::Program>& toward =
      definition.moves_to ? definition.moves_to : definition.turns_toward;
  ObjectRef target = it;
  if (toward) {
    Context context{world, actor_, it, random_, scratch_};
    Value v = evaluate(*toward, context);
    target = v.kind == Value::Kind::object ? v.object() : ObjectRef{};
  }
  world.select_action(actor_, action,
                      target.kind == lang::ObjectKind::none ? std::nullopt : std::optional(target));
  world.emit({actor_, Event::ActionSelect{group, action, seconds}});
  if (seconds >= 0) {
    timers_.push_back({Timer::Kind::rest_action, world.time() + seconds, group, action});
  }
}

void Mind::run(World& world, ObjectRef what, ObjectRef it, Id by, double seconds) {
  const lang::Actor& actor = scene_.actors[actor_];
  auto plays = [&](Id group) {
    for (Id g : actor.groups) {
      if (g == group) return true;
    }
    return false;
  };
  if (what.kind == lang::ObjectKind::action) {
    Id group = scene_.actions[what.id].group;
    if (!plays(group)) {
      warn(world, "\"" + scene_.names.text(scene_.actions[what.id].name) +
                      "\" is in a group this actor does not play");
      return;
    }
    select_action(world, what.id, it, seconds);
  } else if (what.kind == lang::ObjectKind::script) {
    Runner* runner = runner_for(scene_.scripts[what.id].group);
    if (!runner) {
      warn(world, "\"" + scene_.names.text(scene_.scripts[what.id].name) +
                      "\" is in a group this actor does not play");
      return;
    }
    if (seconds >= 0) {
      timers_.push_back({Timer::Kind::stop_script, world.time() + seconds, runner->group, what.id});
    }
    start_script(world, *runner, what.id, it, by);
  } else {
    warn(world, "only an action or a script can be run");
  }
}

void Mind::run_directive(World& world, const lang::Clause& clause) {
  for (std::uint32_t i = 0; i < clause.count; ++i) {
    execute(world, scene_.commands[clause.first + i], nullptr, true);
  }
}

void Mind::execute(World& world, const lang::Command& command, Runner* runner, bool directive) {
  using C = lang::Command;
  ObjectRef it = runner ? runner->it : ObjectRef{};
  Context context{world, actor_, it, random_, scratch_};
  // What `to T` names (nothing without it). Evaluate it once: T may choose, which draws from
  // the actor's generator and reports the choice.
  auto target = [&](const lang::Program& to) -> ObjectRef {
    if (to.empty()) return {};
    Value v = evaluate(to, context);
    return v.kind == Value::Kind::object ? v.object() : ObjectRef{};
  };
  auto can_hold = [&] {
    if (runner && !directive) return true;
    warn(world, "wait and continue only hold inside a script");
    return false;
  };
  std::visit(
      Overloaded{
          [&](const C::Run& c) {
            ObjectRef to = target(c.target);
            run(world, c.what, to, kNoId, duration(world, c.duration, it));
          },
          [&](const C::Choose& c) {
            auto picked = choose(c.choice, context);
            if (!picked) return;
            if (picked->kind != lang::ObjectKind::action &&
                picked->kind != lang::ObjectKind::script) {
              warn(world,
                   "'choose from' picked an actor or place, which cannot be run; use it as a "
                   "target");
              return;
            }
            ObjectRef to = target(c.target);
            run(world, *picked, to, kNoId, duration(world, c.duration, it));
          },
          [&](const C::HoldFor& c) {
            if (!can_hold()) return;
            Hold hold;
            hold.until = world.time() + duration(world, c.duration, it);
            runner->add_hold(hold);
          },
          [&](const C::HoldUntil& c) {
            if (!can_hold()) return;
            Hold hold;
            hold.condition = c.condition;
            runner->add_hold(hold);
          },
          [&](const C::Repeat&) {
            if (runner) runner->repeat = true;
          },
          [&](const C::Set& c) {
            if (!c.property) return;
            PropertyKey key{resolve(c.property->owner, context), c.property->name, {}};
            if (c.property->argument) key.argument = resolve(*c.property->argument, context);
            if (key.owner.kind == lang::ObjectKind::none) {
              warn(world, "'set' found nobody to set the property of");
              return;
            }
            Value value = evaluate(c.value, context);
            world.set_property(key, value, actor_);
            world.emit({actor_, Event::PropertySet{key, value}});
          },
          [&](const C::Cue& c) {
            // A cue is work for this step; what it starts in its recipients is theirs (so a
            // cue to a whole crowd reaches everyone).
            if (!spend(world, runner && runner->script != kNoId
                                  ? scene_.scripts[runner->script].name
                                  : Symbol{})) {
              return;
            }
            // The recipients live in a scratch frame: a cue can come back to this mind before
            // the loop below ends (A cues B, whose script cues A).
            if (scratch_.depth == scratch_.frames.size()) scratch_.frames.emplace_back();
            Scratch::Frame& frame = scratch_.frames[scratch_.depth++];
            frame.candidates.clear();
            frame.weights.clear();
            expand_candidates(c.recipients, context, frame.candidates, frame.weights);
            std::erase_if(frame.candidates,
                          [](ObjectRef r) { return r.kind != lang::ObjectKind::actor; });
            ObjectRef their_it =
                c.target.empty() ? ObjectRef{lang::ObjectKind::actor, actor_} : target(c.target);
            world.emit({actor_, Event::Cue{c.what, frame.candidates}});
            for (ObjectRef recipient : frame.candidates) {
              world.cue(recipient.id, c.what, their_it, actor_);
            }
            --scratch_.depth;
          },
          [&](const C::Say& c) {
            Event::Say say{scene_.names.text(c.text)};
            int words = 0;
            bool in_word = false;
            for (char ch : say.text) {
              bool letter = ch != ' ' && ch != '\t' && ch != '\n';
              if (letter && !in_word) ++words;
              in_word = letter;
            }
            say.seconds = std::max(1.0, words / kWordsPerSecond);
            world.emit({actor_, say});
            // Speaking holds the clause until the words are said; then the script's
            // "completed" property becomes true, and the clause goes on once that is
            // committed, so that other scripts waiting for it (`current "Joke" is
            // "completed"`) see it while this one runs.
            if (runner && runner->script != kNoId) {
              Hold speech;
              speech.until = world.time() + say.seconds;
              if (completed_.valid()) {
                speech.speech = runner->script;
                world.set_property({{lang::ObjectKind::script, runner->script}, completed_, {}},
                                   Value::of(0.0), actor_);
                timers_.push_back({Timer::Kind::said, speech.until, runner->group, runner->script});
              }
              runner->add_hold(speech);
            }
          },
          [&](const C::Native& c) {
            ObjectRef to = target(c.target);
            world.native_command(c.index, actor_, to.kind != lang::ObjectKind::none ? to : it);
          },
          [&](const C::Steer& c) { world.steer(actor_, c.how); },
          [&](const C::Show& c) {
            if (std::find(widgets_.begin(), widgets_.end(), c.label) == widgets_.end()) {
              if (widgets_.size() >= kMaxWidgets) {
                warn(world, "\"" + scene_.names.text(c.label) +
                                "\" is not shown: an actor shows at most " +
                                std::to_string(kMaxWidgets) + " widgets at once");
                return;
              }
              widgets_.push_back(c.label);
            }
            world.emit({actor_, Event::WidgetShow{scene_.names.text(c.label), &c}});
          },
          [&](const C::Hide& c) {
            auto showing = std::find(widgets_.begin(), widgets_.end(), c.label);
            if (showing != widgets_.end()) widgets_.erase(showing);
            world.emit({actor_, Event::WidgetHide{scene_.names.text(c.label)}});
          },
      },
      command.what);
}

}  // namespace improv::mind
