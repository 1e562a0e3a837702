// The delta kinematics compile and run for ceres::Jet (identification
// differentiates through them): forward-mode derivatives of IK and FK equal
// the analytic Jacobians, and the Jacobian/bias code gives the double values.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "delta_fixtures.hpp"
#include "pkm/delta.hpp"

namespace pkm::delta {
namespace {

using Jet3 = ceres::Jet<double, 3>;

TEST(DeltaJetInstantiation, IkAndFkDerivativesEqualAnalyticJacobians) {
  std::mt19937_64 rng(33);
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Model<double> model(test::minh2020_parameters(branch));
    const Model<Jet3> jet_model = model.cast<Jet3>();
    for (double z : test::kHeights_m) {
      for (int k = 0; k < test::test_volume(10); ++k) {
        const Vec3<double> p = test::random_position(rng, z);
        Configuration<double> c;
        ASSERT_EQ(compute_inverse_kinematics(model, p, c), KinematicsStatus::kOk);
        VelocityKinematics<double> v;
        ASSERT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);

        Vec3<Jet3> pj;
        for (int j = 0; j < 3; ++j) pj[j] = Jet3(p[j], j);
        Configuration<Jet3> cj;
        ASSERT_EQ(compute_inverse_kinematics(jet_model, pj, cj), KinematicsStatus::kOk);
        Vec3<Jet3> hj;
        for (int i = 0; i < 3; ++i) hj[i] = Jet3(c.h_m[i], i);
        Configuration<Jet3> fj;
        ASSERT_EQ(compute_forward_kinematics(jet_model, hj, fj).status, KinematicsStatus::kOk);
        for (int i = 0; i < 3; ++i) {
          EXPECT_EQ(cj.h_m[i].a, c.h_m[i]);
          EXPECT_NEAR(fj.p_WP[i].a, p[i], 1e-12);
          for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(cj.h_m[i].v[j], v.J_h_p(i, j), 1e-12 * std::max(1.0, std::abs(v.J_h_p(i, j))));
            EXPECT_NEAR(cj.theta_rad[i].v[j], v.J_theta_p(i, j), 1e-11);
            EXPECT_NEAR(cj.gamma_rad[i].v[j], v.J_gamma_p(i, j), 1e-11);
            EXPECT_NEAR(fj.p_WP[i].v[j], v.J_p_h(i, j), 1e-11 * std::max(1.0, std::abs(v.J_p_h(i, j))));
          }
        }

        // Velocity and acceleration kinematics on Jets reproduce the double values.
        VelocityKinematics<Jet3> vj;
        ASSERT_EQ(compute_velocity_kinematics(jet_model, cj, vj), KinematicsStatus::kOk);
        const Vec3<double> pd(0.1, -0.2, 0.3);
        MotionRates<double> r;
        compute_motion_rates(model, c, v, pd, r);
        MotionRates<Jet3> rj;
        compute_motion_rates(jet_model, cj, vj, pd.cast<Jet3>().eval(), rj);
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(rj.hdd_bias[i].a, r.hdd_bias[i], 1e-13);
          EXPECT_NEAR(rj.pdd_bias[i].a, r.pdd_bias[i], 1e-12);
          for (int j = 0; j < 3; ++j) EXPECT_NEAR(vj.J_p_h(i, j).a, v.J_p_h(i, j), 1e-12);
        }
        // d(ḣ)/dp for fixed ṗ is J̇-like: the Jet derivative of J_h_p ṗ along ṗ is ḧ_bias.
        Vec3<Jet3> along = Vec3<Jet3>::Zero();
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) along[i] += vj.J_h_p(i, j) * Jet3(pd[j]);
        }
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(along[i].v.dot(pd), r.hdd_bias[i], 1e-11 * std::max(1.0, std::abs(r.hdd_bias[i])));
        }
      }
    }
  }
}

}  // namespace
}  // namespace pkm::delta
