// Tests for pkm/can/master.hpp and pkm/can/can_drives.hpp: the master with
// three SimulatedDrive slaves on the in-process loopback bus, 1 kHz on a
// virtual clock. Start-up (SDO scripts, PDO mapping, CST mode), the torque
// path, and every fault the supervisor handles.
#include "pkm/can/master.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "allocation_counter.hpp"
#include "pkm/can/can_drives.hpp"
#include "pkm/can/loopback.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/model.hpp"
#include "test_data.hpp"

namespace pkm::can {
namespace {

constexpr TimeUs kCycle = 1000;

struct Rig {
  LoopbackBus<3> bus;  // 0: master, 1: drives, 2: bus monitor
  MasterConfig config;
  CanopenMaster master;
  std::array<SimulatedDrive, 3> drives;
  TimeUs now{0};
  std::array<bool, 3> present{true, true, true};

  static MasterConfig make_config() {
    MasterConfig c;
    c.sdo_timeout_us = 20'000;
    c.enable_timeout_us = 50'000;
    c.mode_timeout_us = 50'000;
    return c;
  }
  explicit Rig(const MasterConfig& c = make_config(), std::array<SimulatedDriveOptions, 3> opts = {})
      : config(c), master(config, bus.endpoint(0)) {
    EXPECT_TRUE(validate(config).ok) << validate(config).message;
    for (int i = 0; i < 3; ++i) {
      drives[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus.endpoint(1), opts[i]);
      drives[i].start(0);
    }
    Frame f;
    while (bus.endpoint(0).receive(f, nullptr)) {}  // boot-up messages before the master runs
    master.start(0);
  }
  void drives_side() {
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr))
      for (int i = 0; i < 3; ++i)
        if (present[i]) drives[i].on_frame(f, now);
    for (int i = 0; i < 3; ++i)
      if (present[i]) drives[i].poll(now);
  }
  void cycle() {
    now += kCycle;
    Frame f;
    while (bus.endpoint(0).receive(f, nullptr)) master.on_frame(f, now);
    master.update(now);
    master.transmit(now);
    drives_side();
  }
  /// Cycles until the phase leaves configuring/enabling (bounded).
  int start_up(int max_cycles = 2000) {
    int k = 0;
    while (k < max_cycles && (master.phase() == MasterPhase::kConfiguring ||
                              master.phase() == MasterPhase::kEnabling)) {
      cycle();
      ++k;
    }
    return k;
  }
  std::string error_text() const {
    char buf[256];
    format_error(master.error(), buf, sizeof buf);
    return buf;
  }
};

TEST(CanopenMaster, StartUpReachesOperationEnabledInCst) {
  Rig rig;
  const int cycles = rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  EXPECT_LT(cycles, 500);
  for (int i = 0; i < 3; ++i) {
    const SimulatedDrive& d = rig.drives[i];
    EXPECT_EQ(d.state(), Cia402State::kOperationEnabled);
    EXPECT_EQ(d.nmt_state(), 0x05);
    EXPECT_EQ(d.value(0x6061, 0), 10u);
    EXPECT_EQ(d.value(0x60C2, 1), 1u);
    EXPECT_EQ(static_cast<std::int8_t>(d.value(0x60C2, 2)), -3);
    EXPECT_EQ(d.value(0x1006, 0), 1000u);
    EXPECT_EQ(d.value(0x1017, 0), 100u);
    EXPECT_EQ(d.value(0x1016, 1), (0x7Fu << 16) | 300u);
    EXPECT_EQ(d.value(0x605A, 0), 6u);
    EXPECT_EQ(d.value(0x6007, 0), 3u);
    // PDO mapping as configured, PDOs enabled (bit 31 clear).
    EXPECT_EQ(d.value(0x1600, 0), 2u);
    EXPECT_EQ(d.value(0x1600, 1), 0x60400010u);
    EXPECT_EQ(d.value(0x1600, 2), 0x60710010u);
    EXPECT_EQ(d.value(0x1400, 1), 0x201u + i);
    EXPECT_EQ(d.value(0x1A00, 0), 3u);
    EXPECT_EQ(d.value(0x1A00, 1), 0x60410010u);
    EXPECT_EQ(d.value(0x1A00, 2), 0x60640020u);
    EXPECT_EQ(d.value(0x1A00, 3), 0x60770010u);
    EXPECT_EQ(d.value(0x1800, 1), 0x181u + i);
    EXPECT_EQ(d.value(0x1801, 1) >> 31, 1u);  // velocity TPDO off by default
    EXPECT_STREQ(rig.master.feedback(i).device_name, "pkm simulated CiA 402 drive");  // segmented upload
  }
}

