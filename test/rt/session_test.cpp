// Lock-step and real-time sessions give the same trajectory; skipped slots.
#include "pkm/rt/session.hpp"

#include <gtest/gtest.h>

#include <atomic>

#include <chrono>
#include <thread>
#include <vector>

#include "pkm/io/robot_file.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "rk4_plant.hpp"
#include "test_data.hpp"

namespace pkm::rt {
namespace {

struct SessionRun {
  std::vector<CycleRecord> records;
  SessionResult result;
};

SessionRun run(ClockMode mode, OverrunPolicy policy, double duration, std::uint32_t overrun_every = 0) {
  const prs3::Parameters<double> p = io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3;
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.trajectory.kind = control::Huang2025SlidingMode{};
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, false);
  plant.reset(Vec3<double>(0.001, 0, 0));
  SessionOptions o;
  o.mode = mode;
  o.schedule.policy = policy;
  o.schedule.max_catch_up = 1 << 30;  // catch up however late: every slot runs
  o.duration_s = duration;
  o.lockstep_overrun_every = overrun_every;
  SessionRun out;
  out.result = run_session(loop, plant, o, [&](const CycleRecord& r) { out.records.push_back(r); });
  return out;
}

TEST(Session, RealtimeAndLockstepGiveTheSameTrajectory) {
  // Catch-up runs every grid slot even when late, so the two must agree exactly.
  const SessionRun a = run(ClockMode::kLockstep, OverrunPolicy::kCatchUp, 0.5);
  const SessionRun b = run(ClockMode::kRealtime, OverrunPolicy::kCatchUp, 0.5);
  ASSERT_EQ(a.records.size(), 501u);
  ASSERT_EQ(b.records.size() + b.result.ring_drops, 501u);
  ASSERT_EQ(b.result.ring_drops, 0u);
  ASSERT_EQ(b.result.schedule.skipped_slots, 0u);
  for (std::size_t k = 0; k < a.records.size(); ++k) {
    ASSERT_EQ(a.records[k].t_s, b.records[k].t_s) << k;
    ASSERT_EQ(a.records[k].q_true, b.records[k].q_true) << k;  // bit for bit
    ASSERT_EQ(a.records[k].force_N, b.records[k].force_N) << k;
  }
  EXPECT_EQ(a.result.wake_latency.count(), 0u);  // lock-step never sleeps
  EXPECT_EQ(b.result.wake_latency.count(), 501u);
}

TEST(Session, LockstepWithSkipPolicyHasNoMissesAndAllRecords) {
  const SessionRun a = run(ClockMode::kLockstep, OverrunPolicy::kSkip, 1.0);
  EXPECT_EQ(a.records.size(), 1001u);
  EXPECT_EQ(a.result.schedule.late_cycles, 0u);
  EXPECT_EQ(a.records.back().t_s, 1.0);
  for (std::size_t k = 1; k < a.records.size(); ++k) ASSERT_GT(a.records[k].t_s, a.records[k - 1].t_s);
}

TEST(Session, InjectedOverrunsSkipOneSlotEachAndThePlantKeepsGridTime) {
  // timing.inject_overrun_every: 100 — every 100th cycle overruns into the next
  // slot; the skip policy drops that slot and the plant is advanced over it.
  const SessionRun a = run(ClockMode::kLockstep, OverrunPolicy::kSkip, 1.0, 100);
  // 1001 slots; the 100th, 200th, …, 900th cycle run overrun (the 9 skipped
  // slots leave 992 cycles, so there is no 1000th).
  EXPECT_EQ(a.result.schedule.late_cycles, 9u);
  EXPECT_EQ(a.result.schedule.skipped_slots, 9u);
  EXPECT_EQ(a.records.size(), 1001u - 9u);
  int gaps = 0;
  for (std::size_t k = 1; k < a.records.size(); ++k) {
    const double step = a.records[k].t_s - a.records[k - 1].t_s;
    if (step > 1.5e-3) {
      ++gaps;
      EXPECT_NEAR(step, 2e-3, 1e-12);
      EXPECT_EQ(a.records[k].skipped_before, 1u);
    }
  }
  EXPECT_EQ(gaps, 9);
  EXPECT_EQ(a.result.stop_reason, kStopNone);
}

TEST(Session, AStopRequestFromOutsideEndsTheRunAtThatCycle) {
  const prs3::Parameters<double> p = io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3;
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.trajectory.kind = control::Huang2025SlidingMode{};
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, false);
  plant.reset(Vec3<double>(0.001, 0, 0));
  // Set before the first cycle (as a signal arriving then): that cycle is the
  // last, with zero force and the reason in its record. (pkm_cli.run_signal_stop
  // sends real signals to a real-time run.)
  std::atomic<bool> stop{true};
  SessionOptions o;
  o.duration_s = 1.0;
  o.stop_request = &stop;
  std::vector<CycleRecord> records;
  const SessionResult r = run_session(loop, plant, o, [&](const CycleRecord& rec) { records.push_back(rec); });
  EXPECT_EQ(r.stop_reason, kStopRequested);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records.back().stop_reason, kStopRequested);
  EXPECT_TRUE(records.back().force_N.isZero());
  EXPECT_EQ(r.stop_time_s, 0.0);
}

/// Rk4Plant that counts advance() calls, stalls once for 5 periods, and
/// says whether it advances by itself (drives on a bus) or is a simulation.
class StallingPlant final : public Plant {
 public:
  StallingPlant(const prs3::Parameters<double>& p, bool advances_itself) : inner_(p, false), self_(advances_itself) {
    inner_.reset(Vec3<double>(0.001, 0, 0));
  }
  void read(SensorFrame& s) override { inner_.read(s); }
  void write(const Vec3<double>& F) override { inner_.write(F); }
  PlantStatus advance(double dt) override {
    if (++advances == 3) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return inner_.advance(dt);
  }
  Vec3<double> true_pose() const override { return inner_.true_pose(); }
  bool advances_itself() const override { return self_; }
  int advances{0};

 private:
  test::Rk4Plant inner_;
  bool self_;
};

TEST(Session, SkippedSlotsAreReplayedForASimulationButNotForAPlantThatAdvancesItself) {
  const prs3::Parameters<double> p = io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3;
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.trajectory.kind = control::Huang2025SlidingMode{};
  SessionOptions o;
  o.mode = ClockMode::kRealtime;
  o.schedule.policy = OverrunPolicy::kSkip;
  o.duration_s = 0.02;
  for (const bool self : {false, true}) {
    Prs3ControlLoop loop(prs3::Model<double>(p), c);
    StallingPlant plant(p, self);
    const SessionResult r = run_session(loop, plant, o, nullptr);
    ASSERT_GE(r.schedule.skipped_slots, 3u) << "the 5 ms stall must skip slots";
    if (self) {
      EXPECT_EQ(static_cast<std::uint64_t>(plant.advances), r.cycles);  // one SYNC per cycle, no replay
    } else {
      EXPECT_GT(static_cast<std::uint64_t>(plant.advances), r.cycles);  // the missed time integrated
    }
  }
}

}  // namespace
}  // namespace pkm::rt
