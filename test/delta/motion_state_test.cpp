// Tests for include/pkm/delta/motion_state.hpp: the joint-space and task-space
// entry points agree, and J̇_h_p, J̇_p_h equal the exact time derivatives of the
// Jacobians (Jets in time) and reproduce the bias accelerations.
#include "pkm/delta/motion_state.hpp"

#include <gtest/gtest.h>

#include <random>

#include "delta_dynamics_fixtures.hpp"

namespace pkm::delta {
namespace {

using test::Jet1;

TEST(DeltaMotionState, JointAndPositionEntryPointsAgree) {
  std::mt19937_64 rng(41);
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Model<double> model(test::minh2020_parameters(branch));
    for (int n = 0; n < test::test_volume(50); ++n) {
      const Vec3<double> p = test::random_position(rng, -0.2), pd(0.3, -0.2, 0.1);
      MotionState<double> a, b;
      ASSERT_EQ(compute_motion_state_at_position(model, p, pd, a), KinematicsStatus::kOk);
      ASSERT_EQ(compute_motion_state_at_joints(model, a.config.h_m, a.rates.hd, b), KinematicsStatus::kOk);
      EXPECT_LE((b.config.p_WP - p).norm(), 1e-15);
      EXPECT_LE((b.rates.pd - pd).norm(), 1e-13);
      EXPECT_LE((b.Jd_p_h - a.Jd_p_h).cwiseAbs().maxCoeff(), 1e-11 * (1 + a.Jd_p_h.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(DeltaMotionState, JacobianRatesAreExactTimeDerivatives) {
  std::mt19937_64 rng(43);
  const Model<double> model(test::minh2020_parameters());
  const Model<Jet1> jm = model.cast<Jet1>();
  for (int n = 0; n < test::test_volume(50); ++n) {
    const Vec3<double> p = test::random_position(rng, -0.15), pd(0.4, 0.1, -0.3);
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, p, pd, state), KinematicsStatus::kOk);
    MotionState<Jet1> sj;
    ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(p, pd), pd.cast<Jet1>().eval(), sj),
              KinematicsStatus::kOk);
    const double scale = 1 + state.Jd_p_h.cwiseAbs().maxCoeff();
    EXPECT_LE((test::derivative_of(sj.vel.J_h_p) - state.Jd_h_p).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LE((test::derivative_of(sj.vel.J_p_h) - state.Jd_p_h).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LE((state.Jd_h_p * pd - state.rates.hdd_bias).norm(), 1e-13 * (1 + state.rates.hdd_bias.norm()));
    EXPECT_LE((state.Jd_p_h * state.rates.hd - state.rates.pdd_bias).norm(), 1e-13 * (1 + state.rates.pdd_bias.norm()));
  }
}

}  // namespace
}  // namespace pkm::delta