TEST(CanopenMaster, WrongPdoOrderIsRejectedByTheDrive) {
  // The simulated drive enforces CANopenNode's order; check it does, so the
  // start-up test above proves the master's order.
  LoopbackBus<2> bus;
  SimulatedDrive d(1, &bus.endpoint(1));
  d.start(0);
  SdoClient sdo(1, &bus.endpoint(0), 10'000);
  auto run = [&] {
    Frame f;
    for (int k = 0; k < 10; ++k) {
      while (bus.endpoint(1).receive(f, nullptr)) d.on_frame(f, k);
      while (bus.endpoint(0).receive(f, nullptr)) sdo.on_frame(f, k);
    }
  };
  sdo.start_write(0x1600, 1, 0x60400010, 4, 0);  // RPDO still enabled: mapping locked
  run();
  EXPECT_EQ(sdo.status(), SdoStatus::kAborted);
  sdo.start_write(0x1400, 1, 0x80000201u, 4, 0);
  run();
  ASSERT_EQ(sdo.status(), SdoStatus::kDone);
  sdo.start_write(0x1400, 1, 0x201u, 4, 0);  // enabling with an empty mapping
  run();
  EXPECT_EQ(sdo.status(), SdoStatus::kAborted);
}

TEST(CanopenMaster, EnableTorqueGoesOutWithEnableOperationAndIsAppliedFromThatSync) {
  Rig rig;
  const std::array<std::int16_t, 3> preload{78, -5, 1200};
  for (int i = 0; i < 3; ++i) rig.master.set_enable_torque(i, preload[i]);
  std::array<int, 3> first_enabled_torque{-99999, -99999, -99999};
  int rpdos_with_torque_before_enable = 0;
  for (int k = 0; k < 2000 && rig.master.phase() != MasterPhase::kRunning; ++k) {
    rig.cycle();
    Frame f;
    while (rig.bus.endpoint(2).receive(f, nullptr)) {
      const bool rpdo = (f.id & 0x780) == 0x200 && f.len == 4;
      if (rpdo && get_u16(&f.data[0]) != controlword::kEnableOperation && get_u16(&f.data[2]) != 0)
        ++rpdos_with_torque_before_enable;
    }
    for (int i = 0; i < 3; ++i) {
      if (first_enabled_torque[i] == -99999 && rig.drives[i].state() == Cia402State::kOperationEnabled)
        first_enabled_torque[i] = rig.drives[i].torque_actual_permille();
    }
  }
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  EXPECT_EQ(rpdos_with_torque_before_enable, 0);
  // The drive holds the preload from the SYNC it enters Operation enabled at
  // (1200 is clamped to 0x6072 = 1000).
  EXPECT_EQ(first_enabled_torque[0], 78);
  EXPECT_EQ(first_enabled_torque[1], -5);
  EXPECT_EQ(first_enabled_torque[2], 1000);
  // Running: the target torque takes over where the application sets one; an
  // axis it has not commanded yet keeps holding its preload (issue #17: a CSP
  // axis must not see target 0 in its first running cycle, a CST axis must not
  // drop its holding torque).
  rig.master.set_target_torque(0, 7);
  rig.cycle();
  EXPECT_EQ(rig.drives[0].torque_actual_permille(), 7);
  EXPECT_EQ(rig.drives[1].torque_actual_permille(), -5);
  rig.master.set_target_torque(1, 0);
  rig.cycle();
  EXPECT_EQ(rig.drives[1].torque_actual_permille(), 0);
}

struct Running : ::testing::Test {
  Rig rig;
  void SetUp() override {
    rig.start_up();
    ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  }
};

TEST_F(Running, TargetTorqueReachesTheDrivesAndComesBackAsTorqueActual) {
  const std::array<std::int16_t, 3> pm{120, -340, 999};
  for (int i = 0; i < 3; ++i) rig.master.set_target_torque(i, pm[i]);
  for (int k = 0; k < 3; ++k) rig.cycle();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drives[i].torque_actual_permille(), pm[i]);
    EXPECT_EQ(rig.master.feedback(i).torque_actual_permille, pm[i]);
  }
  rig.drives[1].set_position_counts(-123456);
  for (int k = 0; k < 2; ++k) rig.cycle();
  EXPECT_EQ(rig.master.feedback(1).position_counts, -123456);
  EXPECT_EQ(rig.master.counters().tx_failures, 0u);
}

