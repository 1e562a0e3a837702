// The kinematics compile and run for ceres::Jet (identification
// differentiates through them): forward-mode derivatives of IK must equal the
// analytic Jacobians.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "pkm/prs3.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::prs3 {
namespace {

using Jet3 = ceres::Jet<double, 3>;

TEST(JetInstantiation, InverseKinematicsDerivativeEqualsAnalyticJacobian) {
  std::mt19937_64 rng(8);
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 10; ++robot) {
      const Model<double> model(test::random_parameters(rng, irregular));
      const Model<Jet3> jet_model = model.cast<Jet3>();
      const Vec3<double> q = test::random_pose(rng);
      Vec3<Jet3> qj;
      for (int k = 0; k < 3; ++k) qj[k] = Jet3(q[k], k);
      Configuration<Jet3> cj;
      ASSERT_EQ(compute_inverse_kinematics(jet_model, qj, cj), KinematicsStatus::kOk);
      Configuration<double> c;
      ASSERT_EQ(compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
      VelocityKinematics<double> v;
      ASSERT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(cj.h_m[i].a, c.h_m[i], 1e-15);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(cj.h_m[i].v[k], v.J_h_q(i, k), 1e-12);
      }
      EXPECT_NEAR(cj.gamma_rad.v[1], v.J_xi_q(5, 1), 1e-12);
    }
  }
}

TEST(JetInstantiation, VelocityAccelerationAndForwardKinematicsRunOnJets) {
  const Model<double> model(test::huang2025_reference_parameters());
  const Model<Jet3> jm = model.cast<Jet3>();
  Vec3<Jet3> q(Jet3(0.01, 0), Jet3(0.1, 1), Jet3(-0.05, 2));
  Configuration<Jet3> c;
  ASSERT_EQ(compute_inverse_kinematics(jm, q, c), KinematicsStatus::kOk);
  VelocityKinematics<Jet3> v;
  ASSERT_EQ(compute_velocity_kinematics(jm, c, v), KinematicsStatus::kOk);
  MotionRates<Jet3> r;
  compute_motion_rates(jm, c, v, Vec3<Jet3>(Jet3(0.1), Jet3(0.2), Jet3(-0.3)), r);
  EXPECT_TRUE(std::isfinite(r.hdd_bias[0].a));
  // FK on Jets: the solution's derivative w.r.t. the guess is zero, w.r.t. h it is J⁻¹.
  Vec3<Jet3> h = c.h_m;
  for (int i = 0; i < 3; ++i) h[i] = Jet3(c.h_m[i].a, i);
  Configuration<Jet3> fk;
  Mat3<Jet3> fv;
  const ForwardKinematicsReport rep =
      compute_forward_kinematics(jm, h, forward_kinematics_cold_start(jm, h), fk, fv);
  ASSERT_EQ(rep.status, KinematicsStatus::kOk);
  EXPECT_NEAR(fk.q[1].a, 0.1, 1e-12);
  WorkspaceCheck dummy;
  (void)dummy;
}

}  // namespace
}  // namespace pkm::prs3
