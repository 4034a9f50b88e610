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

double estimated_speech_seconds(std::string_view text) {
  int words = 0;
  bool in_word = false;
  for (char ch : text) {
    bool letter = ch != ' ' && ch != '\t' && ch != '\n';
    if (letter && !in_word) ++words;
    in_word = letter;
  }
  return std::max(1.0, words / kWordsPerSecond);
}

void Mind::spoken(Environment& env, double seconds) {
  if (asked_.empty()) return;  // forgotten since (forget())
  const Asked asked = asked_.front();
  asked_.erase(asked_.begin());
  env.emit({actor_, Event::Say{scene_.names.text(asked.text), seconds}});
  if (asked.script == kNoId) return;
  const double until = env.time() + seconds;
  if (completed_.valid()) timers_.push_back({Timer::Kind::said, until, asked.group, asked.script});
  Runner* runner = runner_for(asked.group);
  if (!runner || runner->generation != asked.generation) return;  // the script was replaced
  for (Hold& hold : runner->holds) {
    if (!hold.unheard) continue;
    hold.unheard = false;
    hold.until = until;
    break;
  }
  runner->until = 0;
  for (const Hold& hold : runner->holds) runner->until = std::max(runner->until, hold.until);
}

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

void Mind::warn(Environment& env, std::string text) { env.emit({actor_, Event::Warning{text}}); }

void Mind::begin_step(Environment& env) {
  if (env.time() == work_time_) return;
  work_time_ = env.time();
  work_ = 0;
  was_looping_ = looping_;
  looping_ = false;
}

void Mind::warn_loop(Environment& env, std::string text) {
  begin_step(env);
  // Once for a run of steps that all loop: a scene that loops for good says so once.
  if (!looping_ && !was_looping_) warn(env, std::move(text));
  looping_ = true;
}

bool Mind::spend(Environment& env, Symbol doer) {
  begin_step(env);
  if (work_ < kWorkPerStep) {
    ++work_;
    return true;
  }
  std::string who = doer.valid() ? "\"" + scene_.names.text(doer) + "\"" : "a directive";
  warn_loop(env, who + " loops without waiting: " + std::to_string(kWorkPerStep) +
                     " clauses, script starts and cues in one step; the rest waits for the "
                     "next step");
  return false;
}

void Mind::start_groups(Environment& env) {
  // A prop runs nothing unless it is given scripts (`uses`, `starts with`, a cue, a directive).
  const lang::Actor& actor = scene_.actors[actor_];
  if (actor.prop && !actor.explicit_groups) return;
  for (Runner& runner : runners_) {
    const lang::Group& group = scene_.groups[runner.group];
    if (!group.implicit && !group.members.empty()) {
      start_script(env, runner, group.members.front(), {}, kNoId);
    }
  }
}

void Mind::start_with(Environment& env) {
  const lang::Actor& actor = scene_.actors[actor_];
  for (std::uint32_t i = 0; i < actor.starts_count; ++i) {
    execute(env, scene_.commands[actor.starts_first + i], nullptr, true);
  }
}

void Mind::resume(Environment& env) {
  for (Runner& runner : runners_) {
    const Id script = env.running_script(actor_, runner.group);
    if (script != kNoId) start_script(env, runner, script, {}, kNoId);
  }
}

void Mind::forget() {
  for (Runner& runner : runners_) {
    const Id group = runner.group;
    runner = Runner();
    runner.group = group;
  }
  std::fill(selected_.begin(), selected_.end(), kNoId);
  timers_.clear();
  asked_.clear();
  widgets_.clear();
  looping_ = was_looping_ = false;
}

namespace {

// Whether two clauses are the same commands, kind for kind: then a hold that one's commands made
// is the other's at the same place.
bool same_shape(const lang::Scene& a, const lang::Clause& x, const lang::Scene& b,
                const lang::Clause& y) {
  if (x.count != y.count) return false;
  for (std::uint32_t i = 0; i < x.count; ++i) {
    if (a.commands[x.first + i].what.index() != b.commands[y.first + i].what.index()) return false;
  }
  return true;
}

}  // namespace

