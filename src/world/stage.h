#pragma once
// The stage: a cast of actors stepped together at a fixed rate, each step the update cycle of
// DESIGN.md — directives in, minds, blackboard commit, bodies, out.

#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "anim/body.h"
#include "mind/mind.h"
#include "world/arbiter.h"
#include "world/blackboard.h"
#include "world/speaker.h"
#include "world/step_log.h"
#include "world/thread_pool.h"

namespace improv {
class Extensions;
}
namespace improv::world {

struct StageOptions {
  double rate = 60;        // steps per second (Hz); values <= 0 are taken as 60
  std::uint64_t seed = 0;  // with the actor's name, seeds each actor's random generator and noise
  bool bodies = true;      // step the bodies (the animation engine)
  const Extensions* extensions = nullptr;  // the natives the scene was loaded with (not owned)
  // [actor]: whether the actor's mind runs on this stage; empty: every actor's. An actor whose
  // mind runs elsewhere (another node's) changes only by apply_remote(); its body runs here.
  std::vector<bool> minds_here = {};
  // The threads that step the minds and the bodies (docs/ARCHITECTURE.md, "Threads"): 1, the
  // calling thread only; 0, as many as the machine has cores. The trace is the same, byte for
  // byte, whatever the number.
  int threads = 1;
  // Actors a thread takes at a time, at least: a phase's run of fewer actors than twice this
  // steps on the calling thread (handing it out would cost more than it saves). 0 is taken as 1.
  std::uint32_t grain = 64;
};

// A command a user (or an outside program) gives an actor: `2.5 Otto "Wave_left"`.
struct Directive {
  double time = 0;  // stage seconds at which it applies (at the start of the first step >= time)
  Id actor = kNoId;
  lang::Clause clause;  // its commands, in the scene's command list
};

// A cue given to an actor whose mind runs on another node (docs/NETWORK.md, the cue subject):
// what the cued actor is to run, with `it`, cued by `by`.
struct RemoteCue {
  Id actor = kNoId;
  lang::ObjectRef what, it;
  Id by = kNoId;
};

class Stage;

// Watches a stage without the stage knowing what it does (the trace, a viewer).
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_event(const Stage& stage, const mind::Event& event) = 0;
  // After every step's bodies, when the observer asked for poses.
  virtual void on_step(const Stage& stage) { (void)stage; }
};

class Stage final : public mind::Environment {
 public:
  // The stage of `scene`, which must outlive it.
  Stage(const lang::Scene& scene, StageOptions options);
  ~Stage() override;

  void observe(Observer* observer) { observers_.push_back(observer); }
  // Directives apply in time order; adding one in the past applies it at the next step.
  void direct(Directive directive);
  // Whether a directive given to direct() has yet to apply.
  bool directing() const { return !directives_.empty(); }

  // Time 0: the minds start (first scripts, `starts with`); then steps.
  void start();
  // Instead of start(): starts at step `step` (time step / rate), for a node that joins a stage
  // running elsewhere; its bodies start at rest, its minds start then.
  void start_at(std::uint64_t step);
  void step();
  // Instead of start(), between `old`'s steps: this stage, of a scene reloaded while `old` ran
  // (docs/ARCHITECTURE.md, "Live reload"), goes on from `old`'s state by name (`names`, from
  // old's scene to this one's): its time, the blackboard's committed state, what is done and
  // finished, where the actors stand, the bodies (easing from old's poses) and the minds
  // (Mind::carry_over); actors new to the scene start as at time 0. `old`'s observers and
  // arbiter move here and are told the scene.reload event first; `old` must not step again.
  // Directives still to apply were compiled for old's scene, so they are dropped (a warning
  // says how many).
  void take_over(Stage& old, const lang::Renaming& names);
  bool runs_mind(Id actor) const { return mind_here_[actor] != 0; }
  // Between steps (the stage's thread), once started: the actor's mind runs here from now on —
  // from the blackboard's state when `resume` (its mind ran on another node until now:
  // Mind::resume), else from its beginning (its first scripts, `starts with`). No-op if it runs
  // here already.
  void take_mind(Id actor, bool resume);
  // Between steps: the actor's mind stops running here (another node runs it now); its state
  // here is dropped, and from now on it changes only by apply_remote().
  void give_up_mind(Id actor);