TEST_F(Running, DriveFaultMidTrajectoryQuickStopsAllAxesWithinTwoCycles) {
  for (int i = 0; i < 3; ++i) rig.master.set_target_torque(i, 200);
  for (int k = 0; k < 50; ++k) rig.cycle();
  rig.drives[1].inject_fault(0x2310);  // over-current on axis 1
  int cycles = 0;
  bool others_stopped = false;
  while (cycles < 10 && !others_stopped) {
    rig.cycle();
    ++cycles;
    others_stopped = rig.master.last_controlword(0) == controlword::kQuickStop &&
                     rig.master.last_controlword(2) == controlword::kQuickStop;
  }
  EXPECT_TRUE(others_stopped);
  EXPECT_LE(cycles, 2);
  rig.cycle();
  EXPECT_EQ(rig.drives[0].state(), Cia402State::kQuickStopActive);
  EXPECT_EQ(rig.drives[2].state(), Cia402State::kQuickStopActive);
  EXPECT_EQ(rig.drives[0].torque_actual_permille(), 0);
  EXPECT_EQ(rig.master.phase(), MasterPhase::kSafeStop);
  // EMCY arrives before the faulted TPDO: either names axis 1.
  EXPECT_EQ(rig.master.error().axis, 1);
  EXPECT_TRUE(rig.master.error().code == MasterErrorCode::kEmergency ||
              rig.master.error().code == MasterErrorCode::kDriveFault);
  EXPECT_NE(rig.error_text().find("axis 1 (node 2)"), std::string::npos);
}

TEST_F(Running, EmergencyAloneQuickStopsAllAxes) {
  // An EMCY without a state change (e.g. a warning-class code).
  Frame emcy = make_frame(0x083, 8);
  put_u16(&emcy.data[0], 0x4310);
  emcy.data[2] = 0x08;
  ASSERT_EQ(rig.bus.endpoint(1).send(emcy), TxStatus::kOk);
  rig.cycle();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.master.last_controlword(i), controlword::kQuickStop) << i;
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kEmergency);
  EXPECT_EQ(rig.master.error().emcy_code, 0x4310);
  EXPECT_NE(rig.error_text().find("0x4310"), std::string::npos);
}

TEST_F(Running, HeartbeatLossTurnsTorqueOffWithinTheConfiguredTime) {
  for (int i = 0; i < 3; ++i) rig.master.set_target_torque(i, 300);
  for (int k = 0; k < 20; ++k) rig.cycle();
  // Drive 3 goes silent (heartbeats and PDOs): unplugged.
  rig.present[2] = false;
  const TimeUs lost_at = rig.now;
  TimeUs off_at = -1;
  for (int k = 0; k < 1000 && off_at < 0; ++k) {
    rig.cycle();
    if (rig.master.last_controlword(0) == controlword::kDisableVoltage &&
        rig.master.last_controlword(1) == controlword::kDisableVoltage)
      off_at = rig.now;
  }
  ASSERT_GT(off_at, 0);
  EXPECT_EQ(rig.master.error().axis, 2);
  // TPDO freshness (20 cycles) or the heartbeat (300 ms), whichever first: both
  // within the heartbeat time plus one cycle.
  EXPECT_LE(off_at - lost_at, TimeUs(rig.config.heartbeat_timeout_ms) * 1000 + kCycle);
  rig.cycle();
  EXPECT_EQ(rig.drives[0].state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(rig.drives[1].state(), Cia402State::kSwitchOnDisabled);
}

TEST_F(Running, ASyncItDidNotSendIsASecondProducerAndQuickStopsAllAxesInTheSameCycle) {
  // Issue #18, defect 14: a second client sending SYNCs went unnoticed while the
  // drives stepped at both rates. The loopback bus, like SocketCAN and
  // socketcand, never hands the master its own SYNC: 100 cycles of its own
  // SYNCs are no fault.
  for (int i = 0; i < 3; ++i) rig.master.set_target_torque(i, 250);
  for (int k = 0; k < 100; ++k) rig.cycle();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  EXPECT_EQ(rig.master.counters().foreign_syncs, 0u);
  // Another producer's SYNC (a second master, a tool on the bus monitor port).
  ASSERT_EQ(rig.bus.endpoint(2).send(make_frame(0x080, 0)), TxStatus::kOk);
  pkm::test::AllocationCounter counter;
  rig.cycle();  // the SYNC is read and the RPDOs of this very cycle carry the quick stop
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(rig.master.phase(), MasterPhase::kSafeStop);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kForeignSync);
  EXPECT_EQ(rig.master.counters().foreign_syncs, 1u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.master.last_controlword(i), controlword::kQuickStop) << i;
  EXPECT_EQ(rig.error_text(), "all drives: second SYNC producer on the bus");
  rig.cycle();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drives[i].state(), Cia402State::kQuickStopActive) << i;
    EXPECT_EQ(rig.drives[i].torque_actual_permille(), 0) << i;
  }
}