void Mind::carry_over(Environment& env, const Mind& old, const lang::Renaming& names) {
  const lang::Scene& was = names.from();
  random_ = old.random_;
  for (Id g = 0; g < old.selected_.size(); ++g) {
    const Id group = names.group(g);
    if (group != kNoId && old.selected_[g] != kNoId)
      selected_[group] = names.action(old.selected_[g]);
  }
  for (const Timer& t : old.timers_) {
    const Id group = names.group(t.group);
    const Id what =
        t.kind == Timer::Kind::rest_action ? names.action(t.what) : names.script(t.what);
    if (group != kNoId && what != kNoId) timers_.push_back({t.kind, t.time, group, what});
  }
  for (Symbol label : old.widgets_) widgets_.push_back(names.symbol(label));
  for (const Asked& a : old.asked_) {  // each is heard once (spoken), so none may be lost
    asked_.push_back(
        {names.symbol(a.text), names.group(a.group), names.script(a.script), a.generation});
  }
  // A prop that runs nothing (start_groups) goes on running nothing.
  const lang::Actor& actor = scene_.actors[actor_];
  const bool runs = !actor.prop || actor.explicit_groups;
  for (Runner& runner : runners_) {
    const Runner* before = nullptr;
    for (const Runner& r : old.runners_) {
      if (names.group(r.group) == runner.group) before = &r;
    }
    const Id script = before && before->script != kNoId ? names.script(before->script) : kNoId;
    const lang::Group& group = scene_.groups[runner.group];
    if (script == kNoId) {
      // Idle before and still: it stays idle; else (its script is gone, or the group is new)
      // it starts as at time 0.
      const bool idle = before && before->script == kNoId;
      if (!idle && runs && !group.implicit && !group.members.empty()) {
        start_script(env, runner, group.members.front(), {}, kNoId);
      }
      continue;
    }
    const std::vector<lang::Clause>& clauses = scene_.scripts[script].clauses;
    const lang::ObjectRef it = names.object(before->it);
    if (before->clause >= clauses.size()) {
      start_script(env, runner, script, it, kNoId);
      continue;
    }
    runner.script = script;
    runner.generation = before->generation;
    runner.clause = before->clause;
    runner.it = it;
    runner.repeat = before->repeat;
    runner.clear_holds();
    const lang::Clause& now = clauses[runner.clause];
    const lang::Clause& then = was.scripts[before->script].clauses[before->clause];
    runner.entered = before->entered && same_shape(was, then, scene_, now);
    if (!runner.entered) continue;  // entered at the next step
    // The clause's holds, each moved to the command of the new clause that stands where its
    // own did; one whose command cannot be found (a wait in an `otherwise`) is let go.
    for (const Hold& hold : before->holds) {
      Hold moved = hold;
      if (hold.speech != kNoId) moved.speech = names.script(hold.speech);
      if (hold.take != kNoId) moved.take = names.actor(hold.take);
      bool found = hold.condition == kNoId && hold.take == kNoId;
      for (std::uint32_t i = 0; i < then.count && !found; ++i) {
        const auto& a = was.commands[then.first + i].what;
        const auto& b = scene_.commands[now.first + i].what;
        if (const auto* w = std::get_if<lang::Command::HoldUntil>(&a);
            w && hold.condition != kNoId && w->condition == hold.condition) {
          moved.condition = std::get<lang::Command::HoldUntil>(b).condition;
          found = true;
        }
        if (const auto* t = std::get_if<lang::Command::Take>(&a);
            t && hold.take != kNoId && t->otherwise_first == hold.otherwise_first) {
          moved.otherwise_first = std::get<lang::Command::Take>(b).otherwise_first;
          moved.otherwise_count = std::get<lang::Command::Take>(b).otherwise_count;
          found = true;
        }
      }
      if ((hold.speech != kNoId && moved.speech == kNoId) ||
          (hold.take != kNoId && moved.take == kNoId)) {
        found = false;
      }
      if (!found) continue;
      runner.add_hold(moved);
      if (moved.answer == Hold::Answer::refused) runner.refused = true;
    }
  }
}

