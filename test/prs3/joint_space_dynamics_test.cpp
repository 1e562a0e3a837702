// Tests for include/pkm/prs3/joint_space_dynamics.hpp.
#include "pkm/prs3/joint_space_dynamics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "dynamics_fixtures.hpp"

namespace pkm::prs3 {
namespace {

TEST(JointSpaceDynamics, SliderInertiaMapsAccelerationChangesToForceChanges) {
  // At fixed (q, q̇) the drive force is affine in q̈: ΔF = M_h Δḧ with Δḧ = J_h Δq̈.
  std::mt19937_64 rng(4);
  for (int robot = 0; robot < 10; ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng));
    const Vec3<double> q = test::random_pose(rng), qd(0.1, 0.3, -0.2);
    const Vec3<double> qdd1(0.5, -1.0, 2.0), qdd2(-1.5, 0.7, 0.3);
    DynamicsData<double> d1, d2;
    Vec3<double> F1, F2;
    ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd1, PlatformWrench<double>{}, d1, F1), KinematicsStatus::kOk);
    ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd2, PlatformWrench<double>{}, d2, F2), KinematicsStatus::kOk);
    const Mat3<double> M_h = slider_space_inertia(d1);
    const Vec3<double> dh = d1.vel.J_h_q * (qdd2 - qdd1);
    EXPECT_LE((M_h * dh - (F2 - F1)).norm(), 1e-10 * (1 + (F2 - F1).norm()));
    EXPECT_LE((M_h - M_h.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M_h.norm());
    const Mat3<double> M_I = motor_side_inertia(model, d1);
    EXPECT_NEAR(M_I(0, 1), M_h(0, 1) * model.parameters().actuator.screw_lead_m / (2 * std::numbers::pi), 1e-15);
    const Vec3<double> ici = inertia_coupling_index(M_I);
    EXPECT_NEAR(ici[0], std::abs(M_I(0, 1)) + std::abs(M_I(0, 2)), 1e-15);
  }
}

TEST(JointSpaceDynamics, RotorInertiaAddsToTheDiagonalOnly) {
  Parameters<double> p = test::huang2025_reference_parameters();
  const Vec3<double> q(0.0, 0.1, 0.2);
  DynamicsData<double> bare, with_rotor;
  ASSERT_EQ(compute_dynamics_terms(Model<double>(p), q, Vec3<double>::Zero().eval(), bare), KinematicsStatus::kOk);
  p.actuator.rotor_inertia_kgm2 = 1e-4;
  const Model<double> model(p);
  ASSERT_EQ(compute_dynamics_terms(model, q, Vec3<double>::Zero().eval(), with_rotor), KinematicsStatus::kOk);
  const Mat3<double> diff = slider_space_inertia(with_rotor) - slider_space_inertia(bare);
  const double reflected = 1e-4 * std::pow(2 * std::numbers::pi / p.actuator.screw_lead_m, 2);
  EXPECT_LE((diff - reflected * Mat3<double>::Identity()).cwiseAbs().maxCoeff(), 1e-9 * reflected);
}

TEST(JointSpaceDynamics, TorqueConversionFollowsHuangEquation56) {
  Parameters<double> p = test::huang2025_reference_parameters();
  p.actuator.screw_lead_m = 0.005;
  p.actuator.efficiency = 0.9;
  const Model<double> model(p);
  EXPECT_NEAR(motor_torque_from_force(model, 100.0), 100.0 * 0.005 / (2 * std::numbers::pi * 0.9), 1e-15);
  EXPECT_NEAR(force_from_motor_torque(model, motor_torque_from_force(model, 37.0)), 37.0, 1e-12);
}

}  // namespace
}  // namespace pkm::prs3
