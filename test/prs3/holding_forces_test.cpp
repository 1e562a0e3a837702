// Tests for include/pkm/prs3/holding_forces.hpp: the forces that hold the
// 3-PRS at rest are the gradient of its potential energy in the slider
// heights (virtual work, F·δh = δV), computed here by finite differences
// through forward kinematics: an independent route to J_h⁻ᵀ G.
#include "pkm/prs3/holding_forces.hpp"

#include <gtest/gtest.h>

#include <random>

#include "dynamics_fixtures.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::prs3 {
namespace {

static_assert(HoldingForceModel<Model<double>>, "the 3-PRS fills in the shared holding-force interface");

/// V at the pose forward kinematics finds for heights h (warm-started at q_guess).
double potential_at_heights(const Model<double>& model, const Vec3<double>& h, const Vec3<double>& q_guess) {
  Configuration<double> c;
  Mat3<double> J;
  EXPECT_EQ(compute_forward_kinematics(model, h, q_guess, c, J).status, KinematicsStatus::kOk);
  DynamicsData<double> data;
  EXPECT_EQ(compute_dynamics_terms(model, c.q, Vec3<double>(Vec3<double>::Zero()), data), KinematicsStatus::kOk);
  return potential_energy(model, data);
}

TEST(HoldingForces, AreTheGradientOfThePotentialEnergyInTheSliderHeights) {
  std::mt19937_64 rng(2025);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Model<double> model(test::random_dynamic_parameters(rng));
    const Vec3<double> q = test::random_pose(rng, 0.15);
    Configuration<double> c;
    if (compute_inverse_kinematics(model, q, c) != KinematicsStatus::kOk) continue;
    Vec3<double> F;
    ASSERT_EQ(compute_holding_forces(model, c.h_m, F), KinematicsStatus::kOk);
    const double eps = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Vec3<double> hp = c.h_m, hm = c.h_m;
      hp[i] += eps;
      hm[i] -= eps;
      const double dV_dh = (potential_at_heights(model, hp, q) - potential_at_heights(model, hm, q)) / (2 * eps);
      EXPECT_NEAR(F[i], dV_dh, 1e-6 * (1 + F.norm())) << "trial " << trial << " slider " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(HoldingForces, AtHeightsEqualTheForcesAtTheirPose) {
  const Model<double> model(test::huang2025_reference_parameters());
  const Vec3<double> q(0.25, 0.05, -0.08);
  Configuration<double> c;
  ASSERT_EQ(compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
  Vec3<double> F_h, F_q;
  DynamicsData<double> data;
  ASSERT_EQ(compute_holding_forces(model, c.h_m, F_h), KinematicsStatus::kOk);
  ASSERT_EQ(compute_holding_forces_at_pose(model, q, data, F_q), KinematicsStatus::kOk);
  EXPECT_LT((F_h - F_q).norm(), 1e-9 * F_q.norm());
  EXPECT_GT(F_q.sum(), 0.0);  // upward: the platform is held against gravity
}

TEST(HoldingForces, NonFiniteHeightsAreReportedNotPropagated) {
  const Model<double> model(test::huang2025_reference_parameters());
  Vec3<double> F = Vec3<double>::Constant(7);
  EXPECT_EQ(compute_holding_forces(model, Vec3<double>(0.3, NAN, 0.3), F), KinematicsStatus::kNonFiniteInput);
  EXPECT_EQ(F, Vec3<double>::Constant(7));
}

}  // namespace
}  // namespace pkm::prs3