TEST(CanopenMaster, ASecondSyncProducerDuringStartUpFailsTheStartUp) {
  Rig rig;
  for (int k = 0; k < 3; ++k) rig.cycle();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kConfiguring);
  ASSERT_EQ(rig.bus.endpoint(2).send(make_frame(0x080, 1)), TxStatus::kOk);  // a SYNC with a counter byte
  rig.cycle();
  EXPECT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kForeignSync);
}

TEST(CanopenMaster, OnALinkThatEchoesOwnFramesOnlySyncsBeyondItsOwnAreForeign) {
  MasterConfig c = Rig::make_config();
  c.own_frames_echoed = true;
  Rig rig(c);
  // The echo: every SYNC the master sends comes back to it once.
  auto echoing_cycle = [&rig](int extra_syncs) {
    rig.now += kCycle;
    Frame f;
    while (rig.bus.endpoint(0).receive(f, nullptr)) rig.master.on_frame(f, rig.now);
    rig.master.update(rig.now);
    const std::uint64_t before = rig.master.counters().syncs;
    rig.master.transmit(rig.now);
    for (std::uint64_t n = before; n < rig.master.counters().syncs; ++n) rig.bus.inject(0, make_frame(0x080, 0));
    for (int n = 0; n < extra_syncs; ++n) rig.bus.inject(0, make_frame(0x080, 0));
    rig.drives_side();
  };
  for (int k = 0; k < 2000 && rig.master.phase() != MasterPhase::kRunning; ++k) echoing_cycle(0);
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  for (int k = 0; k < 200; ++k) echoing_cycle(0);
  EXPECT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  EXPECT_EQ(rig.master.counters().foreign_syncs, 0u);
  echoing_cycle(1);  // one SYNC more than it sent
  rig.cycle();
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kForeignSync);
  EXPECT_EQ(rig.master.phase(), MasterPhase::kSafeStop);
}

TEST_F(Running, FeedbackStaleForMoreThanTwoCyclesInARowQuickStopsAllAxes) {
  // Issue #18, defect 14: in real time 1778 of 2995 cycles ran on stale
  // feedback and the run exited 0. Axis 1's TPDOs are lost from now on (its
  // heartbeat still comes): two stale cycles are tolerated, the third stops
  // every axis with a quick stop in that cycle's RPDOs, long before the
  // 20-cycle TPDO timeout.
  for (int i = 0; i < 3; ++i) rig.master.set_target_torque(i, 150);
  for (int k = 0; k < 20; ++k) rig.cycle();
  rig.bus.set_drop_id(0x182);
  rig.cycle();  // reads the last TPDO that got through; the drives' answer to this SYNC is lost
  int stale_cycles = 0;
  while (stale_cycles < 10 && rig.master.phase() == MasterPhase::kRunning) {
    rig.cycle();
    ++stale_cycles;
  }
  EXPECT_EQ(stale_cycles, 3);
  EXPECT_EQ(rig.master.phase(), MasterPhase::kSafeStop);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kStaleFeedback);
  EXPECT_EQ(rig.master.error().axis, 1);
  EXPECT_EQ(rig.error_text(), "axis 1 (node 2): stale feedback, no TPDO for 3 cycles in a row");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.master.last_controlword(i), controlword::kQuickStop) << i;
  rig.cycle();
  EXPECT_EQ(rig.drives[0].state(), Cia402State::kQuickStopActive);
  EXPECT_EQ(rig.drives[2].state(), Cia402State::kQuickStopActive);
}

TEST_F(Running, SingleAndDoubleLostTpdosAreStaleCyclesNotAStop) {
  // Lost TPDOs of axis 0 in the patterns 1 lost / 1 through and 2 lost / 1
  // through for 300 cycles: the feedback is never more than 2 cycles old, so
  // the run goes on (the plant counts the stale cycles, rt_plant.hpp).
  for (int k = 0; k < 300; ++k) {
    const bool lose = k < 150 ? k % 2 == 0 : k % 3 != 2;
    rig.bus.set_drop_id(lose ? 0x181u : 0xFFFFFFFFu);
    rig.cycle();
    ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << "cycle " << k << ": " << rig.error_text();
  }
  rig.bus.set_drop_id(0xFFFFFFFFu);
  for (int k = 0; k < 5; ++k) rig.cycle();
  EXPECT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
}

