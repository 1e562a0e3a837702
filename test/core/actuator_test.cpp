// Tests for include/pkm/core/actuator.hpp: the unit conversions of one
// ball-screw axis against their definitions and against each other.
#include "pkm/core/actuator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace pkm {
namespace {

ActuatorParameters<double> screw(double lead_m, double efficiency, double cpr) {
  ActuatorParameters<double> a;
  a.screw_lead_m = lead_m;
  a.efficiency = efficiency;
  a.encoder_counts_per_rev = cpr;
  a.rated_torque_Nm = 1.27;
  a.rotor_inertia_kgm2 = 3.3e-5;
  return a;
}

TEST(Actuator, CountsToHeightIsLeadOverResolutionPlusOffset) {
  const ActuatorParameters<double> a = screw(0.005, 0.9, 131072);
  EXPECT_NEAR(slider_height_from_counts(131072, a, 0.1), 0.105, 1e-15);  // one revolution = one lead
  EXPECT_NEAR(slider_height_from_counts(-1, a), -0.005 / 131072, 1e-20);
  EXPECT_DOUBLE_EQ(metres_per_count(a), 0.005 / 131072);
  EXPECT_EQ(slider_height_from_counts(12345, a, 0.02), slider_height_from_counts(12345, 0.005, 131072, 0.02));
}

TEST(Actuator, EncoderRoundTripIsWithinHalfACount) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> h(-0.4, 0.6), offset(-0.05, 0.05);
  for (const double cpr : {4096.0, 131072.0, 1048576.0}) {
    const ActuatorParameters<double> a = screw(0.01, 0.95, cpr);
    for (int k = 0; k < 1000; ++k) {
      const double h_m = h(rng), off = offset(rng);
      const std::int64_t counts = encoder_counts_from_height(h_m, a, off);
      EXPECT_LE(std::abs(slider_height_from_counts(counts, a, off) - h_m), 0.5 * metres_per_count(a) * (1 + 1e-9));
      // An exact count reads back as itself.
      EXPECT_EQ(encoder_counts_from_height(slider_height_from_counts(counts, a, off), a, off), counts);
    }
  }
}

TEST(Actuator, TorqueIsForceTimesLeadOverTwoPiEta) {
  const ActuatorParameters<double> a = screw(0.005, 0.9, 131072);
  // Huang 2025 eq. (56): τ = F P / (2π η); the work of one revolution is F P = 2π τ η.
  EXPECT_NEAR(motor_torque_from_force(a, 100.0), 100.0 * 0.005 / (2 * std::numbers::pi * 0.9), 1e-15);
  EXPECT_NEAR(2 * std::numbers::pi * motor_torque_from_force(a, 37.0) * a.efficiency, 37.0 * a.screw_lead_m, 1e-14);
  EXPECT_NEAR(force_from_motor_torque(a, motor_torque_from_force(a, 37.0)), 37.0, 1e-12);
  EXPECT_DOUBLE_EQ(torque_per_force_m(a) * 37.0, motor_torque_from_force(a, 37.0));
}

TEST(Actuator, PermilleIsOfTheRatedTorque) {
  const ActuatorParameters<double> a = screw(0.005, 0.9, 131072);
  EXPECT_DOUBLE_EQ(torque_permille_from_torque(a, a.rated_torque_Nm), 1000.0);
  EXPECT_NEAR(torque_from_permille(a, torque_permille_from_torque(a, 0.4321)), 0.4321, 1e-15);
}

TEST(Actuator, ReflectedRotorMassIsTheRotorsKineticEnergyPerSliderSpeed) {
  // ½ J θ̇² = ½ m_r ḣ² with θ̇ = 2π ḣ / P (Wang 2016 eq. (21)).
  const ActuatorParameters<double> a = screw(0.004, 0.9, 131072);
  const double hd = 0.3, theta_d = 2 * std::numbers::pi * hd / a.screw_lead_m;
  EXPECT_NEAR(0.5 * reflected_rotor_mass_kg(a) * hd * hd, 0.5 * a.rotor_inertia_kgm2 * theta_d * theta_d, 1e-12);
}

TEST(Actuator, BranchSignIsPlusOneAbove) {
  EXPECT_EQ(branch_sign<double>(SliderBranch::kAbove), 1.0);
  EXPECT_EQ(branch_sign<double>(SliderBranch::kBelow), -1.0);
}

TEST(Actuator, CastKeepsEveryField) {
  const ActuatorParameters<double> a = screw(0.005, 0.9, 131072);
  const ActuatorParameters<float> f = a.cast<float>();
  EXPECT_FLOAT_EQ(f.screw_lead_m, 0.005f);
  EXPECT_FLOAT_EQ(f.efficiency, 0.9f);
  EXPECT_FLOAT_EQ(f.rated_torque_Nm, 1.27f);
  EXPECT_FLOAT_EQ(f.encoder_counts_per_rev, 131072.0f);
  Limits<double> lim;
  lim.slider_min_m = -0.2;
  lim.force_max_N = 500;
  EXPECT_FLOAT_EQ(lim.cast<float>().slider_min_m, -0.2f);
  EXPECT_FLOAT_EQ(lim.cast<float>().force_max_N, 500.0f);
}

}  // namespace
}  // namespace pkm
