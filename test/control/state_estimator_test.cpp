// Tests for include/pkm/control/state_estimator.hpp.
#include "pkm/control/state_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "pkm/prs3/inverse_kinematics.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::control {
namespace {

TEST(StateEstimator, EncoderCountsToHeight) {
  // 17-bit encoder on a 5 mm lead: one count is 3.81e-8 m.
  EXPECT_NEAR(slider_height_from_counts(131072, 0.005, 131072, 0.1), 0.105, 1e-15);
  EXPECT_NEAR(slider_height_from_counts(-1, 0.005, 131072, 0.0), -0.005 / 131072, 1e-20);
}

TEST(StateEstimator, TracksASmoothMotionFromQuantisedEncoders) {
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  Prs3StateEstimator estimator(model, EstimatorConfig{200.0});
  const double lead = 0.005, cpr = 131072, dt = 1e-3;
  double worst_q = 0, worst_qd = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const Vec3<double> q(0.01 * std::sin(2 * t), 0.1 * std::sin(1.5 * t), 0.05 * std::cos(t) - 0.05);
    const Vec3<double> qd(0.02 * std::cos(2 * t), 0.15 * std::cos(1.5 * t), -0.05 * std::sin(t));
    prs3::Configuration<double> c;
    ASSERT_EQ(prs3::compute_inverse_kinematics(model, q, c), KinematicsStatus::kOk);
    Vec3<double> h;
    for (int i = 0; i < 3; ++i) {
      const auto counts = static_cast<std::int64_t>(std::llround(c.h_m[i] / lead * cpr));
      h[i] = slider_height_from_counts(counts, lead, cpr, 0.0);
    }
    ASSERT_EQ(estimator.update(h, dt), KinematicsStatus::kOk);
    if (t > 0.2) {
      worst_q = std::max(worst_q, (estimator.q() - q).cwiseAbs().maxCoeff());
      worst_qd = std::max(worst_qd, (estimator.qd() - qd).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst_q, 1e-6);  // quantisation 3.8e-8 m → ≈ 3e-7 rad over r = 0.15 m
  // Rate lag of a critically damped α–β filter under slider acceleration a is
  // ≈ 2a/ω: here |ḧ| ≲ 0.05 m/s² → 5e-4 m/s, times |J_h⁻¹| ≲ 7 rad/m → 3.5e-3 rad/s.
  EXPECT_LE(worst_qd, 5e-3);
}

TEST(StateEstimator, ConstantSliderVelocityIsTrackedWithoutLag) {
  // An α–β filter has zero steady-state error on a ramp: only quantisation remains.
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  Prs3StateEstimator estimator(model, EstimatorConfig{200.0});
  prs3::Configuration<double> c;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<double>::Zero().eval(), c), KinematicsStatus::kOk);
  const Vec3<double> rate(0.01, 0.012, 0.008);
  const double lead = 0.005, cpr = 131072;
  for (int k = 0; k < 1000; ++k) {
    Vec3<double> h;
    for (int i = 0; i < 3; ++i) {
      const double exact = c.h_m[i] + rate[i] * 1e-3 * k;
      h[i] = slider_height_from_counts(std::llround(exact / lead * cpr), lead, cpr, 0.0);
    }
    ASSERT_EQ(estimator.update(h, 1e-3), KinematicsStatus::kOk);
  }
  // Quantisation noise through the rate gain b/dt: (1 − e^{−0.2})² / 1 ms × 3.8e-8 m ≈ 1.3e-6 m/s.
  EXPECT_LE((estimator.hd() - rate).cwiseAbs().maxCoeff(), 5e-6);
}

TEST(StateEstimator, NonFiniteMeasurementIsRefusedAndTheEstimateHeld) {
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  Prs3StateEstimator estimator(model, EstimatorConfig{});
  prs3::Configuration<double> c;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<double>(0.0, 0.05, 0.0), c), KinematicsStatus::kOk);
  ASSERT_EQ(estimator.update(c.h_m, 1e-3), KinematicsStatus::kOk);
  const Vec3<double> before = estimator.q();
  EXPECT_EQ(estimator.update(Vec3<double>(NAN, 0.2, 0.2), 1e-3), KinematicsStatus::kNonFiniteInput);
  EXPECT_EQ(estimator.q(), before);
}

}  // namespace
}  // namespace pkm::control
