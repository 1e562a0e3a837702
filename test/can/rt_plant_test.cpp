// Tests for pkm/can/rt_plant.hpp: CanDrives through the pkm::rt::Plant
// interface the 1 kHz loop uses, against three simulated drives — on the
// loopback bus stepped by the test, and in lock-step, where advance() waits
// (bounded) for the TPDOs of its SYNC from drives that answer only while the
// master waits (the way `pkm drive-sim` answers over TCP).
#include "pkm/can/rt_plant.hpp"

#include <gtest/gtest.h>

#include <string>

#include "allocation_counter.hpp"
#include "answering_link.hpp"
#include "pkm/can/loopback.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::can {
namespace {

std::array<DriveUnits, 3> huang2025_units() {
  const io::RobotDescription robot = io::load_robot(test::source_path("config/robots/huang2025.yaml"));
  const prs3::Model<double> model(robot.prs3);
  return {DriveUnits(model), DriveUnits(model), DriveUnits(model)};
}

TEST(CanDrivesPlant, RunsAsAnRtPlantAndReportsAFaultAsPlantStatus) {
  const std::array<DriveUnits, 3> units = huang2025_units();
  LoopbackBus<2> bus;
  MasterConfig c;
  CanDrives drives(c, bus.endpoint(0), units);
  CanDrivesPlant plant(drives);
  rt::Plant& p = plant;
  std::array<SimulatedDrive, 3> sim;
  for (int i = 0; i < 3; ++i) {
    sim[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus.endpoint(1));
    sim[i].start(0);
    sim[i].set_position_counts(100 * (i + 1));
  }
  drives.start(0);
  rt::SensorFrame s;
  auto cycle = [&](const Vec3<double>& F) {
    p.read(s);
    p.write(F);
    const rt::PlantStatus st = p.advance(0.001);
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : sim) d.on_frame(f, 0);
    for (auto& d : sim) d.poll(0);
    return st;
  };
  for (int k = 0; k < 500 && drives.master().phase() != MasterPhase::kRunning; ++k)
    ASSERT_EQ(cycle(Vec3<double>::Zero()), rt::PlantStatus::kOk);
  ASSERT_EQ(drives.master().phase(), MasterPhase::kRunning);
  pkm::test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(cycle(Vec3<double>(5, 6, 7)), rt::PlantStatus::kOk);
  EXPECT_EQ(counter.allocations(), 0u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s.encoder_counts[i], 100 * (i + 1));
  EXPECT_EQ(sim[2].torque_actual_permille(), units[2].permille_from_force(7));
  EXPECT_TRUE(p.advances_itself());
  bus.inject(0, make_error_frame(error_class::kBusOff));
  EXPECT_EQ(cycle(Vec3<double>::Zero()), rt::PlantStatus::kFault);
  EXPECT_STREQ(p.fault_message(), "all drives: bus-off");
  EXPECT_TRUE(std::isnan(p.true_pose()[0]));
}

TEST(CanDrivesPlant, RealTimeStaleFeedbackIsCountedAndMoreThanTwoInARowIsANamedFault) {
  // Issue #18, defect 14: in real time the loop ran 1778 of 2995 cycles on
  // stale feedback and the run ended "ok". Now every stale read is counted,
  // and the third in a row is the master's kStaleFeedback: advance() of that
  // cycle sends the quick stop and reports the fault.
  const std::array<DriveUnits, 3> units = huang2025_units();
  LoopbackBus<2> bus;
  MasterConfig c;
  CanDrives drives(c, bus.endpoint(0), units);
  CanDrivesPlant plant(drives);
  std::array<SimulatedDrive, 3> sim;
  for (int i = 0; i < 3; ++i) {
    sim[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus.endpoint(1));
    sim[i].start(0);
  }
  drives.start(0);
  rt::SensorFrame s;
  TimeUs now = 0;
  auto cycle = [&] {
    plant.set_time(now += 1000);
    plant.read(s);
    plant.write(Vec3<double>(1, 1, 1));
    const rt::PlantStatus st = plant.advance(0.001);
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr))
      for (auto& d : sim) d.on_frame(f, now);
    for (auto& d : sim) d.poll(now);
    return st;
  };
  for (int k = 0; k < 500 && drives.master().phase() != MasterPhase::kRunning; ++k)
    ASSERT_EQ(cycle(), rt::PlantStatus::kOk);
  ASSERT_EQ(drives.master().phase(), MasterPhase::kRunning);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(cycle(), rt::PlantStatus::kOk);
  // One lost TPDO, then two in a row: stale cycles, counted, no fault.
  pkm::test::AllocationCounter counter;
  for (const bool lose : {true, false, true, true, false, false}) {
    bus.set_drop_id(lose ? 0x183u : 0xFFFFFFFFu);
    ASSERT_EQ(cycle(), rt::PlantStatus::kOk) << plant.fault_message();
  }
  EXPECT_EQ(plant.counters().stale_reads, 3u);
  EXPECT_EQ(plant.counters().longest_stale_run, 2u);
  // Lost for good: reads 1 and 2 stale and tolerated, read 3 stops.
  bus.set_drop_id(0x183u);
  ASSERT_EQ(cycle(), rt::PlantStatus::kOk);  // the answer to this SYNC is lost
  ASSERT_EQ(cycle(), rt::PlantStatus::kOk);
  ASSERT_EQ(cycle(), rt::PlantStatus::kOk);
  EXPECT_EQ(cycle(), rt::PlantStatus::kFault);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_STREQ(plant.fault_message(), "axis 2 (node 3): stale feedback, no TPDO for 3 cycles in a row");
  EXPECT_EQ(plant.counters().stale_reads, 6u);
  EXPECT_EQ(plant.counters().longest_stale_run, 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(drives.master().last_controlword(i), controlword::kQuickStop) << i;
}

