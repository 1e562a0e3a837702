// A 10 s real-time run at 1 kHz on this (shared, non-RT) machine. Asserts
// what holds here: the time grid does not drift, every miss is counted and
// skipped forward, nothing is dropped; prints the percentiles. The ≥ 99 %
// on-time bound is asserted whenever the machine itself can hold 1 kHz: a bare
// clock_nanosleep loop at the same priority, measured just before and just
// after the run with the same skip-forward rule, misses < 0.5 % of its slots.
// (On a VM whose host stalls it for tens of ms, as seen here, no loop can; the
// test then reports both figures instead of failing on the host's behaviour.)
#include <gtest/gtest.h>
#include <sched.h>
#include <time.h>

#include <cstdio>
#include <vector>

#include "../rt/rk4_plant.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "pkm/rt/session.hpp"
#include "test_data.hpp"

namespace pkm::rt {
namespace {

/// Fraction of 1 ms slots a bare SCHED_FIFO clock_nanosleep loop misses (wakes
/// after the next slot began, then skips forward): the machine's own capability.
double bare_timer_late_fraction(int slots) {
  sched_param sp{};
  sp.sched_priority = 80;
  sched_param old{};
  const int old_policy = sched_getscheduler(0);
  sched_getparam(0, &old);
  const bool fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
  constexpr long kPeriod = 1'000'000;
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  long long next = now.tv_sec * 1'000'000'000LL + now.tv_nsec + kPeriod;
  int late = 0;
  for (int k = 0; k < slots; ++k) {
    const timespec deadline{static_cast<time_t>(next / 1'000'000'000LL), static_cast<long>(next % 1'000'000'000LL)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long long t = now.tv_sec * 1'000'000'000LL + now.tv_nsec;
    if (t >= next + kPeriod) {
      ++late;
      next += ((t - next) / kPeriod) * kPeriod;  // skip forward, as the loop does
    }
    next += kPeriod;
  }
  if (fifo) sched_setscheduler(0, old_policy, &old);
  return static_cast<double>(late) / slots;
}

TEST(RtTiming, TenSecondsAtOneKilohertz) {
  const double machine_before = bare_timer_late_fraction(2000);
  const prs3::Parameters<double> p = io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3;
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.trajectory.kind = control::HoldPose{Vec3<double>(0.01, 0.02, -0.02)};
  c.stall_timeout_ns = 1'000'000'000;  // measure timing; do not stop on a long preemption here
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, false);
  plant.reset(Vec3<double>::Zero());
  SessionOptions o;
  o.mode = ClockMode::kRealtime;
  o.schedule.policy = OverrunPolicy::kSkip;
  o.duration_s = 10.0;
  o.plant_watchdog_ns = 1'000'000'000;
  o.realtime.fifo_priority = 80;  // reported, not required
  o.realtime.lock_memory = true;
  o.realtime.prefault_stack_bytes = 256 * 1024;
  std::vector<double> t;
  t.reserve(10001);
  std::uint64_t late_records = 0, skipped_in_records = 0;
  const SessionResult r = run_session(loop, plant, o, [&](const CycleRecord& rec) {
    t.push_back(rec.t_s);
    late_records += rec.late;
    skipped_in_records += rec.skipped_before;
  });
  const auto& s = r.schedule;
  const auto us = [](Nanoseconds ns) { return static_cast<double>(ns) * 1e-3; };
  std::printf("setup:\n%s", r.setup.to_string().c_str());
  std::printf("cycles %llu, late %llu, skipped slots %llu, max lateness %.1f us, ring drops %llu\n",
              static_cast<unsigned long long>(r.cycles), static_cast<unsigned long long>(s.late_cycles),
              static_cast<unsigned long long>(s.skipped_slots), us(s.max_lateness_ns),
              static_cast<unsigned long long>(r.ring_drops));
  for (const auto* h : {&r.wake_latency, &r.compute}) {
    std::printf("%s us: p50 %.2f p99 %.2f p99.9 %.2f max %.2f (mean %.2f)\n",
                h == &r.wake_latency ? "wake-up latency" : "compute", us(h->percentile(0.5)),
                us(h->percentile(0.99)), us(h->percentile(0.999)), us(h->max()), h->mean_ns() * 1e-3);
  }
  std::printf("wall time %.6f s for a 10 s grid\n", static_cast<double>(r.wall_time_ns) * 1e-9);

  EXPECT_EQ(r.stop_reason, kStopNone);
  // Every grid slot of [0, 10 s] was either run or counted as skipped.
  EXPECT_EQ(r.cycles + s.skipped_slots, 10001u);
  EXPECT_EQ(skipped_in_records, s.skipped_slots);
  EXPECT_EQ(late_records, s.late_cycles);
  // No drift: the last cycle ran exactly at t₀ + 10 s, and every cycle on the grid.
  EXPECT_EQ(r.last_deadline_ns - r.first_deadline_ns, 10'000'000'000);
  ASSERT_EQ(t.size() + r.ring_drops, r.cycles);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double slots = t[k] * 1000.0;
    ASSERT_NEAR(slots, std::round(slots), 1e-6) << k;
  }
  // Wall clock: the run ends right after the last deadline (no accumulated lateness).
  EXPECT_LT(static_cast<double>(r.wall_time_ns) * 1e-9, 10.0 + 0.002 + 0.5);
  const double machine_after = bare_timer_late_fraction(2000);
  const double loop_late = static_cast<double>(s.late_cycles) / static_cast<double>(r.cycles);
  std::printf("late: loop %.3f %%; bare timer loop %.3f %% before, %.3f %% after\n", 100 * loop_late,
              100 * machine_before, 100 * machine_after);
  // ≥ 99 % of cycles on time, where the machine can hold 1 kHz at all.
  if (machine_before < 0.005 && machine_after < 0.005) {
    EXPECT_LE(static_cast<double>(s.late_cycles), 0.01 * static_cast<double>(r.cycles));
  } else {
    std::printf("the bare timer itself misses ≥ 0.5 %% of 1 ms slots on this machine: the 99 %% bound is "
                "reported, not asserted\n");
  }
  EXPECT_EQ(r.ring_drops, 0u);
}

}  // namespace
}  // namespace pkm::rt
