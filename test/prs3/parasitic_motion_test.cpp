// Tests for include/pkm/prs3/parasitic_motion.hpp: the closed form against a
// Newton solution of the plane constraints, and against the reference data.
#include "pkm/prs3/parasitic_motion.hpp"

#include <gtest/gtest.h>

#include <random>

#include "prs3_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

TEST(ParasiticMotion, ClosedFormMatchesNumericalPlaneSolutionOnRandomRobots) {
  std::mt19937_64 rng(2025);
  double worst = 0;
  for (int robot = 0; robot < 40; ++robot) {
    const Model<double> model(test::random_parameters(rng));
    ASSERT_TRUE(model.equally_spaced());
    for (int pose = 0; pose < 25; ++pose) {
      const Vec3<double> q = test::random_pose(rng, 0.6);
      const ParasiticMotion<double> closed = compute_parasitic_motion_closed_form(model, q[1], q[2]);
      ParasiticMotion<double> numeric;
      ASSERT_EQ(solve_parasitic_motion_numerically(model, q[1], q[2], numeric), KinematicsStatus::kOk);
      worst = std::max({worst, std::abs(closed.x_m - numeric.x_m), std::abs(closed.y_m - numeric.y_m),
                        std::abs(closed.gamma_rad - numeric.gamma_rad)});
    }
  }
  EXPECT_LE(worst, 1e-13);
}

TEST(ParasiticMotion, SatisfiesThePlaneConstraints) {
  std::mt19937_64 rng(3);
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 20; ++robot) {
      const Model<double> model(test::random_parameters(rng, irregular));
      EXPECT_EQ(model.equally_spaced(), !irregular);
      for (int pose = 0; pose < 20; ++pose) {
        const Vec3<double> q = test::random_pose(rng);
        ParasiticMotion<double> pm;
        ASSERT_EQ(compute_parasitic_motion(model, q[1], q[2], pm), KinematicsStatus::kOk);
        const Mat3<double> R = rotation_from_angles(model.parameters().rotation_chart, q[1], q[2], pm.gamma_rad);
        const Vec3<double> p(pm.x_m, pm.y_m, q[0]);
        for (int i = 0; i < 3; ++i) {
          // tᵢ · B_i = 0: the joint lies in the radial plane of its column.
          EXPECT_LE(std::abs(model.hinge_axis(i).dot(p + R * model.platform_joint(i))), 1e-15);
        }
      }
    }
  }
}

TEST(ParasiticMotion, MatchesReferenceTable) {
  const Model<double> model(test::huang2025_reference_parameters());
  const test::CsvTable k1 = test::read_test_csv("K1.csv");
  ASSERT_EQ(k1.rows.size(), 200u);
  for (std::size_t n = 0; n < k1.rows.size(); ++n) {
    const ParasiticMotion<double> pm =
        compute_parasitic_motion_closed_form(model, k1.at(n, "alpha"), k1.at(n, "beta"));
    EXPECT_NEAR(pm.x_m, k1.at(n, "x"), 1e-12) << "row " << n;
    EXPECT_NEAR(pm.y_m, k1.at(n, "y"), 1e-12) << "row " << n;
    EXPECT_NEAR(pm.gamma_rad, k1.at(n, "gamma"), 1e-12) << "row " << n;
  }
}

TEST(ParasiticMotion, HuangPrintedEquationEightAndWangEquationFour) {
  // Huang 2025 eq. (8), zyx, column 1 on +X.
  prs3::Parameters<double> p = test::huang2025_reference_parameters();
  const Model<double> huang(p);
  const double a = 0.21, b = -0.13, r = p.platform_radius_m;
  const ParasiticMotion<double> h = compute_parasitic_motion_closed_form(huang, a, b);
  const double g = std::atan(std::sin(a) * std::sin(b) / (std::cos(a) + std::cos(b)));
  EXPECT_NEAR(h.gamma_rad, g, 1e-15);
  EXPECT_NEAR(h.x_m, 0.5 * r * (std::cos(b) * std::cos(g) - std::cos(a) * std::cos(g) -
                                std::sin(a) * std::sin(b) * std::sin(g)), 1e-15);
  EXPECT_NEAR(h.y_m, -r * std::cos(b) * std::sin(g), 1e-15);
  // Wang 2016 eq. (4), xyz, column 1 on −X (azimuths 180°, 300°, 60°).
  p.rotation_chart = RotationChart::kXyz;
  p.column_azimuth_rad = {std::numbers::pi, 5 * std::numbers::pi / 3, std::numbers::pi / 3};
  p.platform_joint_azimuth_rad = p.column_azimuth_rad;
  const Model<double> wang(p);
  const ParasiticMotion<double> w = compute_parasitic_motion_closed_form(wang, a, b);
  const double gw = std::atan(-std::sin(a) * std::sin(b) / (std::cos(a) + std::cos(b)));
  EXPECT_NEAR(w.gamma_rad, gw, 1e-15);
  EXPECT_NEAR(w.x_m, 0.5 * r * (std::cos(gw) * (std::cos(a) - std::cos(b)) -
                                std::sin(a) * std::sin(b) * std::sin(gw)), 1e-15);
  EXPECT_NEAR(w.y_m, r * (std::sin(a) * std::sin(b) * std::cos(gw) + std::cos(a) * std::sin(gw)), 1e-15);
}

}  // namespace
}  // namespace pkm::prs3
