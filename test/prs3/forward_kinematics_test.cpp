// Tests for include/pkm/prs3/forward_kinematics.hpp.
#include "pkm/prs3/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "pkm/prs3/inverse_kinematics.hpp"
#include "prs3_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

TEST(ForwardKinematics, InvertsInverseKinematicsOnReferenceTable) {
  const Model<double> model(test::huang2025_reference_parameters());
  const test::CsvTable k1 = test::read_test_csv("K1.csv");
  double worst = 0;
  int worst_iterations = 0;
  for (std::size_t n = 0; n < k1.rows.size(); ++n) {
    const Vec3<double> h(k1.at(n, "h1"), k1.at(n, "h2"), k1.at(n, "h3"));
    Configuration<double> c;
    Mat3<double> J_h_q;
    const ForwardKinematicsReport rep =
        compute_forward_kinematics(model, h, forward_kinematics_cold_start(model, h), c, J_h_q);
    ASSERT_EQ(rep.status, KinematicsStatus::kOk) << "row " << n;
    EXPECT_TRUE(rep.platform_upright);
    worst_iterations = std::max(worst_iterations, rep.iterations);
    worst = std::max({worst, std::abs(c.q[0] - k1.at(n, "z")), std::abs(c.q[1] - k1.at(n, "alpha")),
                      std::abs(c.q[2] - k1.at(n, "beta")), std::abs(c.x_m - k1.at(n, "x")),
                      std::abs(c.y_m - k1.at(n, "y")), std::abs(c.gamma_rad - k1.at(n, "gamma"))});
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(worst_iterations, 10);  // cold start from a level platform
}

TEST(ForwardKinematics, RoundTripOnRandomRobotsBothChartsAndBranches) {
  std::mt19937_64 rng(1234);
  double worst = 0;
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 30; ++robot) {
      const Model<double> model(test::random_parameters(rng, irregular));
      for (int pose = 0; pose < 20; ++pose) {
        const Vec3<double> q = test::random_pose(rng);
        Configuration<double> truth;
        ASSERT_EQ(compute_inverse_kinematics(model, q, truth), KinematicsStatus::kOk);
        Configuration<double> c;
        Mat3<double> J_h_q;
        const ForwardKinematicsReport rep = compute_forward_kinematics(
            model, truth.h_m, forward_kinematics_cold_start(model, truth.h_m), c, J_h_q);
        ASSERT_EQ(rep.status, KinematicsStatus::kOk);
        EXPECT_LE(rep.residual_m, 1e-14);
        worst = std::max(worst, (c.q - q).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(ForwardKinematics, WarmStartConvergesInFewIterations) {
  const Model<double> model(test::huang2025_reference_parameters());
  // Track a 1 kHz trajectory as a state estimator would: warm start from the last pose.
  Vec3<double> last = Vec3<double>::Zero();
  int worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    const Vec3<double> q(0.02 * std::sin(3.1 * t), 0.2 * std::sin(2.0 * t), 0.2 * std::cos(1.7 * t) - 0.2);
    Configuration<double> truth, c;
    ASSERT_EQ(compute_inverse_kinematics(model, q, truth), KinematicsStatus::kOk);
    Mat3<double> J_h_q;
    const ForwardKinematicsReport rep = compute_forward_kinematics(model, truth.h_m, last, c, J_h_q);
    ASSERT_EQ(rep.status, KinematicsStatus::kOk);
    ASSERT_LE((c.q - q).cwiseAbs().maxCoeff(), 1e-12);
    worst = std::max(worst, rep.iterations);
    last = c.q;
  }
  EXPECT_LE(worst, 3);
}

TEST(ForwardKinematics, ReportsUnreachableSliderHeightsAndNonFiniteInput) {
  const Model<double> model(test::huang2025_reference_parameters());
  Configuration<double> c;
  Mat3<double> J_h_q;
  // Sliders 1 m apart cannot be spanned by 0.3 m rods.
  const Vec3<double> h(0.25, 1.25, 0.25);
  const ForwardKinematicsReport rep = compute_forward_kinematics(model, h, forward_kinematics_cold_start(model, h), c, J_h_q);
  EXPECT_NE(rep.status, KinematicsStatus::kOk);
  EXPECT_GT(rep.residual_m, 1e-3);
  const ForwardKinematicsReport nan_rep =
      compute_forward_kinematics(model, Vec3<double>(NAN, 0.25, 0.25), Vec3<double>::Zero().eval(), c, J_h_q);
  EXPECT_EQ(nan_rep.status, KinematicsStatus::kNonFiniteInput);
}

}  // namespace
}  // namespace pkm::prs3
