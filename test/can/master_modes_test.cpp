// Tests of the master's cyclic modes, homing and enable gate
// (pkm/can/master.hpp, master_config.hpp, can_drives.hpp, inner_loop.hpp):
// the master with three SimulatedDrive slaves at node ids other than 1–3 on
// the in-process loopback bus, 1 kHz on a virtual clock. CSP and CSV start-up
// and set-points, the 0x6502 check, CiA 402 homing (current position, home
// switch, timeout, error), the enable gate, and the force → set-point
// conversion through the drive's inner loop, which must give back the force.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "allocation_counter.hpp"
#include "pkm/can/can_drives.hpp"
#include "pkm/can/inner_loop.hpp"
#include "pkm/can/loopback.hpp"
#include "pkm/can/master.hpp"
#include "pkm/can/simulated_drive.hpp"

namespace pkm::can {
namespace {

constexpr TimeUs kCycle = 1000;

MasterConfig modes_config(DriveMode mode, std::uint8_t first_node) {
  MasterConfig c;
  c.sdo_timeout_us = 20'000;
  c.enable_timeout_us = 50'000;
  c.mode_timeout_us = 50'000;
  for (int i = 0; i < 3; ++i) {
    c.drives[i].node_id = static_cast<std::uint8_t>(first_node + i);
    c.drives[i].mode = mode;
  }
  return c;
}

/// Master + three drives; the drives' raw encoder counts move with their
/// homing search (the plant coupling of `pkm drive-sim`, without a plant).
struct Rig {
  LoopbackBus<2> bus;  // 0: master, 1: drives
  MasterConfig config;
  CanopenMaster master;
  std::array<SimulatedDrive, 3> drives;
  std::array<double, 3> raw{};  ///< raw encoder counts per drive
  TimeUs now{0};

