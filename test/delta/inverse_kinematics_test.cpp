// Inverse kinematics of the linear delta: Minh 2020 eq. (4) holds in the paper's
// own form (d = −h), the configured branch is taken, joint points are where
// the model says, and bad input is reported.
#include "pkm/delta/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "delta_fixtures.hpp"

namespace pkm::delta {
namespace {

// Minh 2020 eq. (4) exactly as printed: fᵢ = l² − (cos αᵢ (R−r) − x)² − (sin αᵢ (R−r) − y)² − (dᵢ + z)².
double paper_constraint(const Parameters<double>& par, int i, const Vec3<double>& p, double d) {
  const double a = par.column_azimuth_rad[i];
  const double rr = par.base_radius_m - par.platform_radius_m;
  const double l = par.rod_length_m;
  return l * l - std::pow(std::cos(a) * rr - p[0], 2) - std::pow(std::sin(a) * rr - p[1], 2) -
         std::pow(d + p[2], 2);
}

TEST(DeltaInverseKinematics, SatisfiesPaperConstraintOnBothBranches) {
  std::mt19937_64 rng(2020);
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Parameters<double> par = test::minh2020_parameters(branch);
    const Model<double> model(par);
    const double s = branch == SliderBranch::kAbove ? 1.0 : -1.0;
    for (double z : test::kHeights_m) {
      for (int k = 0; k < test::test_volume(100); ++k) {
        const Vec3<double> p = test::random_position(rng, z);
        Configuration<double> c;
        ASSERT_EQ(compute_inverse_kinematics(model, p, c), KinematicsStatus::kOk);
        EXPECT_EQ(c.p_WP, p);
        for (int i = 0; i < 3; ++i) {
          // d = −h in the paper's sign.
          EXPECT_NEAR(paper_constraint(par, i, p, -c.h_m[i]), 0.0, 1e-15);
          EXPECT_NEAR(c.n_BD_W[i].norm(), par.rod_length_m, 1e-15);
          // Branch: sliders above ⇒ leg points down from slider to platform.
          EXPECT_LT(s * c.n_BD_W[i][2], 0.0);
          EXPECT_GT(s * (c.h_m[i] - p[2]), 0.0);
          // Joint points: B on the column at radius R, D on the platform at radius r.
          const double a = par.column_azimuth_rad[i];
          EXPECT_NEAR(c.p_WB[i][0], par.base_radius_m * std::cos(a), 1e-16);
          EXPECT_NEAR(c.p_WB[i][1], par.base_radius_m * std::sin(a), 1e-16);
          EXPECT_EQ(c.p_WB[i][2], c.h_m[i]);
          EXPECT_NEAR((c.p_WD[i] - p).norm(), par.platform_radius_m, 1e-16);
          EXPECT_NEAR((c.p_WD[i] - p).normalized().dot(model.column_direction(i)), 1.0, 1e-15);
          // Leg angle from the column: cos = |n_z| / l.
          EXPECT_NEAR(std::cos(c.leg_angle_rad[i]), std::abs(c.n_BD_W[i][2]) / par.rod_length_m,
                      1e-14);
        }
      }
    }
  }
}

TEST(DeltaInverseKinematics, CentredPlatformHasEqualHeights) {
  const Parameters<double> par = test::minh2020_parameters();
  const Model<double> model(par);
  Configuration<double> c;
  const double z = -0.2;
  ASSERT_EQ(compute_inverse_kinematics(model, Vec3<double>(0, 0, z), c), KinematicsStatus::kOk);
  const double rr = par.base_radius_m - par.platform_radius_m;
  const double expected = z + std::sqrt(par.rod_length_m * par.rod_length_m - rr * rr);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.h_m[i], expected, 1e-16);
}

TEST(DeltaInverseKinematics, UnreachableReportsRodTooShort) {
  const Model<double> model(test::minh2020_parameters());
  Configuration<double> c;
  // Leg 2 (azimuth 120°) sphere centre at (−0.0655, 0.1134); 0.4 m away is out of reach.
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>(0.3, -0.2, -0.2), c),
            KinematicsStatus::kRodTooShort);
  // Exactly at reach (ρ = l for leg 1): the leg would be horizontal — reported unreachable.
  const double l = model.parameters().rod_length_m;
  const double cx = model.leg_offset(0)[0];
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>(cx - l, 0, -0.2), c),
            KinematicsStatus::kRodTooShort);
  // Just inside reach it solves.
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>(cx - l + 1e-6, 0, -0.2), c),
            KinematicsStatus::kOk);
}

TEST(DeltaInverseKinematics, NonFiniteInputLeavesConfigurationUntouched) {
  const Model<double> model(test::minh2020_parameters());
  Configuration<double> c;
  ASSERT_EQ(compute_inverse_kinematics(model, Vec3<double>(0.01, 0.02, -0.2), c),
            KinematicsStatus::kOk);
  const Configuration<double> before = c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec3<double>& bad : {Vec3<double>(nan, 0, -0.2), Vec3<double>(0, nan, -0.2),
                                  Vec3<double>(0, 0, nan), Vec3<double>(0, 0, inf)}) {
    EXPECT_EQ(compute_inverse_kinematics(model, bad, c), KinematicsStatus::kNonFiniteInput);
    EXPECT_EQ(c.p_WP, before.p_WP);
    EXPECT_EQ(c.h_m, before.h_m);
  }
}

}  // namespace
}  // namespace pkm::delta
