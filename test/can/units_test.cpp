// Tests for pkm/can/units.hpp: against prs3::force_from_motor_torque (the
// inverse written separately) and the actuator numbers of the robot file.
#include "pkm/can/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/joint_space_dynamics.hpp"
#include "test_data.hpp"

namespace pkm::can {
namespace {

struct Huang : ::testing::Test {
  io::RobotDescription robot = io::load_robot(test::source_path("config/robots/huang2025.yaml"));
  prs3::Model<double> model{robot.prs3};
};

TEST_F(Huang, ForceTorqueRoundTripAndEquation56) {
  const DriveUnits u(model);
  for (double F : {-300.0, -1.5, 0.0, 2.0, 47.0, 310.0}) {
    const double tau = u.torque_from_force_Nm(F);
    EXPECT_NEAR(prs3::force_from_motor_torque(model, tau), F, 1e-12 * (1 + std::abs(F)));
    const auto& a = robot.prs3.actuator;
    EXPECT_NEAR(tau, F * a.screw_lead_m / (2 * M_PI * a.efficiency), 1e-15);
  }
}

TEST_F(Huang, PermilleQuantisationAndClamp) {
  const DriveUnits u(model, 800);
  const double f_per_pm = u.force_from_permille(1);
  EXPECT_NEAR(f_per_pm, robot.prs3.actuator.rated_torque_Nm / 1000 / u.torque_per_force_m(), 1e-12);
  for (int pm = -800; pm <= 800; pm += 37) {
    const double F = u.force_from_permille(static_cast<std::int16_t>(pm));
    EXPECT_EQ(u.permille_from_force(F), pm);
    EXPECT_EQ(u.permille_from_force(F + 0.49 * f_per_pm), pm);
  }
  EXPECT_EQ(u.permille_from_force(1e9), 800);
  EXPECT_EQ(u.permille_from_force(-1e9), -800);
  EXPECT_EQ(u.permille_from_force(std::nan("")), 0);
}

TEST_F(Huang, TorqueLimitForAForceLimitPassesExactlyThatForce) {
  // huang2025: τ_rated 0.29 N·m = 328 N; the SMC run's 1000 N → ⌈3048.7⌉ = 3049 ‰.
  const std::uint16_t lim = DriveUnits::permille_limit_for_force(model, 1000);
  EXPECT_EQ(lim, 3049);
  const DriveUnits u(model, lim);
  EXPECT_GE(u.force_from_permille(static_cast<std::int16_t>(lim)), 1000.0);
  EXPECT_LT(u.force_from_permille(static_cast<std::int16_t>(lim - 1)), 1000.0);
  EXPECT_EQ(u.permille_from_force(1000), lim);  // not clamped below the loop's limit
  EXPECT_EQ(DriveUnits::permille_limit_for_force(model, u.force_from_permille(1000)), 1000);  // exact: no extra ‰
  EXPECT_EQ(DriveUnits::permille_limit_for_force(model, INFINITY), 32767);
  EXPECT_EQ(DriveUnits::permille_limit_for_force(model, 0), 1);
}

TEST_F(Huang, CountsAndPosition) {
  const DriveUnits u(model, 1000, 0.1);
  const auto& a = robot.prs3.actuator;
  EXPECT_NEAR(u.position_from_counts_m(static_cast<std::int32_t>(a.encoder_counts_per_rev)), 0.1 + a.screw_lead_m, 1e-15);
  for (std::int32_t c : {-500000, -1, 0, 1, 131072, 7654321})
    EXPECT_EQ(u.counts_from_position(u.position_from_counts_m(c)), c);
}

}  // namespace
}  // namespace pkm::can
