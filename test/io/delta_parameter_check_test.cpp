// Tests for include/pkm/delta/parameter_check.hpp: the Minh 2020 delta passes,
// and each inconsistency is reported under its robot-file key.
#include "pkm/delta/parameter_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace pkm {
namespace {

delta::Parameters<double> minh2020() {
  delta::Parameters<double> p;
  p.base_radius_m = 0.16;
  p.platform_radius_m = 0.029;
  p.rod_length_m = 0.242;
  p.platform_mass_kg = 0.2;
  p.slider_mass_kg = 0.12;
  p.leg_mass_kg = 0.3;
  const double bar = 0.3 * 0.242 * 0.242 / 12;
  p.leg_inertia_com_L = Vec3<double>(0, bar, bar).asDiagonal();
  return p;
}

void expect_problem(const delta::Parameters<double>& p, const std::string& key, const std::string& fragment) {
  const auto problem = check_parameters(p);
  ASSERT_TRUE(problem.has_value()) << "expected a problem with " << key;
  EXPECT_EQ(problem->key, key);
  EXPECT_NE(problem->reason.find(fragment), std::string::npos) << problem->reason;
}

TEST(DeltaParameterCheck, Minh2020IsConsistent) { EXPECT_FALSE(check_parameters(minh2020()).has_value()); }

TEST(DeltaParameterCheck, EachInconsistencyNamesItsKey) {
  const delta::Parameters<double> good = minh2020();
  auto p = good;
  p.base_radius_m = 0;
  expect_problem(p, "base_radius", "> 0");
  p = good;
  p.platform_radius_m = -0.01;
  expect_problem(p, "platform_radius", "≥ 0");
  p = good;
  p.rod_length_m = 0.131;  // |R − r| = 0.131
  expect_problem(p, "rod_length", "not longer than |R − r|");
  p = good;
  p.column_azimuth_rad[2] = p.column_azimuth_rad[0] + 2 * std::numbers::pi;
  expect_problem(p, "column_azimuths_deg", "columns 1 and 3 coincide");
  p = good;
  p.gravity_W.x() = NAN;
  expect_problem(p, "gravity", "not finite");
  p = good;
  p.platform_mass_kg = 0;
  expect_problem(p, "platform.mass", "> 0 kg");
  p = good;
  p.payload_mass_kg = -1;
  expect_problem(p, "payload.mass", "≥ 0 kg");
  p = good;
  p.slider_mass_kg = -0.1;
  expect_problem(p, "slider.mass", "≥ 0 kg");
  p = good;
  p.leg_mass_kg = -0.3;
  expect_problem(p, "rod.mass", "≥ 0 kg");
  p = good;
  p.leg_inertia_com_L(1, 1) = -1e-3;
  expect_problem(p, "rod.inertia", "not positive semi-definite");
  p = good;
  p.leg_inertia_com_L(0, 0) = 1;  // 1 > 2·0.0014641: no rigid body has these moments
  expect_problem(p, "rod.inertia", "triangle inequality");
  p = good;
  p.actuator.efficiency = 1.2;
  expect_problem(p, "actuator.efficiency", "(0, 1]");
  p = good;
  p.limits.slider_min_m = 1;
  p.limits.slider_max_m = 0;
  expect_problem(p, "limits.slider_min", "must be below slider_max");
  p = good;
  p.limits.rod_angle_max_rad = 2;
  expect_problem(p, "limits.rod_angle_max_deg", "(0, 90]");
}

}  // namespace
}  // namespace pkm
