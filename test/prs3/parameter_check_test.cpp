// Tests for include/pkm/prs3/parameter_check.hpp: every inconsistency is
// named by its robot-file key.
#include "pkm/prs3/parameter_check.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "prs3_fixtures.hpp"

namespace pkm {
namespace {

void expect_problem(const prs3::Parameters<double>& p, const std::string& key, const std::string& fragment) {
  const auto problem = check_parameters(p);
  ASSERT_TRUE(problem.has_value()) << "expected a problem with " << key;
  EXPECT_EQ(problem->key, key);
  EXPECT_NE(problem->reason.find(fragment), std::string::npos) << problem->reason;
}

TEST(ParameterCheck, ReferenceRobotIsConsistent) {
  EXPECT_FALSE(check_parameters(test::huang2025_reference_parameters()).has_value());
}

TEST(ParameterCheck, EachInconsistencyNamesItsKey) {
  const prs3::Parameters<double> good = test::huang2025_reference_parameters();
  auto p = good;
  p.rod_length_m = 0.15;  // |R − r| = 0.16
  expect_problem(p, "rod_length", "not longer than |R − r|");
  p = good;
  p.platform.mass_kg = -1;
  expect_problem(p, "platform.mass", "> 0");
  p = good;
  p.rod.mass_kg = -0.1;
  expect_problem(p, "rod.mass", "≥ 0");
  p = good;
  p.slider_mass_kg = -0.1;
  expect_problem(p, "slider.mass", "≥ 0");
  p = good;
  p.platform.inertia_com_B(2, 2) = -0.01;
  expect_problem(p, "platform.inertia", "positive semi-definite");
  p = good;
  p.platform.inertia_com_B = Vec3<double>(0.01, 0.01, 0.05).asDiagonal();
  expect_problem(p, "platform.inertia", "triangle");
  p = good;
  p.rod.inertia_com_L(0, 1) = 0.001;  // not symmetric
  expect_problem(p, "rod.inertia", "symmetric");
  p = good;
  p.base_radius_m = 0;
  expect_problem(p, "base_radius", "> 0");
  p = good;
  p.column_azimuth_rad[2] = p.column_azimuth_rad[1];
  expect_problem(p, "column_azimuths_deg", "coincide");
  p = good;
  p.rod.com_from_slider_m = 0.5;
  expect_problem(p, "rod.com_from_slider", "on the rod");
  p = good;
  p.actuator.efficiency = 1.2;
  expect_problem(p, "actuator.efficiency", "(0, 1]");
  p = good;
  p.limits.slider_min_m = 1;
  p.limits.slider_max_m = 0;
  expect_problem(p, "limits.slider_min", "below slider_max");
}

// check_same_geometry: inertial, payload, friction and drive-force parameters
// may differ; each geometric or drive-unit difference is named by its key.
TEST(SameGeometry, InertiaPayloadAndFrictionMayDifferGeometryMayNot) {
  const prs3::Parameters<double> good = test::huang2025_reference_parameters();
  prs3::Parameters<double> p = good;
  p.platform.mass_kg *= 1.3;
  p.payload.mass_kg = 1.245;
  p.actuator.rotor_inertia_kgm2 *= 2;
  p.actuator.efficiency = 0.8;
  p.friction.prismatic.law = FrictionLaw::kCoulombViscousStatic;
  EXPECT_FALSE(check_same_geometry(good, p).has_value());
  auto expect_differs = [&](const prs3::Parameters<double>& q, const std::string& key) {
    const auto problem = check_same_geometry(good, q);
    ASSERT_TRUE(problem.has_value()) << key;
    EXPECT_EQ(problem->key, key);
    EXPECT_NE(problem->reason.find("against"), std::string::npos) << problem->reason;
  };
  p = good;
  p.rod_length_m *= 1.01;
  expect_differs(p, "rod_length");
  p = good;
  p.base_radius_m += 1e-3;
  expect_differs(p, "base_radius");
  p = good;
  p.platform_radius_m += 1e-3;
  expect_differs(p, "platform_radius");
  p = good;
  p.column_azimuth_rad[1] += 0.01;
  expect_differs(p, "column_azimuths_deg");
  p = good;
  p.platform_joint_azimuth_rad[2] += 0.01;
  expect_differs(p, "platform_joint_azimuths_deg");
  p = good;
  p.slider_branch = p.slider_branch == prs3::SliderBranch::kAbove ? prs3::SliderBranch::kBelow : prs3::SliderBranch::kAbove;
  expect_differs(p, "slider_branch");
  p = good;
  p.actuator.screw_lead_m *= 2;
  expect_differs(p, "actuator.screw_lead");
  p = good;
  p.actuator.encoder_counts_per_rev *= 2;
  expect_differs(p, "actuator.encoder_counts_per_rev");
  p = good;
  p.column_azimuth_rad[0] += 2 * std::numbers::pi;  // the same column
  EXPECT_FALSE(check_same_geometry(good, p).has_value());
}

}  // namespace
}  // namespace pkm
