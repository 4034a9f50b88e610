#include "world/live_stage.h"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cmath>

namespace improv::world {

struct LiveStage::Timer {
  explicit Timer(boost::asio::io_context& io) : timer(io) {}
  boost::asio::steady_timer timer;
};

LiveStage::LiveStage(Stage& stage, lang::Scene& scene)
    : stage_(&stage),
      scene_(&scene),
      compiler_(std::make_unique<DirectiveCompiler>(scene)),
      io_(std::make_unique<boost::asio::io_context>()),
      timer_(std::make_unique<Timer>(*io_)) {}

LiveStage::~LiveStage() = default;

void LiveStage::replace(Stage& stage, lang::Scene& scene, const lang::Renaming& names) {
  DirectiveForwarder* forwarder = compiler_->forwarder();
  stage_ = &stage;
  scene_ = &scene;
  compiler_ = std::make_unique<DirectiveCompiler>(scene);
  compiler_->forward_with(forwarder);
  for (Adapter* adapter : adapters_) adapter->reloaded(names);
}

void LiveStage::replace_before(std::uint64_t step, std::function<void()> work) {
  due_ = std::move(work);
  due_step_ = step;
}

void LiveStage::set_epoch(StageClock::WallClock::time_point epoch, bool join) {
  epoch_ = epoch;
  join_ = join;
}

void LiveStage::run(double seconds) {
  clock_ =
      std::make_unique<StageClock>(epoch_.value_or(StageClock::WallClock::now()), stage_->rate());
  if (std::isfinite(seconds)) {
    last_step_ = static_cast<std::uint64_t>(std::llround(std::max(0.0, seconds) * stage_->rate()));
  }
  if (join_) {
    stage_->start_at(clock_->step_at(StageClock::Monotonic::now()));
  } else {
    stage_->start();
  }
  if (!stage_->directing()) compiler_->forget();
  for (Adapter* adapter : adapters_) adapter->stepped();
  if (std::isfinite(seconds) && stage_->steps() >= last_step_) {
    finish();
  } else {
    tick();
  }
  io_->run();
}

void LiveStage::tick() {
  std::uint64_t steps = clock_->steps_to_take(StageClock::Monotonic::now(), stage_->steps());
  if (last_step_ > 0) steps = std::min(steps, last_step_ - stage_->steps());
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (due_ && stage_->steps() + 1 >= due_step_) {
      if (i > 0) {
        for (Adapter* adapter : adapters_) adapter->stepped();  // the old stage's steps
      }
      std::exchange(due_, nullptr)();
    }
    stage_->step();
    if (!stage_->directing()) compiler_->forget();
  }
  if (steps > 0) {
    for (Adapter* adapter : adapters_) adapter->stepped();
  }
  if (last_step_ > 0 && stage_->steps() >= last_step_) return finish();
  timer_->timer.expires_at(clock_->next_due(stage_->steps()));
  timer_->timer.async_wait([this](const boost::system::error_code& error) {
    if (!error && !stopped_) tick();
  });
}

void LiveStage::finish() {
  if (stopped_) return;
  stopped_ = true;
  timer_->timer.cancel();
  for (Adapter* adapter : adapters_) adapter->stopping();
  io_->stop();
}

void LiveStage::stop() {
  boost::asio::post(*io_, [this] { finish(); });
}

void LiveStage::post(std::function<void()> work) { boost::asio::post(*io_, std::move(work)); }

}  // namespace improv::world
