// Tests for include/pkm/prs3/velocity_kinematics.hpp: every Jacobian against
// central finite differences of inverse kinematics, and ∂h/∂q against the
// reference table.
#include "pkm/prs3/velocity_kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "pkm/prs3/inverse_kinematics.hpp"
#include "prs3_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

Configuration<double> ik(const Model<double>& model, const Vec3<double>& q) {
  Configuration<double> c;
  EXPECT_EQ(compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
  return c;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(VelocityKinematics, SliderJacobianMatchesReferenceK1Jac) {
  const Model<double> model(test::huang2025_reference_parameters());
  const test::CsvTable jac = test::read_test_csv("K1_jac.csv");
  const char* names[3][3] = {{"dh1_dz", "dh1_dalpha", "dh1_dbeta"},
                             {"dh2_dz", "dh2_dalpha", "dh2_dbeta"},
                             {"dh3_dz", "dh3_dalpha", "dh3_dbeta"}};
  double worst = 0;
  for (std::size_t n = 0; n < jac.rows.size(); ++n) {
    const Configuration<double> c = ik(model, Vec3<double>(jac.at(n, "z"), jac.at(n, "alpha"), jac.at(n, "beta")));
    VelocityKinematics<double> v;
    ASSERT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(v.J_h_q(i, k) - jac.at(n, names[i][k])));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(VelocityKinematics, EveryJacobianMatchesCentralFiniteDifferences) {
  std::mt19937_64 rng(99);
  const double eps = 1e-6;
  double worst_h = 0, worst_xi = 0, worst_w = 0, worst_B = 0, worst_rod = 0, worst_theta = 0;
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 20; ++robot) {
      const Model<double> model(test::random_parameters(rng, irregular));
      const RotationChart chart = model.parameters().rotation_chart;
      for (int pose = 0; pose < 10; ++pose) {
        const Vec3<double> q = test::random_pose(rng);
        const Configuration<double> c = ik(model, q);
        VelocityKinematics<double> v;
        ASSERT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);
        Eigen::Matrix3d Jh;
        Eigen::Matrix<double, 6, 3> Jxi;
        Eigen::Matrix3d Jw, Jtheta;
        std::array<Eigen::Matrix3d, 3> JB, Jrod, Jwrod;
        for (int k = 0; k < 3; ++k) {
          Vec3<double> dq = Vec3<double>::Zero();
          dq[k] = eps;
          const Configuration<double> a = ik(model, q + dq), b = ik(model, q - dq);
          Jh.col(k) = (a.h_m - b.h_m) / (2 * eps);
          Vec6<double> xa, xb;
          xa << a.x_m, a.y_m, a.q[0], a.q[1], a.q[2], a.gamma_rad;
          xb << b.x_m, b.y_m, b.q[0], b.q[1], b.q[2], b.gamma_rad;
          Jxi.col(k) = (xa - xb) / (2 * eps);
          const Mat3<double> w_hat = (a.R_WP - b.R_WP) / (2 * eps) * c.R_WP.transpose();
          Jw.col(k) << w_hat(2, 1), w_hat(0, 2), w_hat(1, 0);
          for (int i = 0; i < 3; ++i) {
            JB[i].col(k) = (a.p_WB[i] - b.p_WB[i]) / (2 * eps);
            const double s = model.parameters().rod.com_from_slider_m / model.parameters().rod_length_m;
            Jrod[i].col(k) = ((a.p_WA[i] + s * a.d_AB_W[i]) - (b.p_WA[i] + s * b.d_AB_W[i])) / (2 * eps);
            // Rod rotation: ω_L from the change of the rod direction about the fixed hinge.
            const Vec3<double> ea = a.d_AB_W[i].normalized(), eb = b.d_AB_W[i].normalized();
            Jwrod[i].col(k) = c.d_AB_W[i].normalized().cross((ea - eb) / (2 * eps));
            Jtheta(i, k) = (compute_rod_angles(model, a)[i] - compute_rod_angles(model, b)[i]) / (2 * eps);
          }
        }
        worst_h = std::max(worst_h, relative_error(v.J_h_q, Jh));
        worst_xi = std::max(worst_xi, relative_error(v.J_xi_q, Jxi));
        worst_w = std::max(worst_w, relative_error(v.J_V_q.bottomRows<3>(), Jw));
        worst_theta = std::max(worst_theta, relative_error(v.J_theta_q, Jtheta));
        for (int i = 0; i < 3; ++i) {
          worst_B = std::max(worst_B, relative_error(v.J_B_q[i], JB[i]));
          worst_rod = std::max({worst_rod, relative_error(v.J_vrod_q[i], Jrod[i]),
                                relative_error(v.J_wrod_q[i], Jwrod[i])});
        }
        // The platform's linear velocity is ξ̇'s (ẋ, ẏ, ż).
        EXPECT_LE(relative_error(v.J_V_q.topRows<3>(), Jxi.topRows<3>()), 1e-7);
        // Wang 2016 eq. (8): J_a V = ḣ and J_c V = 0 for every q̇.
        EXPECT_LE(relative_error(v.J_a * v.J_V_q, v.J_h_q), 1e-14);
        EXPECT_LE((v.J_c * v.J_V_q).cwiseAbs().maxCoeff(), 1e-14);
        (void)chart;
      }
    }
  }
  EXPECT_LE(worst_h, 1e-7);
  EXPECT_LE(worst_xi, 1e-7);
  EXPECT_LE(worst_w, 1e-7);
  EXPECT_LE(worst_B, 1e-7);
  EXPECT_LE(worst_rod, 1e-7);
  EXPECT_LE(worst_theta, 1e-7);
}

TEST(VelocityKinematics, RodAngularVelocityIsAboutItsHinge) {
  std::mt19937_64 rng(5);
  const Model<double> model(test::random_parameters(rng));
  const Configuration<double> c = ik(model, test::random_pose(rng));
  VelocityKinematics<double> v;
  ASSERT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);
  for (int i = 0; i < 3; ++i) {
    const Vec3<double> t = model.hinge_axis(i);
    // Every column of J_wrod is parallel to tᵢ.
    EXPECT_LE((v.J_wrod_q[i] - t * (t.transpose() * v.J_wrod_q[i])).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(VelocityKinematics, ReportsActuationSingularityWhenARodIsHorizontal) {
  Parameters<double> p = test::huang2025_reference_parameters();
  Model<double> model(p);
  // At the home pose the horizontal distance column → joint is R − r = 0.16 m; a rod
  // barely longer than that lies flat (|d_z|/l ≈ 2e-7).
  p.rod_length_m = 0.16 + 1e-14;
  model = Model<double>(p);
  Configuration<double> c;
  ASSERT_EQ(compute_inverse_kinematics(model, Vec3<double>::Zero().eval(), c), KinematicsStatus::kOk);
  VelocityKinematics<double> v;
  EXPECT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kActuationSingular);
}

}  // namespace
}  // namespace pkm::prs3
