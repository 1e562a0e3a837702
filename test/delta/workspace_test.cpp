// Workspace checks of the linear delta: each reason is reported for an input
// built to trigger it, with the right leg and value, and the reported rcond
// agrees with an independent eigenvalue computation.
#include "pkm/delta/workspace.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <random>

#include "delta_fixtures.hpp"

namespace pkm::delta {
namespace {

TEST(DeltaWorkspace, ReachableWorkspaceAndIndependentRcond) {
  const Model<double> model(test::minh2020_parameters());
  std::mt19937_64 rng(1);
  Configuration<double> c;
  VelocityKinematics<double> v;
  for (double z : test::kHeights_m) {
    for (int k = 0; k < test::test_volume(50); ++k) {
      const Vec3<double> p = test::random_position(rng, z);
      const WorkspaceCheck w = check_position(model, p, c, v);
      ASSERT_TRUE(w.reachable()) << to_string(w.reason) << " at " << p.transpose();
      // rcond = sqrt(λ_min / λ_max) of J_h_pᵀ J_h_p.
      const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(v.J_h_p.transpose() * v.J_h_p);
      EXPECT_NEAR(w.jacobian_rcond, std::sqrt(eig.eigenvalues()[0] / eig.eigenvalues()[2]), 1e-12);
      EXPECT_GT(w.jacobian_rcond, 0.0);
      EXPECT_LE(w.jacobian_rcond, 1.0);
    }
  }
  // Centred platform: by the 3-fold symmetry JᵀJ = diag(a, a, 3) with
  // a = (3/2) tan²(leg angle), so rcond = min(√(a/3), √(3/a)).
  const WorkspaceCheck centre = check_position(model, Vec3<double>(0, 0, -0.2), c, v);
  ASSERT_TRUE(centre.reachable());
  const double tan2 = std::pow(std::tan(c.leg_angle_rad[0]), 2);
  const double a = 1.5 * tan2;
  EXPECT_NEAR(centre.jacobian_rcond, std::min(std::sqrt(a / 3), std::sqrt(3 / a)), 1e-14);
}

TEST(DeltaWorkspace, EachReasonIsReported) {
  Parameters<double> par = test::minh2020_parameters();
  Configuration<double> c;
  VelocityKinematics<double> v;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  {
    const Model<double> model(par);
    EXPECT_EQ(check_position(model, Vec3<double>(nan, 0, 0), c, v).reason, Reachability::kNonFinite);
    // 0.3 m from leg 1's sphere centre (0.131, 0) along −x: only leg 1 is out of reach.
    const WorkspaceCheck far = check_position(model, Vec3<double>(0.131 - 0.3, 0, -0.2), c, v);
    EXPECT_EQ(far.reason, Reachability::kRodTooShort);
    EXPECT_EQ(far.leg, 0);
    EXPECT_NEAR(far.value, 0.3, 1e-15);
    EXPECT_EQ(far.limit, par.rod_length_m);
    // Leg 1 within 1e-7 l of horizontal: actuation singular.
    const double l = par.rod_length_m;
    const Vec3<double> p_sing(0.131 - std::sqrt(l * l - std::pow(1e-7 * l, 2)), 0, -0.2);
    const WorkspaceCheck sing = check_position(model, p_sing, c, v);
    EXPECT_EQ(sing.reason, Reachability::kActuationSingular);
    EXPECT_EQ(sing.leg, 0);
  }
  const Vec3<double> p(0.03, -0.02, -0.2);
  Configuration<double> ref;
  ASSERT_EQ(compute_inverse_kinematics(Model<double>(par), p, ref), KinematicsStatus::kOk);
  const int highest = static_cast<int>(std::max_element(ref.h_m.begin(), ref.h_m.end()) - ref.h_m.begin());
  const int lowest = static_cast<int>(std::min_element(ref.h_m.begin(), ref.h_m.end()) - ref.h_m.begin());
  {
    Parameters<double> q = par;
    q.limits.slider_max_m = ref.h_m[highest] - 1e-6;
    const WorkspaceCheck w = check_position(Model<double>(q), p, c, v);
    EXPECT_EQ(w.reason, Reachability::kSliderAboveStroke);
    EXPECT_EQ(w.leg, highest);
    EXPECT_EQ(w.value, ref.h_m[highest]);
  }
  {
    Parameters<double> q = par;
    q.limits.slider_min_m = ref.h_m[lowest] + 1e-6;
    const WorkspaceCheck w = check_position(Model<double>(q), p, c, v);
    EXPECT_EQ(w.reason, Reachability::kSliderBelowStroke);
    EXPECT_EQ(w.leg, lowest);
  }
  {
    Parameters<double> q = par;
    const double largest = ref.leg_angle_rad.maxCoeff();
    q.limits.rod_angle_max_rad = largest - 1e-9;
    const WorkspaceCheck w = check_position(Model<double>(q), p, c, v);
    EXPECT_EQ(w.reason, Reachability::kLegAngleLimit);
    EXPECT_EQ(w.value, largest);
    q.limits.rod_angle_max_rad = largest + 1e-9;
    EXPECT_TRUE(check_position(Model<double>(q), p, c, v).reachable());
  }
  {
    Parameters<double> q = par;
    q.limits.min_jacobian_rcond = 0.999999;
    const WorkspaceCheck w = check_position(Model<double>(q), p, c, v);
    EXPECT_EQ(w.reason, Reachability::kIllConditioned);
    EXPECT_EQ(w.value, w.jacobian_rcond);
    EXPECT_LT(w.jacobian_rcond, 0.999999);
  }
}

}  // namespace
}  // namespace pkm::delta
