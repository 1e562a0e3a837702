// Tests for pkm/can/rt_plant.hpp: CanDrives through the pkm::rt::Plant
// interface the 1 kHz loop uses, against three simulated drives.
#include "pkm/can/rt_plant.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "pkm/can/loopback.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::can {
namespace {

TEST(CanDrivesPlant, RunsAsAnRtPlantAndReportsAFaultAsPlantStatus) {
  const io::RobotDescription robot = io::load_robot(test::source_path("config/robots/huang2025.yaml"));
  const prs3::Model<double> model(robot.prs3);
  std::array<DriveUnits, 3> units{DriveUnits(model), DriveUnits(model), DriveUnits(model)};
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
  bus.inject(0, make_error_frame(error_class::kBusOff));
  EXPECT_EQ(cycle(Vec3<double>::Zero()), rt::PlantStatus::kFault);
  EXPECT_STREQ(p.fault_message(), "bus-off");
  EXPECT_TRUE(std::isnan(p.true_pose()[0]));
}

}  // namespace
}  // namespace pkm::can
