// Hot-path kinematics never touch the heap (STYLE.md habit 2). The counter is
// proven to fire first, so a zero means something.
#include <gtest/gtest.h>

#include <memory>

#include "allocation_counter.hpp"
#include "pkm/prs3.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::prs3 {
namespace {

TEST(Allocation, CounterSeesAKnownAllocation) {
  test::AllocationCounter counter;
  auto p = std::make_unique<double[]>(16);
  p[0] = 1;
  EXPECT_GE(counter.allocations(), 1u);
  Eigen::MatrixXd dynamic(4, 4);  // Eigen's heap path goes through the same hooks
  dynamic.setZero();
  EXPECT_GE(counter.allocations(), 2u);
}

TEST(Allocation, KinematicsHotPathAllocatesNothing) {
  std::mt19937_64 rng(1);
  const Model<double> regular(test::huang2025_reference_parameters());
  const Model<double> irregular(test::random_parameters(rng, true));
  Configuration<double> c, fk;
  VelocityKinematics<double> v;
  Mat3<double> fv;
  MotionRates<double> r;
  test::AllocationCounter counter;
  for (const Model<double>* model : {&regular, &irregular}) {
    for (int k = 0; k < 1000; ++k) {
      const double t = 1e-3 * k;
      const Vec3<double> q(0.01 * std::sin(t), 0.1 * std::sin(2 * t), 0.1 * std::cos(t) - 0.1);
      ASSERT_EQ(compute_inverse_kinematics(*model, q, c), KinematicsStatus::kOk);
      ASSERT_EQ(compute_velocity_kinematics(*model, c, v), KinematicsStatus::kOk);
      compute_motion_rates(*model, c, v, Vec3<double>(0.1, 0.2, 0.3), r);
      const ForwardKinematicsReport rep = compute_forward_kinematics(*model, c.h_m, q, fk, fv);
      ASSERT_EQ(rep.status, KinematicsStatus::kOk);
      // Failure paths too: unreachable and non-finite inputs.
      (void)compute_inverse_kinematics(*model, Vec3<double>(0, 1.5, 0), c);
      (void)compute_inverse_kinematics(*model, Vec3<double>(NAN, 0, 0), c);
    }
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(Allocation, FloatKinematicsHotPathAllocatesNothing) {
  // The firmware build (Scalar = float, docs/firmware.md): IK, FK warm and
  // cold, velocity and acceleration kinematics, on the closed-form and the
  // numerical parasitic-motion routes.
  std::mt19937_64 rng(1);
  const Model<float> regular(test::huang2025_reference_parameters().cast<float>());
  const Model<float> irregular(test::random_parameters(rng, true).cast<float>());
  Configuration<float> c, fk;
  VelocityKinematics<float> v;
  Mat3<float> fv;
  MotionRates<float> r;
  test::AllocationCounter counter;
  for (const Model<float>* model : {&regular, &irregular}) {
    for (int k = 0; k < 1000; ++k) {
      const float t = 1e-3f * static_cast<float>(k);
      const Vec3<float> q(0.01f * std::sin(t), 0.1f * std::sin(2 * t), 0.1f * std::cos(t) - 0.1f);
      ASSERT_EQ(compute_inverse_kinematics(*model, q, c), KinematicsStatus::kOk);
      ASSERT_EQ(compute_velocity_kinematics(*model, c, v), KinematicsStatus::kOk);
      compute_motion_rates(*model, c, v, Vec3<float>(0.1f, 0.2f, 0.3f), r);
      ASSERT_EQ(compute_forward_kinematics(*model, c.h_m, q, fk, fv).status, KinematicsStatus::kOk);
      ASSERT_EQ(compute_forward_kinematics(*model, c.h_m, forward_kinematics_cold_start(*model, c.h_m), fk, fv).status,
                KinematicsStatus::kOk);
      (void)compute_inverse_kinematics(*model, Vec3<float>(0, 1.5f, 0), c);
      (void)compute_inverse_kinematics(*model, Vec3<float>(NAN, 0, 0), c);
    }
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(Allocation, DynamicsHotPathAllocatesNothing) {
  std::mt19937_64 rng(2);
  Parameters<double> p = test::huang2025_reference_parameters();
  for (JointFriction<double>* f : {&p.friction.prismatic, &p.friction.revolute, &p.friction.spherical}) {
    f->law = FrictionLaw::kCoulombViscousStatic;
    f->mu = 0.05;
    f->mu_static = 0.1;
    f->viscous_Ns_per_m = 0.01;
    f->radius_m = 0.01;
  }
  const Model<double> model(p);
  DynamicsData<double> data;
  JointReactions<double> jr;
  Vec3<double> F, qdd_out;
  PlatformWrench<double> wrench;
  wrench.force_W_N << 1, 2, -3;
  test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const double t = 1e-3 * k;
    const Vec3<double> q(0.01 * std::sin(t), 0.1 * std::sin(2 * t), 0.1 * std::cos(t) - 0.1);
    const Vec3<double> qd(0.01 * std::cos(t), 0.2 * std::cos(2 * t), -0.1 * std::sin(t));
    const Vec3<double> qdd(-0.01 * std::sin(t), -0.4 * std::sin(2 * t), -0.1 * std::cos(t));
    ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd, wrench, data, F), KinematicsStatus::kOk);
    ASSERT_EQ(compute_forward_dynamics(model, q, qd, F, wrench, data, qdd_out), KinematicsStatus::kOk);
    ASSERT_EQ(compute_joint_reactions(model, q, qd, qdd, wrench, ReactionOptions{}, data, jr), KinematicsStatus::kOk);
    const Vec3<double> ici = inertia_coupling_index(motor_side_inertia(model, data));
    ASSERT_TRUE(ici.allFinite());
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace pkm::prs3