  // A change another node's mind made (docs/NETWORK.md): applied, in the order given, at the
  // start of the next step — to the blackboard's committed state, and to the bodies, as if a
  // mind here had made it — and told to observers as its event (action.select, action.release,
  // steer). A property change's `by` is taken as kNoId. A change keeps its own stage times (a
  // selection's, a steering's), usually a step or two before the step that applies it: the
  // bodies ease from then, so they show what the other node's show once the ease is over. The
  // stage's thread only. A change about an actor whose mind runs here — its selection, script,
  // steering or finished script — is not taken: this stage is where those are made.
  void apply_remote(const Change& change);
  // The cues the last step gave to actors whose minds run elsewhere (valid until the next step),
  // for an adapter to send to the node that runs them.
  const std::vector<RemoteCue>& remote_cues() const { return cues_out_; }
  // A cue another node's mind gave an actor whose mind runs here: it runs at the start of the
  // next step, after its remote changes (dropped if the mind does not run here by then). The
  // stage's thread only.
  void cue_from_remote(const RemoteCue& cue) { cues_in_.push_back(cue); }
  // What the last step committed, in the order made (valid until the next step): for an
  // observer's on_step, such as a replicator.
  const std::vector<Change>& committed() const { return blackboard_.committed(); }
  // The instance of the action of the actor's latest selection in `group`, as its body began
  // it (nothing without a body): what a body elsewhere takes on to show the same.
  std::optional<anim::InstanceRecord> instance_of(Id actor, Id group) const;
  // Takes are answered by `arbiter` (not owned; nullptr: by the stage itself, the default), given
  // each step's takes after its commit (world/arbiter.h).
  void arbitrate_with(Arbiter* arbiter) { arbiter_ = arbiter; }
  // The arbiter's answer to `actor`'s take of `prop`: applied at the next step's commit — the
  // holder change (a remote one: HolderChange::by is kNoId), the trace's `take` event, and the
  // answer to the actor's mind. The stage's thread only.
  void answer_take(Id prop, Id actor, bool granted) { answers_.push_back({actor, prop, granted}); }
  // `say`s are said by `speaker` (not owned; nullptr: none, the default, and each say waits an
  // estimate of its words' length): asked when said, collected at the next step's start
  // (world/speaker.h, docs/ARCHITECTURE.md "Speech"). Set it before start().
  void speak_with(Speaker* speaker) { speaker_ = speaker; }
  std::uint64_t steps() const { return steps_; }
  double rate() const { return rate_; }
  // The threads that step this stage's minds and bodies (StageOptions::threads), at least 1.
  int threads() const { return pool_ ? pool_->threads() : 1; }

  // The body of an actor, or nullptr (a prop without a model, or bodies off).
  const anim::Body* body(Id actor) const { return bodies_[actor].get(); }
  const Blackboard& blackboard() const { return blackboard_; }
  const mind::Mind& mind(Id actor) const { return minds_[actor]; }

  // --- mind::Environment -------------------------------------------------------------------------
  double time() const override { return time_; }
  Id player() const override { return scene_.player; }
  std::span<const Id> cast() const override { return cast_; }
  Value property(const PropertyKey& key, Id reader) const override;
  std::optional<lang::Vec3> location(lang::ObjectRef object) const override;
  bool done(Id actor, lang::ObjectRef what) const override;
  Id running_script(Id actor, Id group) const override {
    return blackboard_.running_script(actor, group);
  }
  void set_property(const PropertyKey& key, const Value& value, Id by) override;
  void select_action(Id actor, Id action, std::optional<lang::ObjectRef> target) override;
  void release_action(Id actor, Id action) override;
  void publish_script(Id actor, Id group, Id script) override;
  void finish_script(Id actor, Id script) override;
  void cue(Id actor, lang::ObjectRef what, lang::ObjectRef it, Id by) override;
  void steer(Id actor, lang::Steer how) override;
  Id holder(Id prop) const override;
  void take(Id actor, Id prop) override;
  void drop(Id actor, Id prop) override;
  bool speak(Id actor, Symbol text, SourcePos where) override;
  void emit(const mind::Event& event) override;
  void divided_by_zero(Id actor, SourcePos where) override;
  void native_command(Id index, Id actor, lang::ObjectRef it) override;
  double native_condition(Id index, Id actor, lang::ObjectRef it) override;

 private:
  // The mind::Environment of the minds that a thread steps: it reads what the stage reads and
  // puts every effect in the thread's StepLog, which the stage replays in actor order.
  class Lane;

  // The effects a mind has, wherever it steps: into `log` (on one of the pool's threads), or
  // straight to the blackboard and the observers (nullptr: on the stage's thread). The
  // mind::Environment overrides above are these with nullptr.
  Value property(const StepLog* log, const PropertyKey& key, Id reader) const;
  void write(StepLog* log, const Change& change);
  void emit(StepLog* log, const mind::Event& event);
  void select_action(StepLog* log, Id actor, Id action, std::optional<lang::ObjectRef> target);
  void release_action(StepLog* log, Id actor, Id action);
  void publish_script(StepLog* log, Id actor, Id group, Id script);
  void finish_script(StepLog* log, Id actor, Id script);
  void steer(StepLog* log, Id actor, lang::Steer how);
  void take(StepLog* log, Id actor, Id prop);
  void drop(StepLog* log, Id actor, Id prop);
  bool speak(StepLog* log, Id actor, Symbol text, SourcePos where);
  void divided_by_zero(StepLog* log, Id actor, SourcePos where);

