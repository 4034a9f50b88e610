#pragma once
// One actor's mind (the paper's Behavior Engine for one actor): a script runs in each of its
// script groups, all groups in parallel in the order they were defined; clauses run in
// sequence, each holding while a wait or continue in it holds ("Individual Scripts").

#include <cstdint>
#include <string_view>
#include <vector>

#include "base/random.h"
#include "lang/renaming.h"
#include "mind/environment.h"
#include "mind/evaluator.h"

namespace improv::mind {

class Mind {
 public:
  // The mind of scene.actors[actor]; `seed` seeds its own random generator.
  Mind(const lang::Scene& scene, Id actor, std::uint64_t seed);

  Id actor() const { return actor_; }

  // At stage time 0, in two phases so that no actor's `starts with` reaches a mind that has not
  // started: first every mind starts the first script of each of its groups, then every mind
  // runs its actor's `starts with`.
  void start_groups(Environment& env);
  void start_with(Environment& env);
  // Instead of both, for a mind that another node ran until now (docs/NETWORK.md, "Who runs a
  // mind"): each group starts again the script the blackboard says it runs, from its first
  // clause; a group the blackboard says idles stays idle.
  void resume(Environment& env);
  // The mind stops running here (another node runs it now): every group idles, every timer and
  // widget is forgotten, as if it had never run.
  void forget();
  // Instead of starting, for the mind of the same actor in a scene reloaded while the stage runs
  // (docs/ARCHITECTURE.md, "Live reload"), once the stage holds the old blackboard's state:
  // it goes on where `old` (of names.from()) was. A group's script that kept its name goes on
  // at the clause it was in: a clause of the same commands keeps its waits and is not entered
  // again, a changed one is entered afresh, and past the script's new end the script starts
  // again. A group whose script is gone, and a new group, start their first script. Timers
  // (`for N seconds`, speech), widgets, the random generator and the last selections go on.
  void carry_over(Environment& env, const Mind& old, const lang::Renaming& names);

  // One update cycle: timers that fall due, then every group's script advances.
  void step(Environment& env);

  // Runs `what` (an action or a script) as though this actor's script had named it, with `it`
  // as its target; `by` is the actor that cued it (kNoId for a directive or this mind).
  void run(Environment& env, ObjectRef what, ObjectRef it, Id by, double seconds = -1);

  // Runs the commands of `clause` (a user's directive) as this actor, now. Holds are ignored.
  void run_directive(Environment& env, const lang::Clause& clause);

  // The oldest `say` this mind asked the stage's speaker for (Environment::speak) and has not
  // heard of takes `seconds` from now on (docs/ARCHITECTURE.md, "Speech"): its `say` event, and
  // the clause that said it holds until then, after which the script's "completed" is true.
  // From the stage, at the start of the step after the say.
  void spoken(Environment& env, double seconds);

  // `prop` answered this actor's `take`: every clause holding on it goes on at its next advance,
  // a refused one after its `otherwise` commands. From the stage, at a commit.
  void answer_take(Id prop, bool granted);

  // What runs in each of the actor's script groups, in scene order (an inspector shows it):
  // the script (kNoId while the group is idle) and the index of its current clause.
  struct Running {
    Id group = kNoId;
    Id script = kNoId;
    std::uint32_t clause = 0;
  };
  std::size_t running_count() const { return runners_.size(); }
  Running running(std::size_t index) const {
    const Runner& r = runners_[index];
    return {r.group, r.script, r.clause};
  }

