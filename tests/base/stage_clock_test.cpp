// The stage's real-time clock: steps come due at epoch + n / rate, a node that joins late starts
// at the step now due, and a node far behind catches up a few steps at a time and lets the rest
// slip.

#include "base/stage_clock.h"

#include <gtest/gtest.h>

namespace improv {
namespace {

using namespace std::chrono_literals;

TEST(StageClock, StepNIsDueNOverTheRateAfterTheEpoch) {
  StageClock clock(StageClock::WallClock::now(), 60);
  const auto start =
      clock.next_due(0) - std::chrono::duration_cast<StageClock::Monotonic::duration>(
                              std::chrono::duration<double>(1.0 / 60));
  EXPECT_EQ(clock.step_at(start - 1ms), 0u);
  EXPECT_EQ(clock.step_at(start + 1ms), 0u);
  EXPECT_EQ(clock.step_at(start + 1s + 1ms), 60u);
  const auto gap = clock.next_due(60) - clock.next_due(59);
  EXPECT_NEAR(std::chrono::duration<double>(gap).count(), 1.0 / 60, 1e-6);
  EXPECT_EQ(clock.steps_to_take(start + 50ms + 1ms, 0), 3u);
  EXPECT_EQ(clock.steps_to_take(start + 50ms + 1ms, 3), 0u);
}

TEST(StageClock, ANodeThatJoinsLateCountsFromTheSharedEpoch) {
  const auto epoch = StageClock::WallClock::now() - 10s;
  StageClock clock(epoch, 30);
  const std::uint64_t now = clock.step_at(StageClock::Monotonic::now());
  EXPECT_GE(now, 300u);
  EXPECT_LT(now, 330u);
}

TEST(StageClock, FarBehindItCatchesUpTenStepsAndTheRestSlip) {
  StageClock clock(StageClock::WallClock::now(), 100);
  const auto later = StageClock::Monotonic::now() + 2s;  // 200 steps due, none taken
  EXPECT_EQ(clock.steps_to_take(later, 0), StageClock::kMaxCatchUp);
  EXPECT_GE(clock.slipped(), 185u);
  // Nothing more is due until the next step's time; then one step, not a burst.
  EXPECT_EQ(clock.steps_to_take(later, 10), 0u);
  EXPECT_EQ(clock.steps_to_take(clock.next_due(10) + 1us, 10), 1u);
}

}  // namespace
}  // namespace improv