TEST(CanopenMaster, HeartbeatTimeoutAloneTurnsTorqueOff) {
  MasterConfig c = Rig::make_config();
  c.tpdo_timeout_cycles = 0;  // only the heartbeat consumer
  c.heartbeat_timeout_ms = 150;
  std::array<SimulatedDriveOptions, 3> opts{};
  Rig rig(c, opts);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  SimulatedDriveOptions silent;
  silent.heartbeat_enabled = false;
  rig.drives[0].set_options(silent);
  // The last heartbeat of drive 1 is at most 100 ms old now.
  TimeUs off_at = -1;
  const TimeUs t0 = rig.now;
  for (int k = 0; k < 1000 && off_at < 0; ++k) {
    rig.cycle();
    if (rig.master.error().code == MasterErrorCode::kHeartbeatLost) off_at = rig.now;
  }
  ASSERT_GT(off_at, 0);
  EXPECT_EQ(rig.master.error().axis, 0);
  EXPECT_LE(off_at - t0, 150'000 + kCycle);
  EXPECT_GE(off_at - t0, 150'000 - 100'000);  // not before the consumer time after the last heartbeat
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.master.last_controlword(i), controlword::kDisableVoltage);
}

TEST_F(Running, BusOffErrorFrameIsASafeStop) {
  for (int i = 0; i < 3; ++i) rig.master.set_target_torque(i, 500);
  rig.cycle();
  rig.bus.inject(0, make_error_frame(error_class::kBusOff));
  rig.cycle();
  EXPECT_EQ(rig.master.phase(), MasterPhase::kSafeStop);
  EXPECT_TRUE(rig.master.bus_off());
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kBusOff);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.master.last_controlword(i), controlword::kDisableVoltage);
  rig.cycle();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.drives[i].torque_actual_permille(), 0);
}

