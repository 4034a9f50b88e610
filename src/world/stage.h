#pragma once
// The stage: a cast of actors stepped together at a fixed rate, each step the update cycle of
// DESIGN.md — directives in, minds, blackboard commit, bodies, out.

#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <vector>

#include "anim/body.h"
#include "mind/mind.h"
#include "world/blackboard.h"

namespace improv {
class Extensions;
}
namespace improv::world {

struct StageOptions {
  double rate = 60;        // steps per second (Hz); values <= 0 are taken as 60
  std::uint64_t seed = 0;  // with the actor's name, seeds each actor's random generator and noise
  bool bodies = true;      // step the bodies (the animation engine)
  const Extensions* extensions = nullptr;  // the natives the scene was loaded with (not owned)
};

// A command a user (or an outside program) gives an actor: `2.5 Otto "Wave_left"`.
struct Directive {
  double time = 0;  // stage seconds at which it applies (at the start of the first step >= time)
  Id actor = kNoId;
  lang::Clause clause;  // its commands, in the scene's command list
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
  void step();
  std::uint64_t steps() const { return steps_; }
  double rate() const { return rate_; }

  // The body of an actor, or nullptr (a prop without a model, or bodies off).
  const anim::Body* body(Id actor) const { return bodies_[actor].get(); }
  const Blackboard& blackboard() const { return blackboard_; }
  const mind::Mind& mind(Id actor) const { return minds_[actor]; }

  // --- mind::Environment
  // ---------------------------------------------------------------------------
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
  void emit(const mind::Event& event) override;
  void divided_by_zero(Id actor, SourcePos where) override;
  void native_command(Id index, Id actor, lang::ObjectRef it) override;
  double native_condition(Id index, Id actor, lang::ObjectRef it) override;

 private:
  void apply_directives();
  // The actor's steering as it now is: its properties for scripts, and the trace's event.
  void report_steering(Id actor);
  void step_bodies();

  const lang::Scene& scene_;
  double rate_;
  const Extensions* extensions_;
  Blackboard blackboard_;
  std::vector<Id> cast_;
  std::vector<mind::Mind> minds_;                    // [actor]
  std::vector<std::unique_ptr<anim::Body>> bodies_;  // [actor]
  std::vector<lang::Vec3> locations_;                // [actor], published by the bodies
  std::vector<bool> done_;         // [actor][action]: its latest instance ended (by its body)
  std::vector<bool> script_done_;  // [actor][script]: its latest run finished
  std::vector<bool> can_end_;      // [action]: it lasts, walks or turns
  std::vector<anim::SteeringEvent> steering_;  // [actor], as written this step
  std::vector<std::uint32_t> done_seen_;       // [actor]: its body's done_count, as seen
  Symbol steering_speed_, steering_turn_;      // the properties steer sets, if the scene names them
  std::vector<Directive> directives_;          // still to apply, sorted by time
  std::vector<Observer*> observers_;
  std::uint64_t steps_ = 0;
  double time_ = 0;
  bool started_ = false;
  int cue_depth_ = 0;
  std::uint64_t cue_warned_step_ = ~std::uint64_t{0} - 1;  // the last step that dropped a cue
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> divided_by_zero_;  // warned
};

// The seed of an actor's generator and noise: the stage seed and the actor's name, mixed.
std::uint64_t actor_seed(std::uint64_t stage_seed, std::string_view actor_name);

}  // namespace improv::world