TEST(CanDrivesPlant, LockstepAdvanceReturnsWithTheTpdosOfItsSyncWithoutAllocating) {
  fake::AnsweringLink link;
  MasterConfig c;
  CanDrives drives(c, link, huang2025_units());
  CanPlantOptions o;
  o.clock = &fake::clock_us;
  o.lockstep = true;
  CanDrivesPlant plant(drives, 0, o);
  drives.start(fake::clock_us());
  rt::SensorFrame s;
  // Start-up by hand: configuring (answers only while waiting), then enabling in lock-step.
  for (int k = 0; k < 5000 && drives.master().phase() != MasterPhase::kRunning; ++k) {
    plant.read(s);
    plant.write(Vec3<double>::Zero());
    if (drives.master().phase() == MasterPhase::kConfiguring) {
      drives.write_forces(Vec3<double>::Zero(), fake::clock_us());
      link.wait_readable(1);
    } else {
      ASSERT_EQ(plant.advance(0.001), rt::PlantStatus::kOk) << plant.fault_message();
    }
  }
  ASSERT_EQ(drives.master().phase(), MasterPhase::kRunning) << plant.fault_message();
  const std::uint32_t tpdos0 = drives.master().feedback(2).tpdos;
  const std::uint64_t syncs0 = plant.counters().syncs;
  pkm::test::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) {
    plant.read(s);
    plant.write(Vec3<double>(1, 2, 3 + k % 5));
    ASSERT_EQ(plant.advance(0.001), rt::PlantStatus::kOk) << plant.fault_message();
    // The TPDO of this very SYNC is in before advance() returns.
    ASSERT_EQ(drives.master().feedback(2).tpdos, tpdos0 + static_cast<std::uint32_t>(k) + 1);
    ASSERT_EQ(drives.master().feedback(2).torque_actual_permille, drives.units(2).permille_from_force(3 + k % 5));
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(plant.counters().syncs - syncs0, 200u);
  EXPECT_EQ(plant.counters().stale_reads, 0u);
  EXPECT_EQ(plant.counters().feedback_timeouts, 0u);
  EXPECT_EQ(s.encoder_counts[1], 2000);

  // Drives that stop answering: the wait ends at its timeout with a fault naming the axis.
  link.answering = false;
  plant.read(s);
  const TimeUs t0 = fake::g_now_us;
  EXPECT_EQ(plant.advance(0.001), rt::PlantStatus::kFault);
  EXPECT_GE(fake::g_now_us - t0, o.feedback_timeout_us);
  EXPECT_LT(fake::g_now_us - t0, o.feedback_timeout_us + 1000);
  EXPECT_EQ(plant.counters().feedback_timeouts, 1u);
  EXPECT_NE(std::string(plant.fault_message()).find("axis 0 (node 1) sent no TPDO within 100 ms"), std::string::npos)
      << plant.fault_message();
  EXPECT_EQ(plant.advance(0.001), rt::PlantStatus::kFault);  // latched
}

TEST(CanDrivesPlant, LockstepWithoutAClockIsRefusedAtConstruction) {
  LoopbackBus<2> bus;
  MasterConfig c;
  CanDrives drives(c, bus.endpoint(0), huang2025_units());
  CanPlantOptions o;
  o.lockstep = true;
  EXPECT_THROW(CanDrivesPlant(drives, 0, o), std::invalid_argument);
}

}  // namespace
}  // namespace pkm::can