  // Step 2 of the cycle: every mind here, in cast order; on the pool, each run of actors that
  // cannot cue on the threads, each that can on this one, in its place (docs/ARCHITECTURE.md,
  // "Threads").
  void step_minds();
  void step_minds_together(Id from, Id to);
  void step_bodies_in(StepLog* log, Id from, Id to);
  // How to cut [from, to) into pieces for the pool: their count (0: step it on this thread)
  // and size.
  std::pair<std::size_t, Id> pieces(Id from, Id to);
  // Piece `piece` of a phase begins on thread `thread`: where its entries begin in the
  // thread's log.
  StepLog& begin_piece(std::size_t piece, int thread);
  // What the threads did in the `count` pieces of a phase, here, in piece order, as though done
  // here; then the logs are cleared.
  void replay(std::size_t count);
  void apply_directives();
  void apply_remote_changes();
  // The actor's steering as it now is: its properties for scripts, and the trace's event.
  void report_steering(StepLog* log, Id actor);
  void step_bodies();
  // At a step's start: the utterances asked in the step before, in the order asked.
  void hear_speech();
  // At the commit: the arbiter's answers, then this step's takes, answered or handed on.
  void settle_takes();
  void answer(Id actor, Id prop, bool granted, Id by);

  const lang::Scene& scene_;
  double rate_;
  const Extensions* extensions_;
  Blackboard blackboard_;
  std::vector<Id> cast_;
  std::vector<mind::Mind> minds_;                    // [actor]
  std::vector<std::unique_ptr<anim::Body>> bodies_;  // [actor]
  std::vector<lang::Vec3> locations_;                // [actor], published by the bodies
  // Bytes, not bits: the threads write the entries of different actors at once.
  std::vector<std::uint8_t> done_;  // [actor][action]: its latest instance ended (by its body)
  std::vector<std::uint8_t> script_done_;      // [actor][script]: its latest run finished
  std::vector<bool> can_end_;                  // [action]: it lasts, walks or turns
  std::vector<anim::SteeringEvent> steering_;  // [actor], as written this step
  std::vector<std::uint32_t> done_seen_;       // [actor]: its body's done_count, as seen
  Symbol steering_speed_, steering_turn_;      // the properties steer sets, if the scene names them
  std::vector<Directive> directives_;          // still to apply, sorted by time
  std::vector<std::uint8_t> mind_here_;        // [actor]
  std::vector<Change> remote_;                 // from apply_remote(), for the next step
  std::vector<RemoteCue> cues_out_, cues_in_;  // to minds elsewhere; from them
  std::vector<std::uint64_t> begun_;           // [actor][group]: instances() after its selection
  std::vector<Observer*> observers_;
  struct TakeAnswer {
    Id actor = kNoId, prop = kNoId;
    bool granted = false;
  };
  Speaker* speaker_ = nullptr;
  struct Asked {
    Id actor = kNoId;
    SourcePos where;  // the say's
  };
  std::vector<Asked> speaking_;              // who asked the speaker, in order, this step
  Symbol voice_, voice_pitch_, voice_rate_;  // "voice", "pitch", "rate", if the scene names them
  Arbiter* arbiter_ = nullptr;
  std::vector<TakeRequest> requests_;  // this step's takes, in the order asked
  std::vector<TakeAnswer> answers_;    // from answer_take(), for the next commit
  std::vector<Id> drops_;              // what this step dropped
  std::vector<std::uint8_t> dropped_;  // [actor]: dropped this step (its holder reads as nobody)
  std::uint64_t steps_ = 0;
  double time_ = 0;
  bool started_ = false;
  int cue_depth_ = 0;
  std::uint64_t cue_warned_step_ = ~std::uint64_t{0} - 1;  // the last step that dropped a cue
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> divided_by_zero_;  // warned
  std::unique_ptr<ThreadPool> pool_;  // nullptr: one thread
  Id grain_ = 64;
  // The actors whose minds step on the stage's thread, in their place, whatever the pool: those
  // whose scripts cue (a cue runs another mind at once). Sorted.
  std::vector<Id> alone_;
  std::vector<StepLog> logs_;  // [thread of the pool]
  struct Piece {
    int thread = 0;        // the thread that stepped it
    StepLog::Mark from;    // where its entries begin in the thread's log
    std::uint32_t to = 0;  // and end (entries)
  };
  std::vector<Piece> pieces_;  // of the phase on the pool
};

// The seed of an actor's generator and noise: the stage seed and the actor's name, mixed.
std::uint64_t actor_seed(std::uint64_t stage_seed, std::string_view actor_name);

}  // namespace improv::world