void Mind::step(Environment& env) {
  double now = env.time();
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
          select_action(env, group.members.front(), {}, -1);
        } else {
          selected_[timer.group] = kNoId;
          env.release_action(actor_, timer.what);
          env.emit({actor_, Event::ActionRelease{timer.group, timer.what}});
        }
        break;
      }
      case Timer::Kind::stop_script: {
        Runner* runner = runner_for(timer.group);
        if (runner && runner->script == timer.what) {
          stop_script(env, *runner, false);
          const lang::Group& group = scene_.groups[timer.group];
          if (!group.implicit && group.members.front() != timer.what) {
            start_script(env, *runner, group.members.front(), {}, kNoId);
          }
        }
        break;
      }
      case Timer::Kind::said:
        env.set_property({{lang::ObjectKind::script, timer.what}, completed_, {}}, Value::of(1.0),
                         actor_);
        break;
    }
  }
  for (Runner& runner : runners_) advance(env, runner);
}

void Mind::start_script(Environment& env, Runner& runner, Id script, ObjectRef it, Id by) {
  // Scripts that start each other at once (a group's first script running another of its
  // group, which finishes at once and so brings the first back) would recurse without end in
  // one step; past a depth, the start waits: the group idles until the next selection.
  if (start_depth_ >= kMaxStartDepth) {
    warn_loop(env, "scripts start each other without waiting; \"" +
                       scene_.names.text(scene_.scripts[script].name) + "\" is not started");
    return;
  }
  if (!spend(env, scene_.scripts[script].name)) return;
  struct Depth {
    int& depth;
    explicit Depth(int& d) : depth(++d) {}
    ~Depth() { --depth; }
  } depth(start_depth_);
  if (runner.script != kNoId) stop_script(env, runner, true);
  runner.script = script;
  ++runner.generation;
  runner.clause = 0;
  runner.entered = false;
  runner.repeat = false;
  runner.it = it;
  runner.clear_holds();
  env.publish_script(actor_, runner.group, script);
  env.emit({actor_, Event::ScriptStart{runner.group, script, by}});
  advance(env, runner);
}

void Mind::stop_script(Environment& env, Runner& runner, bool replaced) {
  env.emit({actor_, Event::ScriptStop{runner.group, runner.script, replaced}});
  if (!replaced) env.finish_script(actor_, runner.script);
  runner.script = kNoId;
  runner.clear_holds();
  env.publish_script(actor_, runner.group, kNoId);
}

bool Mind::holding(Environment& env, Runner& runner) {
  if (!runner.untimed) return env.time() + kTimeEpsilon < runner.until;
  Context context{env, actor_, runner.it, random_, scratch_};
  for (const Hold& hold : runner.holds) {
    if (hold.take != kNoId) {
      if (hold.answer == Hold::Answer::asked) return true;
    } else if (hold.speech != kNoId) {
      if (env.time() + kTimeEpsilon < hold.until) return true;
      // Committed: other scripts waiting for "completed" see it while this one runs.
      if (env.property({{lang::ObjectKind::script, hold.speech}, completed_, {}}, kNoId)
              .as_number() < kHolds) {
        return true;
      }
    } else if (hold.condition != kNoId) {
      if (truth(hold.condition, context) < kHolds) return true;
    } else if (env.time() + kTimeEpsilon < hold.until) {
      return true;
    }
  }
  return false;
}

