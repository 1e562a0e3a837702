// Tests for include/pkm/prs3/inverse_kinematics.hpp.
#include "pkm/prs3/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "prs3_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

TEST(InverseKinematics, MatchesReferenceTableK1) {
  const Model<double> model(test::huang2025_reference_parameters());
  const test::CsvTable k1 = test::read_test_csv("K1.csv");
  double worst = 0;
  for (std::size_t n = 0; n < k1.rows.size(); ++n) {
    Configuration<double> c;
    const Vec3<double> q(k1.at(n, "z"), k1.at(n, "alpha"), k1.at(n, "beta"));
    ASSERT_EQ(compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
    worst = std::max({worst, std::abs(c.h_m[0] - k1.at(n, "h1")), std::abs(c.h_m[1] - k1.at(n, "h2")),
                      std::abs(c.h_m[2] - k1.at(n, "h3")), std::abs(c.x_m - k1.at(n, "x")),
                      std::abs(c.y_m - k1.at(n, "y")), std::abs(c.gamma_rad - k1.at(n, "gamma"))});
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(InverseKinematics, HomePoseOfReferenceRobot) {
  const Model<double> model(test::huang2025_reference_parameters());
  Configuration<double> c;
  ASSERT_EQ(compute_inverse_kinematics(model, Vec3<double>::Zero().eval(), c), KinematicsStatus::kOk);
  // Level platform: every slider at √(l² − (R − r)²) above it (Huang 2025 eq. (9)).
  const double expected = std::sqrt(0.3 * 0.3 - 0.16 * 0.16);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.h_m[i], expected, 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(compute_rod_angles(model, c)[i], std::asin(0.16 / 0.3), 1e-15);
}

TEST(InverseKinematics, ClosesEveryLoopOnRandomRobots) {
  std::mt19937_64 rng(42);
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 30; ++robot) {
      const Model<double> model(test::random_parameters(rng, irregular));
      const Parameters<double>& p = model.parameters();
      for (int pose = 0; pose < 20; ++pose) {
        const Vec3<double> q = test::random_pose(rng);
        Configuration<double> c;
        ASSERT_EQ(compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(c.d_AB_W[i].norm(), p.rod_length_m, 1e-14);              // rod length
          EXPECT_NEAR(model.hinge_axis(i).dot(c.d_AB_W[i]), 0.0, 1e-14);        // rod in its plane
          EXPECT_NEAR((c.p_WB[i] - c.p_WP - c.R_WP * model.platform_joint(i)).norm(), 0.0, 1e-15);
          // Branch: the slider is above (below) its platform joint.
          EXPECT_GT(model.branch_sign() * (c.h_m[i] - c.p_WB[i][2]), 0.0);
          EXPECT_NEAR(std::abs(std::sin(compute_rod_angles(model, c)[i])) * p.rod_length_m,
                      std::abs(model.column_direction(i).dot(c.d_AB_W[i])), 1e-14);
        }
      }
    }
  }
}

TEST(InverseKinematics, BranchesMirrorAboutThePlatformJoint) {
  Parameters<double> above = test::huang2025_reference_parameters();
  Parameters<double> below = above;
  below.slider_branch = SliderBranch::kBelow;
  const Model<double> ma(above), mb(below);
  Configuration<double> ca, cb;
  const Vec3<double> q(0.01, 0.1, -0.05);
  ASSERT_EQ(compute_inverse_kinematics(ma, q, ca), KinematicsStatus::kOk);
  ASSERT_EQ(compute_inverse_kinematics(mb, q, cb), KinematicsStatus::kOk);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ca.h_m[i] + cb.h_m[i], 2 * ca.p_WB[i][2], 1e-15);
    EXPECT_NEAR(compute_rod_angles(ma, ca)[i], compute_rod_angles(mb, cb)[i], 1e-15);
  }
}

TEST(InverseKinematics, ReportsUnreachableAndNonFinitePoses) {
  Parameters<double> p = test::huang2025_reference_parameters();
  p.rod_length_m = 0.17;  // just longer than R − r = 0.16
  const Model<double> model(p);
  Configuration<double> c;
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>::Zero().eval(), c), KinematicsStatus::kOk);
  // Tilting pulls the joints toward the axis, out of the short rods' reach.
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>(0, 0.5, 0), c), KinematicsStatus::kRodTooShort);
  c.h_m.setConstant(7.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>(nan, 0, 0), c), KinematicsStatus::kNonFiniteInput);
  EXPECT_EQ(c.h_m[0], 7.0);  // untouched
  EXPECT_EQ(compute_inverse_kinematics(model, Vec3<double>(0, 0, INFINITY), c),
            KinematicsStatus::kNonFiniteInput);
}

}  // namespace
}  // namespace pkm::prs3
