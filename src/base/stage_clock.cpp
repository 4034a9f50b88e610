#include "base/stage_clock.h"

namespace improv {

StageClock::StageClock(WallClock::time_point epoch, double rate)
    : epoch_(Monotonic::now() -
             std::chrono::duration_cast<Monotonic::duration>(WallClock::now() - epoch)),
      rate_(rate) {}

std::uint64_t StageClock::step_at(Monotonic::time_point now) const {
  const double seconds = std::chrono::duration<double>(now - epoch_).count();
  return seconds <= 0 ? 0 : static_cast<std::uint64_t>(seconds * rate_);
}

std::uint64_t StageClock::steps_to_take(Monotonic::time_point now, std::uint64_t taken) {
  const std::uint64_t due = step_at(now), done = taken + slipped_;
  if (due <= done) return 0;
  if (due - done <= kMaxCatchUp) return due - done;
  slipped_ += due - done - kMaxCatchUp;
  return kMaxCatchUp;
}

StageClock::Monotonic::time_point StageClock::next_due(std::uint64_t taken) const {
  const double at = static_cast<double>(taken + slipped_ + 1) / rate_;
  return epoch_ +
         std::chrono::duration_cast<Monotonic::duration>(std::chrono::duration<double>(at));
}

}  // namespace improv