  explicit Rig(const MasterConfig& c, const SimulatedDriveOptions& opt = {}, double raw0 = 0)
      : config(c), master(config, bus.endpoint(0)) {
    EXPECT_TRUE(validate(config).ok) << validate(config).message;
    for (int i = 0; i < 3; ++i) {
      drives[i] = SimulatedDrive(config.drives[i].node_id, &bus.endpoint(1), opt);
      drives[i].start(0);
      raw[i] = raw0 + 1000.0 * i;
      drives[i].set_position_counts(static_cast<std::int32_t>(raw[i]));
    }
    Frame f;
    while (bus.endpoint(0).receive(f, nullptr)) {}
  }
  void drives_side() {
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : drives) d.on_frame(f, now);
    for (int i = 0; i < 3; ++i) {
      drives[i].poll(now);
      raw[i] += drives[i].homing_velocity_counts_per_s() * (kCycle * 1e-6);
      drives[i].set_position_counts(static_cast<std::int32_t>(std::lround(raw[i])));
    }
  }
  void cycle() {
    now += kCycle;
    Frame f;
    while (bus.endpoint(0).receive(f, nullptr)) master.on_frame(f, now);
    master.update(now);
    master.transmit(now);
    drives_side();
  }
  int start_up(int max_cycles = 3000) {
    master.start(now);
    int k = 0;
    while (k < max_cycles &&
           (master.phase() == MasterPhase::kConfiguring || master.phase() == MasterPhase::kEnabling)) {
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

TEST(MasterModes, CspStartsAtNodes11To13AndCarriesTheTargetPosition) {
  Rig rig(modes_config(DriveMode::kCsp, 11), {}, 50'000);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  for (int i = 0; i < 3; ++i) {
    const SimulatedDrive& d = rig.drives[i];
    EXPECT_EQ(d.node_id(), 11 + i);
    EXPECT_EQ(d.value(0x6061, 0), 8u);
    EXPECT_EQ(d.value(0x1600, 0), 2u);
    EXPECT_EQ(d.value(0x1600, 1), 0x60400010u);
    EXPECT_EQ(d.value(0x1600, 2), 0x607A0020u);
    EXPECT_EQ(d.value(0x1400, 1), 0x200u + 11 + i);
    EXPECT_EQ(d.value(0x1A00, 2), 0x60640020u);
    EXPECT_EQ(rig.master.feedback(i).supported_modes, 0x3A0u);
    // While enabling and until the loop commands, the set-point is where the drive is.
    EXPECT_EQ(static_cast<std::int32_t>(d.value(0x607A, 0)), 50'000 + 1000 * i);
  }
  for (int i = 0; i < 3; ++i) rig.master.set_target(i, -123'456 - i);  // INT32, beyond INT16
  rig.cycle();
  rig.cycle();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(static_cast<std::int32_t>(rig.drives[i].value(0x607A, 0)), -123'456 - i);
}

TEST(MasterModes, CsvStartsAndCarriesTheTargetVelocity) {
  Rig rig(modes_config(DriveMode::kCsv, 21));
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.drives[i].value(0x6061, 0), 9u);
    EXPECT_EQ(rig.drives[i].value(0x1600, 2), 0x60FF0020u);
    EXPECT_EQ(rig.drives[i].value(0x60FF, 0), 0u);  // hold: zero velocity until commanded
    rig.master.set_target(i, 70'000 * (i + 1));
  }
  rig.cycle();
  rig.cycle();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(static_cast<std::int32_t>(rig.drives[i].value(0x60FF, 0)), 70'000 * (i + 1));
}

TEST(MasterModes, SoftwareLimitsAreWrittenAndClampTheCspTarget) {
  MasterConfig c = modes_config(DriveMode::kCsp, 11);
  for (int i = 0; i < 3; ++i) {
    c.drives[i].software_limits = true;
    c.drives[i].min_position_counts = -1000;
    c.drives[i].max_position_counts = 200'000;
    c.drives[i].max_motor_speed = 4500;
  }
  Rig rig(c);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  EXPECT_EQ(static_cast<std::int32_t>(rig.drives[0].value(0x607D, 1)), -1000);
  EXPECT_EQ(rig.drives[0].value(0x607D, 2), 200'000u);
  EXPECT_EQ(rig.drives[0].value(0x6080, 0), 4500u);
  rig.master.set_target(0, 900'000);
  rig.master.set_target(1, -900'000);
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(static_cast<std::int32_t>(rig.drives[0].value(0x607A, 0)), 200'000);
  EXPECT_EQ(static_cast<std::int32_t>(rig.drives[1].value(0x607A, 0)), -1000);
}

TEST(MasterModes, ADriveWithoutTheModeIsRefusedNamingTheDriveAndTheObject) {
  SimulatedDriveOptions cst_only;
  cst_only.supported_modes = 0x200;  // cst
  Rig rig(modes_config(DriveMode::kCsp, 11), cst_only);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kModeNotSupported);
  const std::string text = rig.error_text();
  EXPECT_NE(text.find("node 11"), std::string::npos) << text;
  EXPECT_NE(text.find("0x6502 = 0x00000200"), std::string::npos) << text;
  EXPECT_NE(text.find("CSP"), std::string::npos) << text;
  for (const auto& d : rig.drives) {
    EXPECT_NE(d.state(), Cia402State::kOperationEnabled);
    EXPECT_EQ(d.value(0x6060, 0), 0u) << "no mode written to a drive that lacks it";
  }
}

TEST(MasterModes, HomingOnTheCurrentPositionSetsTheHomeOffset) {
  MasterConfig c = modes_config(DriveMode::kCst, 31);
  for (auto& d : c.drives) {
    d.homing.method = homing_method::kCurrentPosition;
    d.homing.home_offset_counts = 500;
  }
  Rig rig(c, {}, 77'000);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(rig.drives[i].homing_attained());
    EXPECT_EQ(rig.drives[i].value(0x6098, 0), 37u);
    EXPECT_EQ(rig.drives[i].value(0x6061, 0), 10u) << "back in the cyclic mode after homing";
    EXPECT_EQ(rig.master.feedback(i).position_counts, 500) << "the drive reports the home offset at home";
  }
}

TEST(MasterModes, HomingOnTheHomeSwitchSearchesUntilTheSwitch) {
  MasterConfig c = modes_config(DriveMode::kCsv, 41);
  for (auto& d : c.drives) {
    d.homing.method = homing_method::kHomeSwitchPositive;
    d.homing.switch_speed = 200'000;  // counts/s: 200 counts per cycle
  }
  SimulatedDriveOptions o;
  o.has_home_switch = true;
  o.home_switch_counts = 30'000;
  Rig rig(c, o, 0);
  const int cycles = rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  // Drive 0 travels 30 000 counts at 200 per cycle: at least 150 cycles.
  EXPECT_GE(cycles, 150);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(rig.drives[i].homing_attained());
    EXPECT_GE(rig.raw[i], 30'000.0);
    EXPECT_LT(rig.raw[i], 30'000.0 + 2 * 200);  // stopped at the switch (one cycle's travel after it)
    // After homing the drive reports 0 at the switch: the raw position less the switch's.
    EXPECT_EQ(rig.master.feedback(i).position_counts, static_cast<std::int32_t>(std::lround(rig.raw[i])) - 30'000);
  }
}

TEST(MasterModes, HomingThatTimesOutStopsTheDriveAndSaysSo) {
  MasterConfig c = modes_config(DriveMode::kCsp, 51);
  for (auto& d : c.drives) {
    d.homing.method = homing_method::kHomeSwitchPositive;
    d.homing.switch_speed = 1000;
    d.homing.timeout_us = 80'000;
  }
  Rig rig(c);  // no home switch: the search never ends
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kHomingTimeout);
  const std::string text = rig.error_text();
  EXPECT_NE(text.find("node 5"), std::string::npos) << text;
  EXPECT_NE(text.find("homing not attained"), std::string::npos) << text;
  EXPECT_NE(text.find("method 19"), std::string::npos) << text;
  EXPECT_GE(rig.now, 80'000);
  for (int k = 0; k < 20; ++k) rig.cycle();  // the disable the master sent goes through
  EXPECT_EQ(rig.drives[rig.master.error().axis].state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(rig.drives[rig.master.error().axis].homing_velocity_counts_per_s(), 0);
}

TEST(MasterModes, AHomingThatFailsOnOneAxisDisablesEveryAxisThatWasHoming) {
  // Axes 0 and 2 search a switch that is far away; axis 1 faults while it searches.
  MasterConfig c = modes_config(DriveMode::kCsp, 81);
  for (auto& d : c.drives) {
    d.homing.method = homing_method::kHomeSwitchPositive;
    d.homing.switch_speed = 1000;
    d.homing.timeout_us = 5'000'000;
  }
  SimulatedDriveOptions o;
  o.has_home_switch = true;
  o.home_switch_counts = 1'000'000;
  Rig rig(c, o);
  rig.master.start(rig.now);
  for (int k = 0; k < 60; ++k) rig.cycle();
  for (const auto& d : rig.drives) {
    ASSERT_EQ(d.state(), Cia402State::kOperationEnabled) << "every axis is searching";
    ASSERT_NE(d.homing_velocity_counts_per_s(), 0);
  }
  rig.drives[1].inject_fault(0x7500);
  for (int k = 0; k < 60; ++k) rig.cycle();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  // Its EMCY (or, without one, the statusword poll: kHomingError) ends the start-up at once, not a timeout.
  EXPECT_TRUE(rig.master.error().code == MasterErrorCode::kEmergency ||
              rig.master.error().code == MasterErrorCode::kHomingError)
      << rig.error_text();
  EXPECT_EQ(rig.master.error().axis, 1) << rig.error_text();
  EXPECT_LT(rig.now, 1'000'000);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(rig.drives[i].state(), Cia402State::kOperationEnabled) << "axis " << i << " left homing";
    EXPECT_EQ(rig.drives[i].homing_velocity_counts_per_s(), 0) << "axis " << i;
    EXPECT_NE(rig.master.state(i), Cia402State::kOperationEnabled) << "the master knows it";
  }
}

TEST(MasterModes, AHomingMethodTheDriveLacksIsAHomingError) {
  MasterConfig c = modes_config(DriveMode::kCst, 61);
  for (auto& d : c.drives) d.homing.method = 1;  // limit switch and index pulse: not in the simulated drive
  Rig rig(c);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kStartupFailed);
  EXPECT_EQ(rig.master.error().code, MasterErrorCode::kHomingError);
  EXPECT_NE(rig.error_text().find("homing error"), std::string::npos) << rig.error_text();
}

TEST(MasterModes, TheEnableGateHoldsEveryDriveBelowOperationEnabled) {
  Rig rig(modes_config(DriveMode::kCst, 71));
  rig.master.close_enable();
  rig.master.start(rig.now);
  for (int k = 0; k < 400; ++k) rig.cycle();
  EXPECT_EQ(rig.master.phase(), MasterPhase::kEnabling);
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d.nmt_state(), 0x05) << "PDOs run";
    EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
  }
  EXPECT_GT(rig.master.feedback(0).tpdos, 300u);
  rig.master.open_enable(rig.now);
  for (int k = 0; k < 20 && rig.master.phase() == MasterPhase::kEnabling; ++k) rig.cycle();
  EXPECT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
}

TEST(MasterModes, ConfigurationsTheMasterCannotRunAreRefused) {
  MasterConfig c = modes_config(DriveMode::kCsp, 11);
  EXPECT_TRUE(validate(c).ok) << validate(c).message;
  c.drives[1].rpdo.add({0x6040, 0, 16});  // a mapping without the CSP target
  EXPECT_FALSE(validate(c).ok);
  EXPECT_NE(std::string(validate(c).message).find("0x607A"), std::string::npos) << validate(c).message;
  c = modes_config(DriveMode::kCst, 11);
  c.drives[0].tpdo1.add({0x6041, 0, 16});
  c.drives[0].tpdo1.add({0x6071, 0, 16});  // a set-point in a TPDO
  EXPECT_FALSE(validate(c).ok);
  c = modes_config(DriveMode::kCsp, 11);
  c.drives[2].software_limits = true;
  c.drives[2].min_position_counts = 10;
  c.drives[2].max_position_counts = 10;
  EXPECT_FALSE(validate(c).ok);
  c = modes_config(DriveMode::kCsv, 11);
  c.drives[0].sdo_write_count = 1;
  c.drives[0].sdo_writes[0] = SdoWrite{0x2001, 0, 1, 0x1FF};
  EXPECT_FALSE(validate(c).ok);
  EXPECT_NE(std::string(validate(c).message).find("does not fit"), std::string::npos);
  // The default CSP/CSV traffic of three drives at 1 kHz, 1 Mbit/s fits the 90 % budget.
  const BusLoad load = compute_bus_load(bus_traffic(modes_config(DriveMode::kCsp, 11)));
  EXPECT_TRUE(load.fits);
  EXPECT_GT(load.utilisation, compute_bus_load(bus_traffic(modes_config(DriveMode::kCst, 11))).utilisation);
}

TEST(MasterModes, ExtraStartUpWritesReachTheDrive) {
  MasterConfig c = modes_config(DriveMode::kCst, 11);
  for (auto& d : c.drives) {
    d.sdo_write_count = 2;
    d.sdo_writes[0] = SdoWrite{0x605A, 0, 2, 2};  // a quick-stop option other than the master's 6
    d.sdo_writes[1] = SdoWrite{0x6098, 0, 1, 37};
  }
  Rig rig(c);
  rig.start_up();
  ASSERT_EQ(rig.master.phase(), MasterPhase::kRunning) << rig.error_text();
  EXPECT_EQ(rig.drives[2].value(0x605A, 0), 2u) << "the extra write comes after the master's own";
  EXPECT_EQ(rig.drives[2].value(0x6098, 0), 37u);
}

/// The force → set-point conversion, end to end through the drive's own loop:
/// a CSP (then CSV) drive whose slider accelerates uniformly must apply the
/// force the controller asked for, also in the cycle after a lost TPDO. The
/// bound is the rounding alone: ½ ‰ of torque, and the gains times what
/// rounding a position to a count does to the prediction (½ count in p₁,
/// 1 count/T in v, 2 counts/T² in a: ĥ within 3.5 counts and ḣ̂ within
/// 4 counts/T for fresh feedback, twice that after a lost TPDO). Leaving out
/// the acceleration term costs kp a T² (CSP) or 1.5 kv a T (CSV) — 0.38 N and
/// 2.3 N here —, the prediction altogether kp v T: each well above the bound.
void check_force_through_inner_loop(DriveMode mode) {
  ActuatorParameters<double> actuator{};  // 5 mm lead, η 0.9, 131072 counts/rev …
  actuator.rated_torque_Nm = 0.05;        // … and a small motor: 1 ‰ = 0.057 N of slider force
  const DriveUnits units(actuator);
  InnerLoopModel loop;
  loop.kp_N_per_m = 2e5;
  loop.kd_N_s_per_m = 50;
  loop.kv_N_s_per_m = 800;
  SimulatedDriveOptions o;
  const double per_count = 1000.0 * units.torque_per_force_m() / units.rated_torque_Nm() / units.counts_per_metre();
  o.csp_kp_permille_per_count = loop.kp_N_per_m * per_count;
  o.csp_kd_permille_per_count_per_s = loop.kd_N_s_per_m * per_count;
  o.csv_kv_permille_per_count_per_s = loop.kv_N_s_per_m * per_count;
  MasterConfig c = modes_config(mode, 11);
  for (auto& d : c.drives) {
    d.max_torque_permille = 30000;
    d.max_motor_speed = 100'000;  // rpm: the speed limit (0x6080) out of the way of the ramp
  }
  LoopbackBus<2> bus;
  CanDrives drives(c, bus.endpoint(0), {units, units, units}, {loop, loop, loop});
  std::array<SimulatedDrive, 3> sim;
  for (int i = 0; i < 3; ++i) {
    sim[i] = SimulatedDrive(c.drives[i].node_id, &bus.endpoint(1), o);
    sim[i].start(0);
  }
  const double T = kCycle * 1e-6;
  const double v0 = 52'000.0, a = 5e7;  // counts/s, counts/s² (2 mm/s, 1.9 m/s²)
  double t = 0;
  auto raw_at = [&](double time) { return 1e6 + v0 * time + 0.5 * a * time * time; };
  TimeUs now = 0;
  DriveSensors s;
  const std::array<double, 3> force{40.0, -25.0, 3.0};
  const double count_m = 1.0 / units.counts_per_metre();
  const double rounding = 0.5 * std::abs(units.force_from_permille(1));
  const double fresh = mode == DriveMode::kCsp ? loop.kp_N_per_m * 3.5 * count_m + loop.kd_N_s_per_m * 4 * count_m / T
                                               : loop.kv_N_s_per_m * 4 * count_m / T;
  pkm::test::AllocationCounter counter;
  drives.start(now);
  double worst = 0, worst_after_loss = 0;
  int compared = 0;
  const int lost_at = 1300;  // the cycle whose TPDOs are lost
  for (int k = 0; k < 1500; ++k) {
    now += kCycle;
    drives.read_sensors(now, s);
    drives.write_forces(Vec3<double>(force[0], force[1], force[2]), now);
    // The drives' side: the slider moves one period, then the SYNC applies the set-point.
    const bool running = drives.master().phase() == MasterPhase::kRunning;
    if (running) t += T;
    for (auto& d : sim) {
      d.set_position_counts(static_cast<std::int32_t>(std::lround(raw_at(t))));
      d.set_velocity_counts(static_cast<std::int32_t>(std::lround(v0 + a * t)));
    }
    bus.set_drop_id(k == lost_at ? 0x18Bu : 0xFFFFFFFFu);  // axis 0's TPDO of this SYNC
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : sim) d.on_frame(f, now);
    for (auto& d : sim) d.poll(now);
    if (running && k > 1000) {
      for (int i = 0; i < 3; ++i) {
        const double err = std::abs(units.force_from_permille(sim[i].torque_actual_permille()) - force[i]);
        (k == lost_at + 1 && i == 0 ? worst_after_loss : worst) =
            std::max(k == lost_at + 1 && i == 0 ? worst_after_loss : worst, err);
        ++compared;
      }
    }
  }
  bus.set_drop_id(0xFFFFFFFFu);
  EXPECT_EQ(drives.master().phase(), MasterPhase::kRunning);
  EXPECT_GT(compared, 1000);
  std::printf("%s: worst force error %.6f N (bound %.4f N), after a lost TPDO %.6f N (bound %.4f N)\n",
              std::string(to_string(mode)).c_str(), worst, rounding + fresh, worst_after_loss, rounding + 2 * fresh);
  EXPECT_LE(worst, rounding + fresh) << "worst force error " << worst << " N";
  EXPECT_LE(worst_after_loss, rounding + 2 * fresh) << "after a lost TPDO " << worst_after_loss << " N";
  EXPECT_GT(worst_after_loss, 0.0) << "the lost-TPDO cycle was compared";
  EXPECT_EQ(counter.allocations(), 0u) << "read_sensors/write_forces allocate nothing";
  // The bound is below what the acceleration term is worth, so the test can fail on it.
  const double acceleration_term = mode == DriveMode::kCsp ? loop.kp_N_per_m * a * count_m * T * T
                                                           : 1.5 * loop.kv_N_s_per_m * a * count_m * T;
  EXPECT_LT(rounding + fresh, 0.5 * acceleration_term);
}

TEST(MasterModes, CspSetPointsGiveTheControllersForceThroughTheDrivesLoop) {
  check_force_through_inner_loop(DriveMode::kCsp);
}
TEST(MasterModes, CsvSetPointsGiveTheControllersForceThroughTheDrivesLoop) {
  check_force_through_inner_loop(DriveMode::kCsv);
}

TEST(InnerLoopModel, InvertsTheDriveLawOnePeriodAhead) {
  InnerLoopModel m;
  m.kp_N_per_m = 1e5;
  m.kd_N_s_per_m = 30;
  m.kv_N_s_per_m = 400;
  const double h = 0.3, hd = 0.02, F = 17.5;
  EXPECT_NEAR(m.csp_force_N(m.position_setpoint_m(F, h, hd), h, hd), F, 1e-9);
  EXPECT_NEAR(m.csv_force_N(m.velocity_setpoint_mps(F, hd), hd), F, 1e-12);
}

TEST(SliderPrediction, IsExactForConstantAcceleration) {
  // h(t) = h0 + v0 t + ½ a t²: positions at t = 0, T, 2T; predict the state at 3T.
  const double h0 = 0.25, v0 = 0.1, a = 7.0, T = 1e-3;
  auto h = [&](double t) { return h0 + v0 * t + 0.5 * a * t * t; };
  const double v_prev = (h(T) - h(0)) / T, v = (h(2 * T) - h(T)) / T;
  const SliderPrediction p = predict_at_application(h(2 * T), v, (v - v_prev) / T, T, T);
  EXPECT_NEAR(p.h_m, h(3 * T), 1e-15);
  EXPECT_NEAR(p.hd_mps, v0 + a * 3 * T, 1e-12);
  // A lost sample: positions at 0, T, 3T (span 2T), predicted two periods on, at 5T.
  const double v2 = (h(3 * T) - h(T)) / (2 * T);
  const double a2 = (v2 - (h(T) - h(0)) / T) / (0.5 * (2 * T + T));
  const SliderPrediction q = predict_at_application(h(3 * T), v2, a2, 2 * T, 2 * T);
  EXPECT_NEAR(q.h_m, h(5 * T), 1e-15);
  EXPECT_NEAR(q.hd_mps, v0 + a * 5 * T, 1e-12);
}

}  // namespace
}  // namespace pkm::can
