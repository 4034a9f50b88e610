#pragma once
// The stage's real-time clock (DESIGN.md, base): stage time is wall time since the stage's epoch,
// and step n (n = 1, 2, …) is due at epoch + n / rate. Every node that shares the epoch shares
// the meaning of a stage time, and its steps line up with every other node's.
//
// The epoch is a wall-clock (system_clock) time, the one thing nodes can share; it is read
// against the wall clock once, at construction, and from then on the clock runs on the monotonic
// clock, so a wall clock set back or forward later neither freezes a stage nor rushes it.
//
// A node that falls far behind (a debugger, a stalled machine) catches up by at most
// kMaxCatchUp steps at once and lets the rest slip: its stage time then runs behind the wall
// clock by the steps it skipped, instead of stepping flat out to catch up.

#include <chrono>
#include <cstdint>

namespace improv {

class StageClock {
 public:
  using WallClock = std::chrono::system_clock;
  using Monotonic = std::chrono::steady_clock;
  static constexpr std::uint64_t kMaxCatchUp = 10;

  // `rate`: steps per second, > 0. The epoch may be in the past (a stage that began before this
  // node joined) or now.
  StageClock(WallClock::time_point epoch, double rate);

  double rate() const { return rate_; }

  // How many steps to take at `now`, having taken `taken` so far: the steps due by then, at most
  // kMaxCatchUp; past that, the rest slip (are never taken).
  std::uint64_t steps_to_take(Monotonic::time_point now, std::uint64_t taken);
  // When the step after `taken` is due.
  Monotonic::time_point next_due(std::uint64_t taken) const;
  // The number of the step that is due at `now` (0 before the first): where a node that joins a
  // running stage starts counting.
  std::uint64_t step_at(Monotonic::time_point now) const;
  // Steps let slip so far.
  std::uint64_t slipped() const { return slipped_; }

 private:
  Monotonic::time_point epoch_;
  double rate_;
  std::uint64_t slipped_ = 0;
};

}  // namespace improv