 private:
  struct Hold {
    double until = 0;      // stage time the hold ends (time holds)
    Id condition = kNoId;  // else: holds while this condition is less than half true
    Id speech = kNoId;     // say: also holds until this script's "completed" is committed true
    bool unheard = false;  // say: its length is not known yet (`until` is infinite till spoken())
    // take: holds until the prop answers; a refusal runs the command's `otherwise` once.
    enum class Answer : std::uint8_t { none, asked, granted, refused, reacted };
    Id take = kNoId;
    Answer answer = Answer::none;
    std::uint32_t otherwise_first = 0, otherwise_count = 0;  // take: in Scene::commands
  };
  struct Runner {
    Id group = kNoId;
    Id script = kNoId;  // kNoId: the group is idle
    std::uint32_t clause = 0;
    std::uint32_t generation = 0;  // counts the scripts started in this group
    bool entered = false;
    bool repeat = false;
    int entries = 0;  // clauses entered in the step at entries_time
    double entries_time = -1;
    ObjectRef it;
    std::vector<Hold> holds;
    // While every hold is a time hold, the clause holds until the latest of them: holding()
    // then needs no look at `holds` (a crowd's minds touch less memory a step).
    bool untimed = false;  // some hold waits for a condition, for speech or for a take's answer
    bool refused = false;  // some take of the clause was refused, and its `otherwise` has not run
    double until = 0;      // the latest time hold's end
    void add_hold(const Hold& hold) {
      holds.push_back(hold);
      if (hold.condition != kNoId || hold.speech != kNoId || hold.take != kNoId) untimed = true;
      if (hold.until > until) until = hold.until;
    }
    void clear_holds() {
      holds.clear();
      untimed = false;
      refused = false;
      until = 0;
    }
  };
  // A `say` the stage's speaker is saying, whose length this mind has yet to hear.
  struct Asked {
    Symbol text;
    Id group = kNoId;  // the group whose script said it (kNoId: a directive)
    Id script = kNoId;
    std::uint32_t generation = 0;  // the group's generation then
  };
  struct Timer {
    enum class Kind : std::uint8_t { rest_action, stop_script, said } kind;
    double time;
    Id group;  // rest_action, stop_script: the group
    Id what;   // the action or script it was set for
  };

  Runner* runner_for(Id group);
  void start_script(Environment& env, Runner& runner, Id script, ObjectRef it, Id by);
  void stop_script(Environment& env, Runner& runner, bool replaced);
  void advance(Environment& env, Runner& runner);
  bool holding(Environment& env, Runner& runner);
  // Runs the `otherwise` of each take of the clause that was refused; false when that started a
  // script in the runner's group (the clause is over).
  bool react_to_refusals(Environment& env, Runner& runner);
  void execute(Environment& env, const lang::Command& command, Runner* runner, bool directive);
  void select_action(Environment& env, Id action, ObjectRef it, double seconds);
  double duration(Environment& env, const lang::DurationSpec& spec, ObjectRef it);
  void warn(Environment& env, std::string text);
  // At the first call in a step: its work starts from nothing.
  void begin_step(Environment& env);
  // A warning that this step's work found a loop and ended it, given once for a run of steps
  // that all loop.
  void warn_loop(Environment& env, std::string text);
  // Counts one unit of this step's work (a clause, a script start, a cue) done by `doer` (a
  // script's name); false, with a warning naming it, once the actor's budget for the step is
  // spent.
  bool spend(Environment& env, Symbol doer);

  const lang::Scene& scene_;
  Id actor_;
  Random random_;
  std::vector<Runner> runners_;  // one per script group the actor plays, in scene order
  std::vector<Id> selected_;     // per scene group: the action this mind selected last
  std::vector<Timer> timers_;
  std::vector<Asked> asked_;     // in the order asked
  int work_ = 0;                 // units spent in the step at work_time_
  double work_time_ = -1;        // the stage time of the step this mind last worked in
  bool looping_ = false;         // this step found a loop (and ended it)
  bool was_looping_ = false;     // the step before did
  std::vector<Symbol> widgets_;  // the labels of the widgets this actor shows now
  int start_depth_ = 0;
  Symbol completed_;
  Scratch scratch_;  // "completed", if the scene ever names it
};

// How long saying `text` takes without a speaker: about 150 words a minute, at least a second.
double estimated_speech_seconds(std::string_view text);

}  // namespace improv::mind
