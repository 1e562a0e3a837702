// The CAN fault soak (issue #18): the real CANopen master (CanDrives,
// CanDrivesPlant in real-time mode: no wait for the TPDOs, a read that finds
// none is stale) and the real 3-PRS loop (rt::Prs3ControlLoop of
// config/runs/huang2025-smc.yaml, rt::run_session) against simulated drives on
// a simulated huang2025 (fault_link.hpp), on a virtual 1 kHz clock. Each run
// injects one fault at a random cycle (std::mt19937, seed stated per run) and
// asserts, per fault class (docs/robustness.md, "CAN faults"):
//   - detected and named: the stop reason kStopPlant and the master's error text;
//   - the reaction: every axis's RPDO carries the quick stop (torque off for a
//     lost heartbeat) within the class's detection bound plus 0 cycles, and
//     that bound is 0 cycles (EMCY, drive fault, second SYNC producer),
//     2 cycles (lost feedback, a stalled link) or the heartbeat consumer time;
//   - tolerated faults (one or two lost TPDOs, duplicated frames) do not stop
//     the run; the lost TPDOs are counted as stale cycles;
//   - nothing lost from the log: one record per cycle, 0 … last without a gap,
//     no ring drop, the last record of a stopped run carries the stop;
//   - the drives end stopped (stop_drives after the run, as pkm run does), also
//     after a stall once the link is back;
//   - no crash, and under ASan no leak (this binary runs in the asan stage).
// Volume: PKM_SOAK_RUNS runs per fault class (default 3: the ctest `unit`
// run; `ctest -L soak` runs 1000 per class), seeds 1000·class + 1 … + N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "fault_link.hpp"
#include "pkm/can/can_drives.hpp"
#include "pkm/can/drive_startup.hpp"
#include "pkm/can/rt_plant.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "pkm/rt/session.hpp"
#include "pkm/runs/run_config.hpp"
#include "test_data.hpp"

namespace pkm::can::soak {
namespace {

enum class Fault {
  kDriveFault,       ///< a drive faults (EMCY + statusword Fault)
  kEmergency,        ///< an EMCY alone
  kHeartbeatStop,    ///< a drive stops its heartbeat (PDOs go on)
  kLostTpdos,        ///< one or two TPDOs of one axis lost: tolerated
  kPersistentLoss,   ///< every TPDO of one axis lost from then on
  kDuplicates,       ///< every received frame twice for a while: harmless
  kForeignSync,      ///< a second SYNC producer
  kStallReconnect,   ///< no frame in or out for 5–60 ms, then the link is back
};

const char* name(Fault f) {
  switch (f) {
    case Fault::kDriveFault: return "drive fault";
    case Fault::kEmergency: return "EMCY";
    case Fault::kHeartbeatStop: return "heartbeat stop";
    case Fault::kLostTpdos: return "one or two lost TPDOs";
    case Fault::kPersistentLoss: return "persistent TPDO loss";
    case Fault::kDuplicates: return "duplicated frames";
    case Fault::kForeignSync: return "second SYNC producer";
    case Fault::kStallReconnect: return "stalled link and reconnect";
  }
  return "?";
}

constexpr double kDuration_s = 1.0;  // 1001 cycles
constexpr int kCycles = 1001;

/// CanDrivesPlant with the soak's clock and fault schedule: after each
/// advance the virtual clock moves one period and the faults due before the
/// next cycle's read are applied.
class SoakPlant final : public rt::Plant {
 public:
  using Schedule = std::function<void(int next_cycle)>;
  SoakPlant(CanDrivesPlant& inner, CanopenMaster& master, int& cycle, Schedule schedule)
      : inner_(&inner), master_(&master), cycle_(&cycle), schedule_(std::move(schedule)) {}
  void read(rt::SensorFrame& s) override {
    inner_->read(s);
    if (detected_cycle < 0 && master_->phase() == MasterPhase::kSafeStop) detected_cycle = *cycle_;
  }
  void write(const Vec3<double>& F) override { inner_->write(F); }
  rt::PlantStatus advance(double dt_s) override {
    const rt::PlantStatus st = inner_->advance(dt_s);
    g_now_us += 1000;
    ++*cycle_;
    schedule_(*cycle_);
    return st;
  }
  Vec3<double> true_pose() const override { return inner_->true_pose(); }
  bool advances_itself() const override { return true; }
  const char* fault_message() const override { return inner_->fault_message(); }