void Mind::advance(Environment& env, Runner& runner) {
  if (runner.entries_time != env.time()) {  // a new step
    runner.entries_time = env.time();
    runner.entries = 0;
  }
  while (runner.script != kNoId) {
    const lang::Script& script = scene_.scripts[runner.script];
    if (runner.clause >= script.clauses.size()) {
      // Past its last clause: the group goes back to its first member; when that one ends
      // too, the group idles until something is selected.
      Id finished = runner.script;
      stop_script(env, runner, false);
      const lang::Group& group = scene_.groups[runner.group];
      if (!group.implicit && group.members.front() != finished) {
        start_script(env, runner, group.members.front(), {}, kNoId);
      }
      return;
    }
    if (!runner.entered) {
      if (++runner.entries > kMaxClausesPerStep) {
        warn_loop(env, "script \"" + scene_.names.text(script.name) +
                           "\" repeats without waiting; it goes on next step");
        return;
      }
      if (!spend(env, script.name)) return;
      runner.entered = true;
      runner.clear_holds();
      runner.repeat = false;
      const lang::Clause& clause = script.clauses[runner.clause];
      const std::uint32_t generation = runner.generation;
      for (std::uint32_t i = 0; i < clause.count; ++i) {
        execute(env, scene_.commands[clause.first + i], &runner, false);
        // The clause started a script in this group (another, or this one again), which has
        // already run on from its own first clause: this instance's clause is over.
        if (runner.generation != generation) return;
      }
    }
    if (!react_to_refusals(env, runner)) return;
    if (holding(env, runner)) return;
    runner.clause = runner.repeat ? 0 : runner.clause + 1;
    runner.entered = false;
  }
}

void Mind::answer_take(Id prop, bool granted) {
  for (Runner& runner : runners_) {
    for (Hold& hold : runner.holds) {
      if (hold.take == prop && hold.answer == Hold::Answer::asked) {
        hold.answer = granted ? Hold::Answer::granted : Hold::Answer::refused;
        if (!granted) runner.refused = true;
      }
    }
  }
}

bool Mind::react_to_refusals(Environment& env, Runner& runner) {
  if (!runner.refused) return true;
  runner.refused = false;
  const std::uint32_t generation = runner.generation;
  // By index: the commands may add holds to the clause (`otherwise wait 2 seconds`).
  for (std::size_t i = 0; i < runner.holds.size(); ++i) {
    Hold& hold = runner.holds[i];
    if (hold.answer != Hold::Answer::refused) continue;
    hold.answer = Hold::Answer::reacted;
    const std::uint32_t first = hold.otherwise_first, count = hold.otherwise_count;
    for (std::uint32_t k = 0; k < count; ++k) {
      execute(env, scene_.commands[first + k], &runner, false);
      if (runner.generation != generation) return false;
    }
  }
  return true;
}

double Mind::duration(Environment& env, const lang::DurationSpec& spec, ObjectRef it) {
  if (spec.seconds.empty()) return -1;
  Context context{env, actor_, it, random_, scratch_};
  double low = evaluate(spec.seconds, context).as_number();
  double seconds = low;
  if (!spec.seconds_high.empty()) {
    double high = evaluate(spec.seconds_high, context).as_number();
    seconds = random_.between(std::min(low, high), std::max(low, high));
  }
  return std::max(0.0, seconds * spec.unit);
}

void Mind::select_action(Environment& env, Id action, ObjectRef it, double seconds) {
  const lang::Action& definition = scene_.actions[action];
  Id group = definition.group;
  selected_[group] = action;
  // An action that walks or turns toward something names it in its definition (`moves to
  // center`, `turns toward it`); `it` there is the target the command gave.
  const std::optional<lang::Program>& toward =
      definition.moves_to ? definition.moves_to : definition.turns_toward;
  ObjectRef target = it;
  if (toward) {
    Context context{env, actor_, it, random_, scratch_};
    Value v = evaluate(*toward, context);
    target = v.kind == Value::Kind::object ? v.object() : ObjectRef{};
  }
  env.select_action(actor_, action,
                    target.kind == lang::ObjectKind::none ? std::nullopt : std::optional(target));
  env.emit({actor_, Event::ActionSelect{group, action, seconds}});
  if (seconds >= 0) {
    timers_.push_back({Timer::Kind::rest_action, env.time() + seconds, group, action});
  }
}

