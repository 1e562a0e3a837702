// Standard parameters and log-Cholesky: round trips against the model fields.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "ident_fixtures.hpp"
#include "pkm/ident/inertial_parameters.hpp"

namespace pkm::ident {
namespace {

TEST(InertialParameters, StandardRoundTripThroughModelFields) {
  const prs3::Parameters<double> p = test::truth_robot("huang2025");
  const auto pi = standard_parameters(p);
  prs3::Parameters<double> q = p;
  q.platform = {};
  q.rod = {};
  apply_standard_parameters(pi.data(), q);
  EXPECT_NEAR(q.platform.mass_kg, p.platform.mass_kg, 1e-14);
  EXPECT_LT((q.platform.com_B_m - p.platform.com_B_m).norm(), 1e-15);
  EXPECT_LT((q.platform.inertia_com_B - p.platform.inertia_com_B).norm(), 1e-15);
  EXPECT_NEAR(q.rod.com_from_slider_m, p.rod.com_from_slider_m, 1e-15);
  EXPECT_LT((q.rod.inertia_com_L - p.rod.inertia_com_L).norm(), 1e-15);
  EXPECT_NEAR(q.actuator.rotor_inertia_kgm2, p.actuator.rotor_inertia_kgm2, 1e-20);
}

TEST(InertialParameters, LogCholeskyRoundTripAndConsistency) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (int n = 0; n < 200; ++n) {
    double theta[10], pi[10], back[10];
    for (double& t : theta) t = 0.5 * g(rng);
    standard_from_log_cholesky(theta, pi);
    // Every θ is physically consistent: J ≻ 0 (independent check by eigenvalues).
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(pseudo_inertia(pi));
    EXPECT_GT(eig.eigenvalues()[0], 0);
    // And the rotational inertia about the COM satisfies the triangle inequality.
    double m;
    Vec3<double> c;
    Mat3<double> Ic;
    body_from_standard(pi, m, c, Ic);
    const Eigen::SelfAdjointEigenSolver<Mat3<double>> e3(Ic);
    const Vec3<double> l = e3.eigenvalues();
    EXPECT_LE(l[2], l[0] + l[1] + 1e-12);
    ASSERT_TRUE(log_cholesky_from_standard(pi, back));
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(back[k], theta[k], 1e-9) << k;
  }
  // Not positive definite: rejected.
  double bad[10] = {1, 0, 0, 0, -1, 1, 1, 0, 0, 0};
  double out[10];
  EXPECT_FALSE(log_cholesky_from_standard(bad, out));
}

}  // namespace
}  // namespace pkm::ident
