// Velocity-product (bias) accelerations of the linear delta: each bias equals
// the time derivative of its Jacobian along a trajectory times the rate
// (central differences of J), and the full acceleration a = J ẍ + bias equals
// the second central difference of IK / FK along a curved trajectory.
#include "pkm/delta/acceleration_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "delta_fixtures.hpp"
#include "pkm/delta/forward_kinematics.hpp"
#include "pkm/delta/inverse_kinematics.hpp"

namespace pkm::delta {
namespace {

struct State {
  Configuration<double> c;
  VelocityKinematics<double> v;
};

State at_position(const Model<double>& model, const Vec3<double>& p) {
  State s;
  EXPECT_EQ(compute_inverse_kinematics(model, p, s.c), KinematicsStatus::kOk);
  EXPECT_EQ(compute_velocity_kinematics(model, s.c, s.v), KinematicsStatus::kOk);
  return s;
}

State at_heights(const Model<double>& model, const Vec3<double>& h) {
  State s;
  EXPECT_EQ(compute_forward_kinematics(model, h, s.c).status, KinematicsStatus::kOk);
  EXPECT_EQ(compute_velocity_kinematics(model, s.c, s.v), KinematicsStatus::kOk);
  return s;
}

template <class A, class B>
void expect_close(const A& analytic, const B& numeric, double tol, const char* what) {
  const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
  EXPECT_LE((analytic - numeric).cwiseAbs().maxCoeff(), tol * scale)
      << what << "\nanalytic " << analytic.transpose() << "\nnumeric  " << numeric.transpose();
}

class DeltaAccelerationKinematics : public ::testing::TestWithParam<SliderBranch> {};

TEST_P(DeltaAccelerationKinematics, BiasEqualsJacobianRateTimesVelocity) {
  const Model<double> model(test::minh2020_parameters(GetParam()));
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> speed(-0.4, 0.4);
  const double dt = 1e-6;
  for (double z : test::kHeights_m) {
    for (int k = 0; k < test::test_volume(25); ++k) {
      const Vec3<double> p = test::random_position(rng, z);
      const Vec3<double> pd(speed(rng), speed(rng), speed(rng));
      const State s0 = at_position(model, p);
      MotionRates<double> r;
      compute_motion_rates(model, s0.c, s0.v, pd, r);

      // Task space: along p(t) = p + ṗ t.
      const State sp = at_position(model, p + dt * pd), sm = at_position(model, p - dt * pd);
      auto rate = [&](const auto& plus, const auto& minus) { return ((plus - minus) / (2 * dt)).eval(); };
      expect_close(r.hdd_bias, rate(sp.v.J_h_p, sm.v.J_h_p) * pd, 1e-7, "hdd_bias");
      expect_close(r.theta_dd_bias_p, rate(sp.v.J_theta_p, sm.v.J_theta_p) * pd, 1e-7, "theta_dd_bias_p");
      expect_close(r.gamma_dd_bias_p, rate(sp.v.J_gamma_p, sm.v.J_gamma_p) * pd, 1e-7, "gamma_dd_bias_p");
      for (int i = 0; i < 3; ++i) {
        expect_close(r.wd_leg_bias[i], rate(sp.v.J_wleg_p[i], sm.v.J_wleg_p[i]) * pd, 1e-7, "wd_leg_bias");
        expect_close(r.vd_leg_bias[i], rate(sp.v.J_vleg_p[i], sm.v.J_vleg_p[i]) * pd, 1e-7, "vd_leg_bias");
        // Rates agree with their Jacobians and with each other.
        EXPECT_LE((r.nd[i] - s0.v.J_n_p[i] * pd).norm(), 1e-15);
        EXPECT_NEAR(r.nd[i].dot(s0.c.n_BD_W[i]), 0.0, 1e-15);
      }

      // Joint space: along h(t) = h + ḣ t, with ḣ = J_h_p ṗ.
      const Vec3<double> hd = r.hd;
      const State hp = at_heights(model, s0.c.h_m + dt * hd), hm = at_heights(model, s0.c.h_m - dt * hd);
      expect_close(r.pdd_bias, rate(hp.v.J_p_h, hm.v.J_p_h) * hd, 1e-7, "pdd_bias");
      expect_close(r.sdd_bias, rate(hp.v.R_s_h, hm.v.R_s_h) * hd, 1e-7, "sdd_bias (Model 2)");
      expect_close(r.s12dd_bias, rate(hp.v.R_s12_h, hm.v.R_s12_h) * hd, 1e-7, "s12dd_bias (Model 1)");
      // ṡ = R ḣ reproduces ṗ and the angle rates.
      EXPECT_LE((s0.v.J_p_h * hd - pd).cwiseAbs().maxCoeff(), 1e-13);
      const Eigen::Matrix<double, 12, 1> s12d = s0.v.R_s12_h * hd;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(s12d[3 * i + 1], r.theta_d[i], 1e-12);
        EXPECT_NEAR(s12d[3 * i + 2], r.gamma_d[i], 1e-12);
      }
    }
  }
}

TEST_P(DeltaAccelerationKinematics, FullAccelerationMatchesSecondDifferenceOfIk) {
  const Model<double> model(test::minh2020_parameters(GetParam()));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dt = 1e-4;
  for (int k = 0; k < test::test_volume(50); ++k) {
    const Vec3<double> p = test::random_position(rng, -0.2);
    const Vec3<double> pd(0.3 * unit(rng), 0.3 * unit(rng), 0.3 * unit(rng));
    const Vec3<double> pdd(2 * unit(rng), 2 * unit(rng), 2 * unit(rng));
    auto at = [&](double t) { return at_position(model, p + t * pd + 0.5 * t * t * pdd); };
    const State s0 = at(0), sp = at(dt), sm = at(-dt);
    MotionRates<double> r;
    compute_motion_rates(model, s0.c, s0.v, pd, r);
    const auto second = [&](const Vec3<double>& plus, const Vec3<double>& zero, const Vec3<double>& minus) {
      return ((plus - 2 * zero + minus) / (dt * dt)).eval();
    };
    const Vec3<double> hdd = s0.v.J_h_p * pdd + r.hdd_bias;
    expect_close(hdd, second(sp.c.h_m, s0.c.h_m, sm.c.h_m), 1e-5, "hdd");
    expect_close((s0.v.J_theta_p * pdd + r.theta_dd_bias_p).eval(),
                 second(sp.c.theta_rad, s0.c.theta_rad, sm.c.theta_rad), 1e-5, "theta_dd");
    expect_close((s0.v.J_gamma_p * pdd + r.gamma_dd_bias_p).eval(),
                 second(sp.c.gamma_rad, s0.c.gamma_rad, sm.c.gamma_rad), 1e-5, "gamma_dd");
    // And back: p̈ = J_p_h ḧ + p̈_bias recovers the commanded p̈.
    expect_close((s0.v.J_p_h * hdd + r.pdd_bias).eval(), pdd, 1e-12, "pdd from hdd");
  }
}

INSTANTIATE_TEST_SUITE_P(Branches, DeltaAccelerationKinematics,
                         ::testing::Values(SliderBranch::kAbove, SliderBranch::kBelow));

}  // namespace
}  // namespace pkm::delta