TEST(CanopenMaster, SdoAbortAtStartUpNamesObjectAndCode) {
  std::array<SimulatedDriveOptions, 3> opts{};
  opts[1].abort_index = 0x6060;
  opts[1].abort_sub = 0;
  opts[1].abort_code = sdo_abort::kValueRange;
  Rig rig(Rig::make_config(), opts);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  const MasterError& e = rig.master.error();
  EXPECT_EQ(e.code, MasterErrorCode::kSdoAbort);
  EXPECT_EQ(e.axis, 1);
  EXPECT_EQ(e.index, 0x6060);
  EXPECT_EQ(e.abort_code, sdo_abort::kValueRange);
  const std::string text = rig.error_text();
  EXPECT_NE(text.find("axis 1 (node 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("0x06090030"), std::string::npos) << text;
  EXPECT_NE(text.find("writing 0x6060:00"), std::string::npos) << text;
  EXPECT_NE(text.find("invalid value"), std::string::npos) << text;
}

TEST(CanopenMaster, MissingDriveTimesOutOnTheFirstSdo) {
  Rig rig;
  rig.present[2] = false;
  const int cycles = rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  EXPECT_EQ(rig.master.error().axis, 2);
  EXPECT_EQ(rig.master.error().abort_code, sdo_abort::kTimeout);
  EXPECT_EQ(rig.master.error().index, 0x1000);
  EXPECT_LE(cycles, 20 + 2);  // sdo_timeout 20 ms
  EXPECT_NE(rig.error_text().find("SDO protocol timed out"), std::string::npos);
}

TEST(CanopenMaster, DriveThatNeverReachesOperationEnabledFailsInBoundedTime) {
  std::array<SimulatedDriveOptions, 3> opts{};
  opts[0].ignore_switch_on = true;  // STO-like
  Rig rig(Rig::make_config(), opts);
  rig.start_up(5000);
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  const MasterError& e = rig.master.error();
  EXPECT_EQ(e.code, MasterErrorCode::kEnableTimeout);
  EXPECT_EQ(e.axis, 0);
  EXPECT_EQ(e.state, Cia402State::kReadyToSwitchOn);
  const std::string text = rig.error_text();
  EXPECT_NE(text.find("Ready to switch on"), std::string::npos) << text;
  EXPECT_NE(text.find("axis 0 (node 1)"), std::string::npos) << text;
  // Bounded: failed within the enable budget (50 ms) plus a few transitions.
  EXPECT_LE(e.time_us, 200'000);
  // The other axes were taken back to torque off.
  for (int k = 0; k < 3; ++k) rig.cycle();
  EXPECT_EQ(rig.drives[1].state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(rig.drives[2].state(), Cia402State::kSwitchOnDisabled);
}

TEST(CanopenMaster, ModeDisplayThatNeverFollowsFailsStartUp) {
  std::array<SimulatedDriveOptions, 3> opts{};
  opts[2].mode_display_delay_syncs_or_polls = 1'000'000;
  Rig rig(Rig::make_config(), opts);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kModeNotReached);
  EXPECT_EQ(rig.master.error().axis, 2);
  EXPECT_NE(rig.error_text().find("0x6061 = 0, expected 10"), std::string::npos) << rig.error_text();
}

TEST(CanopenMaster, DriveInFaultAtStartUpIsResetAndEnabled) {
  Rig rig;
  rig.drives[0].inject_fault(0x3210);  // a fault left over from before
  rig.start_up();
  EXPECT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
}

TEST_F(Running, NoHeapAllocationPerCycle) {
  pkm::test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    rig.master.set_target_torque(k % 3, static_cast<std::int16_t>(k % 500));
    rig.cycle();
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(rig.master.phase(), MasterPhase::kRunning);
  EXPECT_GE(rig.master.feedback(0).tpdos, 2000u);
}

TEST(BusLoadValidation, ConfigThatDoesNotFitIsRejected) {
  MasterConfig c;
  EXPECT_TRUE(validate(c).ok) << validate(c).message;
  c.bitrate_bps = 500'000;
  const ConfigCheck r = validate(c);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(std::string(r.message).find("bus load"), std::string::npos) << r.message;
  c.bitrate_bps = 1'000'000;
  for (int i = 0; i < 3; ++i) {
    c.drives[i].velocity_tpdo = true;
    c.drives[i].velocity_tpdo_every = 1;  // velocity at 1 kHz too: over budget
  }
  EXPECT_FALSE(validate(c).ok);
  for (int i = 0; i < 3; ++i) c.drives[i].velocity_tpdo_every = 10;
  EXPECT_TRUE(validate(c).ok) << validate(c).message;
  c.drives[1].node_id = 1;
  EXPECT_NE(std::string(validate(c).message).find("used twice"), std::string::npos);
}

TEST(CanDrives, ForcesInSensorsOutInSiUnitsFromTheRobotFile) {
  const io::RobotDescription robot = io::load_robot(test::source_path("config/robots/huang2025.yaml"));
  const prs3::Model<double> model(robot.prs3);
  std::array<DriveUnits, 3> units{DriveUnits(model), DriveUnits(model), DriveUnits(model)};
  LoopbackBus<2> bus;
  MasterConfig c = Rig::make_config();
  CanDrives plant(c, bus.endpoint(0), units);
  std::array<SimulatedDrive, 3> drives;
  for (int i = 0; i < 3; ++i) {
    drives[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus.endpoint(1));
    drives[i].start(0);
  }
  plant.start(0);
  DriveSensors s;
  const Vec3<double> F(10.0, -25.0, 40.0);
  TimeUs now = 0;
  for (int k = 0; k < 600; ++k) {
    now += kCycle;
    plant.read_sensors(now, s);
    plant.write_forces(F, now);
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : drives) d.on_frame(f, now);
    for (int i = 0; i < 3; ++i) {
      drives[i].set_position_counts(1000 * (i + 1));
      drives[i].poll(now);
    }
  }
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.fresh);
  for (int i = 0; i < 3; ++i) {
    // Independent of DriveUnits: τ = F P / (2π η) and ‰ of rated torque.
    const auto& a = robot.prs3.actuator;
    const double tau = F[i] * a.screw_lead_m / (2 * 3.141592653589793 * a.efficiency);
    EXPECT_EQ(drives[i].torque_actual_permille(), static_cast<std::int16_t>(std::lround(1000 * tau / a.rated_torque_Nm)));
    EXPECT_NEAR(s.force_actual_N[i], F[i], units[i].force_from_permille(1) / 2 + 1e-12);
    EXPECT_NEAR(s.h_m[i], 1000.0 * (i + 1) * a.screw_lead_m / a.encoder_counts_per_rev, 1e-15);
  }
}

}  // namespace
}  // namespace pkm::can
