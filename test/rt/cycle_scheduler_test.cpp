// Deadline and overrun logic on a virtual clock (no sleeping, deterministic).
#include "pkm/rt/cycle_scheduler.hpp"

#include <gtest/gtest.h>

#include <random>

namespace pkm::rt {
namespace {

constexpr Nanoseconds kT = 1'000'000;

TEST(CycleScheduler, OnTimeCyclesFollowTheGridWithoutDrift) {
  CycleScheduler s({kT, OverrunPolicy::kSkip, 10});
  const Nanoseconds t0 = 123'456'789;
  s.start(t0);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<Nanoseconds> work(0, kT - 1);
  for (int k = 0; k < 100000; ++k) {
    ASSERT_EQ(s.deadline(), t0 + k * kT);
    // Wake-up late by up to T−1 and finish within the slot: never a miss.
    const CycleDecision d = s.finish_cycle(s.deadline() + work(rng));
    ASSERT_FALSE(d.late);
    ASSERT_EQ(d.skipped, 0u);
  }
  EXPECT_EQ(s.counters().cycles, 100000u);
  EXPECT_EQ(s.counters().late_cycles, 0u);
  EXPECT_EQ(s.deadline(), t0 + 100000 * kT);  // exactly on the grid after 100 000 cycles
}

TEST(CycleScheduler, SkipPolicyCountsEveryMissedSlotAndStaysOnTheGrid) {
  CycleScheduler s({kT, OverrunPolicy::kSkip, 10});
  s.start(0);
  s.finish_cycle(kT / 2);                        // cycle 0 on time
  const CycleDecision d = s.finish_cycle(4 * kT + 10);  // cycle 1 (due at T) ends at 4T + 10 ns
  EXPECT_TRUE(d.late);
  // Slots 2, 3, 4 began before the end: skipped; the next is slot 5 at 5T.
  EXPECT_EQ(d.skipped, 3u);
  EXPECT_EQ(d.next_deadline_ns, 5 * kT);
  EXPECT_EQ(s.slot(), 5u);
  EXPECT_EQ(s.counters().skipped_slots, 3u);
  EXPECT_EQ(s.counters().late_cycles, 1u);
  EXPECT_EQ(s.counters().max_lateness_ns, 2 * kT + 10);
  // Ending exactly at the next slot is not late.
  const CycleDecision on_edge = s.finish_cycle(6 * kT);
  EXPECT_FALSE(on_edge.late);
  EXPECT_EQ(on_edge.next_deadline_ns, 6 * kT);
}

TEST(CycleScheduler, CatchUpRunsLateCyclesUpToItsBoundThenSkips) {
  CycleScheduler s({kT, OverrunPolicy::kCatchUp, 2});
  s.start(0);
  // Every cycle takes 1.5 T: late each time.
  Nanoseconds now = 0;
  CycleDecision d = s.finish_cycle(now += 3 * kT / 2);  // due 0, ends 1.5T > T
  EXPECT_TRUE(d.late);
  EXPECT_EQ(d.skipped, 0u);
  EXPECT_EQ(d.next_deadline_ns, kT);  // run slot 1 at once, late
  d = s.finish_cycle(now += 3 * kT / 2);  // ends 3T > 2T
  EXPECT_EQ(d.next_deadline_ns, 2 * kT);
  d = s.finish_cycle(now += 3 * kT / 2);  // third late cycle: bound 2 reached → skip
  EXPECT_GT(d.skipped, 0u);
  EXPECT_GT(d.next_deadline_ns, now);
  EXPECT_EQ(s.counters().caught_up, 2u);
  EXPECT_EQ((d.next_deadline_ns) % kT, 0);
}

TEST(CycleScheduler, StopPolicyAsksToStopOnTheFirstOverrun) {
  CycleScheduler s({kT, OverrunPolicy::kStop, 0});
  s.start(0);
  EXPECT_FALSE(s.finish_cycle(kT - 1).stop);
  EXPECT_TRUE(s.finish_cycle(3 * kT).stop);
}

}  // namespace
}  // namespace pkm::rt