  int detected_cycle{-1};  ///< the cycle whose read found the master in safe stop

 private:
  CanDrivesPlant* inner_;
  CanopenMaster* master_;
  int* cycle_;
  Schedule schedule_;
};

struct Outcome {
  bool stopped{false};
  int injected_at{-1};
  int detected_at{-1};
  int reaction_at{-1};  ///< first cycle ≥ injection whose RPDOs all carry the expected stop
  std::string fault_text;
  std::uint16_t stop_reason{0};
  std::uint64_t stale_reads{0}, longest_stale_run{0};
  bool drives_stopped{false};
};

const runs::RunConfig& run_config() {
  static const runs::RunConfig cfg = [] {
    runs::RunConfig c = runs::load_run_config(test::source_path("config/runs/huang2025-smc.yaml"),
                                              {test::source_path("config/robots")});
    c.duration_s = kDuration_s;
    return c;
  }();
  return cfg;
}

/// One run with one fault of class `fault` drawn from `seed`.
Outcome soak_run(Fault fault, unsigned seed) {
  const runs::RunConfig& cfg = run_config();
  std::mt19937 rng(seed);
  const int at = std::uniform_int_distribution<int>(50, 600)(rng);
  const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
  const int lost = std::uniform_int_distribution<int>(1, 2)(rng);          // kLostTpdos
  const int repeat_cycles = std::uniform_int_distribution<int>(1, 200)(rng);  // kDuplicates
  const int stall_ms = std::uniform_int_distribution<int>(5, 60)(rng);      // kStallReconnect
  const std::uint16_t emcy_code = static_cast<std::uint16_t>(std::uniform_int_distribution<int>(0x1000, 0xFFFF)(rng));

  g_now_us = 1'000'000;
  int cycle = 0;
  SimulatedMachine machine(cfg.robot.prs3, cfg.initial_pose);
  FaultLink link(machine, cycle, kCycles + 8);
  const prs3::Model<double> controller(cfg.robot.prs3);
  rt::Prs3ControlLoop loop(controller, cfg.loop);
  MasterConfig mc;
  const ActuatorParameters<double>& actuator = controller.parameters().actuator;
  const std::uint16_t limit = DriveUnits::permille_limit_for_force(actuator, cfg.loop.limits.force_max_N);
  for (int i = 0; i < 3; ++i) mc.drives[i].max_torque_permille = limit;
  const std::array<DriveUnits, 3> units{DriveUnits(actuator, limit, 0), DriveUnits(actuator, limit, 0),
                                        DriveUnits(actuator, limit, 0)};
  CanDrives drives(mc, link, units);
  DriveCycleOptions cycle_options;  // lock-step start-up: the machine answers each SYNC at once
  cycle_options.clock = &ticking_us;
  (void)start_drives(drives, cycle_options, holding_force_preload(controller));
  EXPECT_EQ(drives.master().phase(), MasterPhase::kRunning);
  CanPlantOptions po;
  po.clock = &now_us;  // real-time mode: no wait for the TPDOs
  CanDrivesPlant can_plant(drives, 0, po);

  auto schedule = [&](int next) {
    if (next != at) return;
    switch (fault) {
      case Fault::kDriveFault: machine.drives[axis].inject_fault(emcy_code); break;
      case Fault::kEmergency: {
        Frame emcy = make_frame(0x081u + axis, 8);
        put_u16(&emcy.data[0], emcy_code);
        emcy.data[2] = 0x01;
        link.inject(emcy);
        break;
      }
      case Fault::kHeartbeatStop: {
        SimulatedDriveOptions silent;
        silent.heartbeat_enabled = false;
        machine.drives[axis].set_options(silent);
        break;
      }
      case Fault::kLostTpdos: link.drop(0x181u + axis, lost); break;
      case Fault::kPersistentLoss: link.drop(0x181u + axis, -1); break;
      case Fault::kDuplicates: link.duplicate_until_cycle = at + repeat_cycles; break;
      case Fault::kForeignSync:
        link.inject(make_frame(0x080, 0));
        machine.to_drives(make_frame(0x080, 0));  // the drives step on it too
        break;
      case Fault::kStallReconnect: link.stall_until(g_now_us + stall_ms * 1000); break;
    }
  };
  SoakPlant plant(can_plant, drives.master(), cycle, schedule);
  rt::SessionOptions so;
  so.mode = rt::ClockMode::kLockstep;
  so.schedule = cfg.schedule;
  so.duration_s = cfg.duration_s;
  so.plant_watchdog_ns = cfg.loop.stall_timeout_ns;
  std::vector<std::uint64_t> cycles;
  std::vector<std::uint16_t> reasons;
  cycles.reserve(kCycles + 8);
  reasons.reserve(kCycles + 8);
  link.logging = true;
  const rt::SessionResult res = rt::run_session(loop, plant, so, [&](const rt::CycleRecord& r) {
    cycles.push_back(r.cycle);
    reasons.push_back(r.stop_reason);
  });
  link.logging = false;

  Outcome out;
  out.injected_at = at;
  out.detected_at = plant.detected_cycle;
  out.stop_reason = res.stop_reason;
  out.stopped = res.stop_reason != rt::kStopNone;
  out.fault_text = res.plant_fault;
  out.stale_reads = can_plant.counters().stale_reads;
  out.longest_stale_run = can_plant.counters().longest_stale_run;
  // Nothing lost from the log.
  EXPECT_EQ(res.ring_drops, 0u);
  EXPECT_EQ(cycles.size(), res.cycles);
  for (std::size_t k = 0; k < cycles.size(); ++k) {
    if (cycles[k] != k) {
      ADD_FAILURE() << "record " << k << " is cycle " << cycles[k];
      break;
    }
  }
  if (out.stopped && !reasons.empty()) {
    EXPECT_EQ(reasons.back(), res.stop_reason);
  }
  if (!out.stopped) {
    EXPECT_EQ(res.cycles, static_cast<std::uint64_t>(kCycles));
  }
  // The reaction: the first cycle from the injection on whose RPDOs all stop.
  const std::uint16_t expected = fault == Fault::kHeartbeatStop ? controlword::kDisableVoltage : controlword::kQuickStop;
  for (int c = at; c < static_cast<int>(res.cycles) && out.reaction_at < 0; ++c) {
    const CycleTx& tx = link.log[static_cast<std::size_t>(c)];
    bool all = true;
    for (int i = 0; i < 3; ++i) {
      if (fault == Fault::kDriveFault && i == axis) continue;  // the faulted drive's own stepper resets it
      all = all && tx.rpdo[i] && tx.controlword[i] == expected && tx.torque_permille[i] == 0;
    }
    if (all) out.reaction_at = c;
  }
  // Bring the drives down as pkm run does (a stall has ended by now: reconnected).
  DriveCycleOptions stop = cycle_options;
  stop.timeout_us = 1'000'000;
  out.drives_stopped = stop_drives(drives, stop);
  for (int i = 0; i < 3; ++i) EXPECT_NE(machine.drives[i].state(), Cia402State::kOperationEnabled) << "axis " << i;
  return out;
}

int runs_per_class() {
  const char* env = std::getenv("PKM_SOAK_RUNS");
  const int n = env != nullptr ? std::atoi(env) : 0;
  return n > 0 ? n : 3;
}

class FaultSoak : public ::testing::TestWithParam<Fault> {};

TEST_P(FaultSoak, EveryInjectionIsDetectedNamedAndStoppedInBoundOrTolerated) {
  const Fault fault = GetParam();
  const int n = runs_per_class();
  int worst_detect = 0, worst_react = 0;
  for (int r = 0; r < n; ++r) {
    const unsigned seed = 1000u * static_cast<unsigned>(fault) + static_cast<unsigned>(r) + 1;
    SCOPED_TRACE(std::string(name(fault)) + ", seed " + std::to_string(seed));
    const Outcome o = soak_run(fault, seed);
    // stop_drives confirms from the TPDOs; an axis whose TPDOs are lost for
    // good cannot be confirmed (pkm run: "NOT confirmed stopped"), though the
    // drive did stop (soak_run checks every drive's own state).
    EXPECT_EQ(o.drives_stopped, fault != Fault::kPersistentLoss);
    const bool tolerated = fault == Fault::kLostTpdos || fault == Fault::kDuplicates;
    if (tolerated) {
      EXPECT_FALSE(o.stopped) << o.fault_text;
      EXPECT_EQ(o.detected_at, -1);
      if (fault == Fault::kLostTpdos) {
        EXPECT_GE(o.stale_reads, 1u);
        EXPECT_LE(o.stale_reads, 2u);
        EXPECT_EQ(o.stale_reads, o.longest_stale_run);
      }
      if (fault == Fault::kDuplicates) {
        EXPECT_EQ(o.stale_reads, 0u);
      }
      continue;
    }
    ASSERT_TRUE(o.stopped) << "injected at cycle " << o.injected_at << " and not detected";
    EXPECT_EQ(o.stop_reason & rt::kStopPlant, rt::kStopPlant);
    const char* needle = "";
    int detect_bound = 0;
    switch (fault) {
      case Fault::kDriveFault: needle = "emergency message, error code"; break;
      case Fault::kEmergency: needle = "emergency message, error code"; break;
      case Fault::kHeartbeatStop:
        needle = "heartbeat lost";
        detect_bound = static_cast<int>(MasterConfig{}.heartbeat_timeout_ms) + 1;  // the consumer time, in cycles
        break;
      case Fault::kPersistentLoss: needle = "stale feedback, no TPDO for 3 cycles in a row"; detect_bound = 2; break;
      case Fault::kForeignSync: needle = "all drives: second SYNC producer on the bus"; break;
      case Fault::kStallReconnect: needle = "stale feedback, no TPDO for 3 cycles in a row"; detect_bound = 2; break;
      default: break;
    }
    EXPECT_NE(o.fault_text.find(needle), std::string::npos) << o.fault_text;
    if (fault != Fault::kForeignSync && fault != Fault::kStallReconnect && fault != Fault::kPersistentLoss) {
      EXPECT_EQ(o.fault_text.rfind("axis ", 0), 0u) << "names the drive: " << o.fault_text;
    }
    ASSERT_GE(o.detected_at, o.injected_at);
    EXPECT_LE(o.detected_at - o.injected_at, detect_bound);
    ASSERT_GE(o.reaction_at, 0) << "no stop in the RPDOs";
    EXPECT_LE(o.reaction_at - o.detected_at, 0) << "the stop goes out in the detecting cycle";
    EXPECT_LE(o.reaction_at - o.injected_at, std::max(detect_bound, 2));
    worst_detect = std::max(worst_detect, o.detected_at - o.injected_at);
    worst_react = std::max(worst_react, o.reaction_at - o.injected_at);
  }
  std::printf("soak %-28s %d runs: worst detection %d cycles, worst stop %d cycles after the injection\n",
              name(fault), n, worst_detect, worst_react);
}

INSTANTIATE_TEST_SUITE_P(AllClasses, FaultSoak,
                         ::testing::Values(Fault::kDriveFault, Fault::kEmergency, Fault::kHeartbeatStop,
                                           Fault::kLostTpdos, Fault::kPersistentLoss, Fault::kDuplicates,
                                           Fault::kForeignSync, Fault::kStallReconnect),
                         [](const ::testing::TestParamInfo<Fault>& info) {
                           std::string s = name(info.param);
                           for (char& c : s) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return s;
                         });

}  // namespace
}  // namespace pkm::can::soak