void Mind::run(Environment& env, ObjectRef what, ObjectRef it, Id by, double seconds) {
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
      warn(env, "\"" + scene_.names.text(scene_.actions[what.id].name) +
                    "\" is in a group this actor does not play");
      return;
    }
    select_action(env, what.id, it, seconds);
  } else if (what.kind == lang::ObjectKind::script) {
    Runner* runner = runner_for(scene_.scripts[what.id].group);
    if (!runner) {
      warn(env, "\"" + scene_.names.text(scene_.scripts[what.id].name) +
                    "\" is in a group this actor does not play");
      return;
    }
    if (seconds >= 0) {
      timers_.push_back({Timer::Kind::stop_script, env.time() + seconds, runner->group, what.id});
    }
    start_script(env, *runner, what.id, it, by);
  } else {
    warn(env, "only an action or a script can be run");
  }
}

void Mind::run_directive(Environment& env, const lang::Clause& clause) {
  for (std::uint32_t i = 0; i < clause.count; ++i) {
    execute(env, scene_.commands[clause.first + i], nullptr, true);
  }
}

void Mind::execute(Environment& env, const lang::Command& command, Runner* runner, bool directive) {
  using C = lang::Command;
  ObjectRef it = runner ? runner->it : ObjectRef{};
  Context context{env, actor_, it, random_, scratch_};
  // What `to T` names (nothing without it). Evaluate it once: T may choose, which draws from
  // the actor's generator and reports the choice.
  auto target = [&](const lang::Program& to) -> ObjectRef {
    if (to.empty()) return {};
    Value v = evaluate(to, context);
    return v.kind == Value::Kind::object ? v.object() : ObjectRef{};
  };
  auto can_hold = [&] {
    if (runner && !directive) return true;
    warn(env, "wait and continue only hold inside a script");
    return false;
  };
  std::visit(
      Overloaded{
          [&](const C::Run& c) {
            ObjectRef to = target(c.target);
            run(env, c.what, to, kNoId, duration(env, c.duration, it));
          },
          [&](const C::Choose& c) {
            auto picked = choose(c.choice, context);
            if (!picked) return;
            if (picked->kind != lang::ObjectKind::action &&
                picked->kind != lang::ObjectKind::script) {
              warn(env,
                   "'choose from' picked an actor or place, which cannot be run; use it as a "
                   "target");
              return;
            }
            ObjectRef to = target(c.target);
            run(env, *picked, to, kNoId, duration(env, c.duration, it));
          },
          [&](const C::HoldFor& c) {
            if (!can_hold()) return;
            Hold hold;
            hold.until = env.time() + duration(env, c.duration, it);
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
              warn(env, "'set' found nobody to set the property of");
              return;
            }
            Value value = evaluate(c.value, context);
            env.set_property(key, value, actor_);
            env.emit({actor_, Event::PropertySet{key, value}});
          },
          [&](const C::Cue& c) {
            // A cue is work for this step; what it starts in its recipients is theirs (so a
            // cue to a whole crowd reaches everyone).
            if (!spend(env, runner && runner->script != kNoId ? scene_.scripts[runner->script].name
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
            env.emit({actor_, Event::Cue{c.what, frame.candidates}});
            for (ObjectRef recipient : frame.candidates) {
              env.cue(recipient.id, c.what, their_it, actor_);
            }
            --scratch_.depth;
          },
          [&](const C::Say& c) {
            // A speaker says it, and tells its length at the next step (spoken()); without
            // one, the length is an estimate, known now.
            const bool heard_later = env.speak(actor_, c.text, command.pos);
            const double seconds = heard_later
                                       ? std::numeric_limits<double>::infinity()
                                       : estimated_speech_seconds(scene_.names.text(c.text));
            if (!heard_later) env.emit({actor_, Event::Say{scene_.names.text(c.text), seconds}});
            const bool scripted = runner && runner->script != kNoId;
            if (heard_later) {
              asked_.push_back({c.text, scripted ? runner->group : kNoId,
                                scripted ? runner->script : kNoId,
                                scripted ? runner->generation : 0});
            }
            // Speaking holds the clause until the words are said; then the script's
            // "completed" property becomes true, and the clause goes on once that is
            // committed, so that other scripts waiting for it (`current "Joke" is
            // "completed"`) see it while this one runs.
            if (scripted) {
              Hold speech;
              speech.until = env.time() + seconds;
              speech.unheard = heard_later;
              if (completed_.valid()) {
                speech.speech = runner->script;
                env.set_property({{lang::ObjectKind::script, runner->script}, completed_, {}},
                                 Value::of(0.0), actor_);
                if (!heard_later) {
                  timers_.push_back(
                      {Timer::Kind::said, speech.until, runner->group, runner->script});
                }
              }
              runner->add_hold(speech);
            }
          },
          [&](const C::Native& c) {
            ObjectRef to = target(c.target);
            env.native_command(c.index, actor_, to.kind != lang::ObjectKind::none ? to : it);
          },
          [&](const C::Steer& c) { env.steer(actor_, c.how); },
          [&](const C::Take& c) {
            ObjectRef prop = target(c.prop);
            if (prop.kind != lang::ObjectKind::actor || prop.id == actor_) {
              warn(env, prop.kind == lang::ObjectKind::actor
                            ? "an actor cannot take itself"
                            : "'take' found no prop or actor to take; nothing is taken");
              return;
            }
            if (env.holder(prop.id) == actor_) {  // held already: granted at once
              env.emit({actor_, Event::Take{prop.id, true}});
              return;
            }
            env.take(actor_, prop.id);
            // The clause holds until the prop answers (a directive's take asks all the same,
            // but nothing waits for it).
            if (runner && !directive) {
              Hold hold;
              hold.take = prop.id;
              hold.answer = Hold::Answer::asked;
              hold.otherwise_first = c.otherwise_first;
              hold.otherwise_count = c.otherwise_count;
              runner->add_hold(hold);
            }
          },
          [&](const C::Drop& c) {
            ObjectRef prop = target(c.prop);
            if (prop.kind != lang::ObjectKind::actor || env.holder(prop.id) != actor_) {
              warn(env, prop.kind == lang::ObjectKind::actor
                            ? "\"" + scene_.names.text(scene_.actors[prop.id].name) +
                                  "\" is not held by this actor, so it cannot drop it"
                            : "'drop' found no prop or actor to drop; nothing is dropped");
              return;
            }
            env.drop(actor_, prop.id);
            env.emit({actor_, Event::Drop{prop.id}});
          },
          [&](const C::Show& c) {
            if (std::find(widgets_.begin(), widgets_.end(), c.label) == widgets_.end()) {
              if (widgets_.size() >= kMaxWidgets) {
                warn(env, "\"" + scene_.names.text(c.label) +
                              "\" is not shown: an actor shows at most " +
                              std::to_string(kMaxWidgets) + " widgets at once");
                return;
              }
              widgets_.push_back(c.label);
            }
            env.emit({actor_, Event::WidgetShow{scene_.names.text(c.label), &c}});
          },
          [&](const C::Hide& c) {
            auto showing = std::find(widgets_.begin(), widgets_.end(), c.label);
            if (showing != widgets_.end()) widgets_.erase(showing);
            env.emit({actor_, Event::WidgetHide{scene_.names.text(c.label)}});
          },
      },
      command.what);
}

}  // namespace improv::mind
