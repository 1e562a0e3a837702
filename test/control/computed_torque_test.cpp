// Tests for include/pkm/control/computed_torque.hpp.
#include "pkm/control/computed_torque.hpp"

#include <gtest/gtest.h>

#include <random>

#include "closed_loop_fixture.hpp"

namespace pkm::control {
namespace {

TEST(ComputedTorque, HurwitzCheckOfMinh2020Equation37) {
  ComputedTorqueGains g;  // Minh 2020 §5 PD: kp 2500, kd 150
  EXPECT_FALSE(check_hurwitz(g).has_value());
  g.ki = Vec3<double>::Constant(250);  // Minh 2020 §5 PID
  EXPECT_FALSE(check_hurwitz(g).has_value());
  g.ki[1] = 2500 * 150 + 1;  // kd kp < ki
  ASSERT_TRUE(check_hurwitz(g).has_value());
  EXPECT_NE(check_hurwitz(g)->find("axis 2"), std::string::npos);
  g = ComputedTorqueGains{};
  g.kd[0] = 0;
  EXPECT_TRUE(check_hurwitz(g).has_value());
}

TEST(ComputedTorque, JointSpaceAccelerationIsRealisedExactly) {
  std::mt19937_64 rng(12);
  for (int robot = 0; robot < 10; ++robot) {
    const prs3::Model<double> model(test::random_parameters(rng));
    prs3::DynamicsData<double> data;
    const Vec3<double> q = test::random_pose(rng), qd(0.05, 0.2, -0.1), v(0.3, -0.2, 0.5);
    ASSERT_EQ(prs3::compute_dynamics_terms(model, q, qd, data), KinematicsStatus::kOk);
    const Vec3<double> F = prs3_joint_space_forces(data, v);
    Vec3<double> qdd;
    ASSERT_EQ(prs3::compute_forward_dynamics(model, q, qd, F, prs3::PlatformWrench<double>{}, data, qdd),
              KinematicsStatus::kOk);
    const Vec3<double> hdd = data.vel.J_h_q * qdd + data.rates.hdd_bias;
    EXPECT_LE((hdd - v).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(ComputedTorque, ErrorFollowsTheDesignedLinearDynamics) {
  // With the exact model, e(t) of each slider obeys ë + k_D ė + k_P e = 0:
  // compare with the closed-form critically-damped response from e(0) = e0, ė(0) = 0.
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  ComputedTorqueGains g;
  g.kp = Vec3<double>::Constant(400);
  g.kd = Vec3<double>::Constant(40);  // ω = 20 rad/s, ζ = 1
  JointSpaceOuterLoop outer(g);
  prs3::Configuration<double> home;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<double>::Zero().eval(), home), KinematicsStatus::kOk);
  const Vec3<double> h_ref = home.h_m;
  test::PlantState x;
  x.q << 0.002, 0.01, -0.01;
  prs3::Configuration<double> c0;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, x.q, c0), KinematicsStatus::kOk);
  const Vec3<double> e0 = c0.h_m - h_ref;
  const double dt = 1e-4;
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    x = test::rk4_step(model, x, k * dt, dt, [&](const prs3::DynamicsData<double>& data, double) {
      const Vec3<double> e = data.config.h_m - h_ref, ed = data.rates.hd;
      const Vec3<double> v = -g.kd.cwiseProduct(ed) - g.kp.cwiseProduct(e);
      return prs3_joint_space_forces(data, v);
    });
    const double t = (k + 1) * dt, w = 20.0;
    prs3::Configuration<double> c;
    ASSERT_EQ(prs3::compute_inverse_kinematics(model, x.q, c), KinematicsStatus::kOk);
    const Vec3<double> expected = e0 * (1 + w * t) * std::exp(-w * t);
    worst = std::max(worst, (c.h_m - h_ref - expected).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-9);
  (void)outer;
}

TEST(ComputedTorque, OuterLoopIntegralIsBounded) {
  ComputedTorqueGains g;
  g.ki = Vec3<double>::Constant(250);
  g.integral_limit_m_s = 0.5;
  JointSpaceOuterLoop outer(g);
  Vec3<double> v;
  for (int k = 0; k < 10000; ++k) {
    v = outer.update(Vec3<double>::Constant(0.01), Vec3<double>::Zero(), Vec3<double>::Zero(), Vec3<double>::Zero(),
                     Vec3<double>::Zero(), 1e-3);
  }
  // v = −kp e − bounded integral
  EXPECT_NEAR(v[0], -2500 * 0.01 - 0.5, 1e-9);
}

}  // namespace
}  // namespace pkm::control
