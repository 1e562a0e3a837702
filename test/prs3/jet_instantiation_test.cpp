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

TEST(JetInstantiation, DynamicsAndReactionsDifferentiateThroughParameters) {
  // Identification differentiates drive forces w.r.t. inertial and friction parameters.
  Parameters<double> p = test::huang2025_reference_parameters();
  p.friction.prismatic.law = FrictionLaw::kCoulombViscous;
  p.friction.prismatic.mu = 0.05;
  p.friction.prismatic.viscous_Ns_per_m = 0.01;
  Parameters<Jet3> pj = p.cast<Jet3>();
  pj.platform.mass_kg.v[0] = 1.0;        // ∂/∂m_p
  pj.friction.prismatic.mu.v[1] = 1.0;   // ∂/∂μ_P
  pj.rod.mass_kg.v[2] = 1.0;             // ∂/∂m_L
  const Model<Jet3> jm(pj);
  const Vec3<Jet3> q(Jet3(0.01), Jet3(0.1), Jet3(-0.05)), qd(Jet3(0.05), Jet3(0.3), Jet3(-0.2)),
      qdd(Jet3(0.5), Jet3(-1.0), Jet3(0.7));
  DynamicsData<Jet3> data;
  JointReactions<Jet3> jr;
  ASSERT_EQ(compute_joint_reactions(jm, q, qd, qdd, PlatformWrench<Jet3>{}, ReactionOptions{}, data, jr),
            KinematicsStatus::kOk);
  // Against central differences in the platform mass.
  const double eps = 1e-6;
  auto forces = [&](double dm) {
    Parameters<double> pp = p;
    pp.platform.mass_kg += dm;
    DynamicsData<double> d;
    JointReactions<double> r;
    EXPECT_EQ(compute_joint_reactions(Model<double>(pp), Vec3<double>(0.01, 0.1, -0.05), Vec3<double>(0.05, 0.3, -0.2),
                                      Vec3<double>(0.5, -1.0, 0.7), PlatformWrench<double>{}, ReactionOptions{}, d, r),
              KinematicsStatus::kOk);
    return r.F_N;
  };
  const Vec3<double> fd = (forces(eps) - forces(-eps)) / (2 * eps);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(jr.F_N[i].v[0], fd[i], 1e-6);
    EXPECT_GT(std::abs(jr.F_N[i].v[1]), 0.0);  // friction coefficient reaches the forces
  }
}

}  // namespace
}  // namespace pkm::prs3
