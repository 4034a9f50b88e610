#pragma once
// A stage run in real time, which the program owns and adapters plug into (DESIGN.md, "Adapters
// plug into a stage the program owns"): the viewer server, replication, any later one. One
// thread — the one that calls run() — steps the stage when its clock says and runs every
// adapter's work on one Asio io_context, so the stage needs no lock; other threads (a signal's,
// a network library's) hand work in with post().
//
// Every adapter's directives go through the one DirectiveCompiler here, which forgets them once
// the stage has applied them: a stage directed for months keeps none of them.

// Boost 1.74's asio uses std::exchange without including <utility> under C++20.
#include <utility>
// clang-format off
#include <boost/asio/io_context.hpp>
// clang-format on
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "base/stage_clock.h"
#include "world/directives.h"
#include "world/stage.h"

namespace improv::world {

class LiveStage {
 public:
  static constexpr double kForever = std::numeric_limits<double>::infinity();

  // Something plugged into the live stage. Both calls come on the stage's thread.
  class Adapter {
   public:
    virtual ~Adapter() = default;
    // After the steps of one tick of the clock (one, or a few when the stage was late).
    virtual void stepped() = 0;
    // The stage stops: close everything that would keep the io_context busy.
    virtual void stopping() {}
    // The live stage runs another stage now, of a reloaded scene (LiveStage::replace); `names`
    // finds the old scene's names in the new one (the old scene lives until this returns).
    virtual void reloaded(const lang::Renaming& names) { (void)names; }
  };

  // `stage` (not started yet) of `scene`; both must outlive this.
  LiveStage(Stage& stage, lang::Scene& scene);
  ~LiveStage();
  LiveStage(const LiveStage&) = delete;
  LiveStage& operator=(const LiveStage&) = delete;

  Stage& stage() { return *stage_; }
  lang::Scene& scene() { return *scene_; }
  DirectiveCompiler& directives() { return *compiler_; }

  // On the stage's thread, between ticks: from now on the live stage runs `stage` of `scene`
  // (both must outlive it, or the next replace()), which has taken over the old stage by
  // `names` (Stage::take_over); the old one's directives compiled and not yet given are
  // forgotten, and every adapter is told (Adapter::reloaded). docs/ARCHITECTURE.md, "Live reload".
  void replace(Stage& stage, lang::Scene& scene, const lang::Renaming& names);
  // On the stage's thread: `work` runs on it just before the stage takes step `step` — after
  // the adapters were told of the steps before it in the same tick — or at the next tick when
  // that step has been taken. How every node of a stage on NATS replaces its stage at the same
  // step. One at a time: a later call replaces work still to run.
  void replace_before(std::uint64_t step, std::function<void()> work);
  boost::asio::io_context& io() { return *io_; }

  // Before run(): stage time 0 is `epoch` (the stage's, shared by every node of a stage on the
  // network) instead of the moment run() starts. With `join`, the stage starts at the step due
  // when run() starts (a node joining a stage that runs elsewhere); without, at step 0, catching
  // up from there.
  void set_epoch(StageClock::WallClock::time_point epoch, bool join);

  // Adapters are told in the order they were plugged in. Plug in before run().
  void plug(Adapter* adapter) { adapters_.push_back(adapter); }

  // Starts the stage (time 0 now) and steps it in real time, running every adapter, until stop()
  // — or, when `seconds` is finite, until the stage has taken the steps of `seconds` stage
  // seconds (as many as `improv run --seconds` takes), then stops by itself.
  void run(double seconds = kForever);
  // From any thread: every adapter stops, then run() returns.
  void stop();
  // From any thread: `work` runs on the stage's thread soon.
  void post(std::function<void()> work);

 private:
  void tick();
  void finish();

  Stage* stage_;
  lang::Scene* scene_;
  std::unique_ptr<DirectiveCompiler> compiler_;
  std::unique_ptr<boost::asio::io_context> io_;
  struct Timer;
  std::unique_ptr<Timer> timer_;
  std::vector<Adapter*> adapters_;
  std::unique_ptr<StageClock> clock_;
  std::optional<StageClock::WallClock::time_point> epoch_;
  bool join_ = false;
  std::uint64_t last_step_ = 0;  // the step at which to stop; 0: none
  std::function<void()> due_;    // replace_before's, before step due_step_
  std::uint64_t due_step_ = 0;
  bool stopped_ = false;
};

}  // namespace improv::world
