// Tests for include/pkm/control/feedback_linearization.hpp: Huang 2025's
// decoupling inputs (Fig. 6–9) produce independent double integrators.
#include "pkm/control/feedback_linearization.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "closed_loop_fixture.hpp"

namespace pkm::control {
namespace {

TEST(FeedbackLinearization, CommandedAccelerationIsRealisedExactly) {
  std::mt19937_64 rng(3);
  for (int robot = 0; robot < 10; ++robot) {
    const prs3::Model<double> model(test::random_parameters(rng));
    prs3::DynamicsData<double> data;
    const Vec3<double> q = test::random_pose(rng), qd(0.1, -0.2, 0.3), v(1.0, 0.5, -0.7);
    ASSERT_EQ(prs3::compute_dynamics_terms(model, q, qd, data), KinematicsStatus::kOk);
    const Vec3<double> F = feedback_linearizing_forces(data, v);
    Vec3<double> qdd;
    ASSERT_EQ(prs3::compute_forward_dynamics(model, q, qd, F, prs3::PlatformWrench<double>{}, data, qdd),
              KinematicsStatus::kOk);
    EXPECT_LE((qdd - v).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(FeedbackLinearization, DecouplingInputsOfHuang2025MoveOnlyTheirOwnAxis) {
  // Huang 2025 §3.3: v = [1,0,0], [0,π/180,0], [0,0,π/180], [2,π/360,π/180] from rest at the home pose.
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  const double d = std::numbers::pi / 180;
  const Vec3<double> inputs[] = {{1, 0, 0}, {0, d, 0}, {0, 0, d}, {2, d / 2, d}};
  for (const Vec3<double>& v : inputs) {
    test::PlantState x;
    const double dt = 1e-3, T = 0.5;
    for (double t = 0; t < T - 1e-12; t += dt) {
      x = test::rk4_step(model, x, t, dt, [&](const prs3::DynamicsData<double>& data, double) {
        return feedback_linearizing_forces(data, v);
      });
    }
    // q(T) = ½ v T² on each axis; an axis with zero input does not move.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(x.q[k], 0.5 * v[k] * T * T, 1e-9) << "axis " << k;
      if (v[k] == 0) {
        EXPECT_LE(std::abs(x.q[k]), 1e-9) << "cross-axis motion on axis " << k;
      }
    }
  }
}

}  // namespace
}  // namespace pkm::control
