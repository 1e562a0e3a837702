// Tests for pkm/can/drive_startup.hpp: start-up to Operation enabled with the
// enable preload, failures that name the drive and its state in bounded time,
// and the quick stop after a run — on drives that answer only while the
// master waits (answering_link.hpp), in lock-step on a test clock.
#include "pkm/can/drive_startup.hpp"

#include <gtest/gtest.h>

#include <string>

#include "answering_link.hpp"
#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::can {
namespace {

std::array<DriveUnits, 3> units() {
  const prs3::Model<double> model(io::load_robot(pkm::test::source_path("config/robots/huang2025.yaml")).prs3);
  return {DriveUnits(model), DriveUnits(model), DriveUnits(model)};
}

DriveCycleOptions lockstep_on_the_test_clock() {
  DriveCycleOptions o;
  o.lockstep = true;
  o.clock = &fake::clock_us;
  return o;
}

std::string start_up_error(fake::AnsweringLink& link, const DriveCycleOptions& o = lockstep_on_the_test_clock()) {
  CanDrives drives(MasterConfig{}, link, units());
  try {
    start_drives(drives, o);
  } catch (const DriveStartupError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(StartDrives, ReachesOperationEnabledHoldingTheForceTheEncodersAskFor) {
  fake::AnsweringLink link;
  CanDrives drives(MasterConfig{}, link, units());
  Vec3<double> seen_h = Vec3<double>::Zero();
  const HoldForce hold = [&](const DriveSensors& s, Vec3<double>& F) {
    seen_h = s.h_m;
    F = Vec3<double>(10, 20, 30);
    return true;
  };
  const TimeUs t0 = fake::g_now_us;
  const StartupReport r = start_drives(drives, lockstep_on_the_test_clock(), hold);
  EXPECT_EQ(drives.master().phase(), MasterPhase::kRunning);
  EXPECT_LT(fake::g_now_us - t0, 1'000'000);
  EXPECT_GT(r.syncs, 0u);
  EXPECT_TRUE(r.preloaded);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(link.drives[i].state(), Cia402State::kOperationEnabled);
    // Enabled with the preload, before the loop sent any command.
    EXPECT_EQ(link.drives[i].torque_actual_permille(), drives.units(i).permille_from_force(10.0 * (i + 1)));
    EXPECT_DOUBLE_EQ(seen_h[i], drives.units(i).position_from_counts_m(1000 * (i + 1)));
  }
  EXPECT_TRUE(stop_drives(drives, lockstep_on_the_test_clock()));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(link.drives[i].state(), Cia402State::kQuickStopActive);
    EXPECT_EQ(link.drives[i].torque_actual_permille(), 0);
  }
}

TEST(StartDrives, NoDriveOnTheBusFailsAtTheFirstSdoNamingTheDrive) {
  fake::AnsweringLink link;
  link.answering = false;
  const TimeUs t0 = fake::g_now_us;
  const std::string e = start_up_error(link);
  EXPECT_LT(fake::g_now_us - t0, 200'000);  // the 50 ms SDO timeout, not the 10 s overall bound
  EXPECT_NE(e.find("CAN start-up failed"), std::string::npos) << e;
  EXPECT_NE(e.find("axis 0 (node 1): SDO abort 0x05040000"), std::string::npos) << e;
  EXPECT_NE(e.find("reading 0x1000:00"), std::string::npos) << e;
  EXPECT_NE(e.find("node 1: NMT no heartbeat yet, no TPDO yet"), std::string::npos) << e;
}

TEST(StartDrives, DriveThatNeverEnablesIsNamedWithTheStateItIsStuckIn) {
  std::array<SimulatedDriveOptions, 3> options{};
  options[1].ignore_switch_on = true;
  fake::AnsweringLink link(options);
  const TimeUs t0 = fake::g_now_us;
  const std::string e = start_up_error(link);
  EXPECT_LT(fake::g_now_us - t0, 3'000'000);  // the 1 s enable budget per transition
  EXPECT_NE(e.find("axis 1 (node 2): Operation enabled not reached, drive in state 'Ready to switch on'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("node 2: NMT operational, 402 'Ready to switch on'"), std::string::npos) << e;
  // The axes that did enable were given torque off before the error.
  for (int i = 0; i < 3; ++i) EXPECT_NE(link.drives[i].state(), Cia402State::kOperationEnabled) << i;
}

TEST(StartDrives, OverallTimeoutEndsAStartUpThatIsStillGoing) {
  fake::AnsweringLink link;
  DriveCycleOptions o = lockstep_on_the_test_clock();
  o.timeout_us = 500;  // far less than the SDO scripts take
  const std::string e = start_up_error(link, o);
  EXPECT_NE(e.find("did not finish within 0.001 s (master phase 'configuring')"), std::string::npos) << e;
}

}  // namespace
}  // namespace pkm::can
