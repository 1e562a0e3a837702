// Tests for include/pkm/control/model_observer.hpp: the gains against the pole
// placement they claim, no bias on an accelerating reference with exact
// sensors (where the α–β filter lags by ≈ 2ḧ/ω), the noise response against
// the α–β filter at the same bandwidth and against the closed-form variance,
// the disturbance state, the one-period latency variant, no allocation.
#include "pkm/control/model_observer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "allocation_counter.hpp"
#include "pkm/control/alpha_beta_filter.hpp"

namespace pkm::control {
namespace {

constexpr double kDt = 1e-3;

/// The closed-loop error matrix of the current-estimator form, (I − L C) A.
Eigen::Matrix3d error_dynamics(const ModelObserverGains<double>& g, double T) {
  Eigen::Matrix3d A;
  A << 1, T, 0.5 * T * T, 0, 1, T, 0, 0, 1;
  const Eigen::Vector3d L(g.l1, g.l2 / T, g.l3 / (T * T));
  Eigen::RowVector3d C(1, 0, 0);
  return (Eigen::Matrix3d::Identity() - L * C) * A;
}

TEST(ModelObserverGains, PlaceEveryErrorPoleAtExpMinusOmegaT) {
  for (double omega : {50.0, 300.0, 900.0}) {
    const double p = std::exp(-omega * kDt);
    // Three states: the characteristic polynomial of (I − LC)A must be (z − p)³.
    const Eigen::Matrix3d M3 = error_dynamics(model_observer_gains(omega, kDt, true), kDt);
    EXPECT_NEAR(M3.trace(), 3 * p, 1e-12) << omega;
    EXPECT_NEAR(M3.determinant(), p * p * p, 1e-12) << omega;
    const double c1 = 0.5 * (M3.trace() * M3.trace() - (M3 * M3).trace());  // sum of principal 2×2 minors
    EXPECT_NEAR(c1, 3 * p * p, 1e-12) << omega;
    // Two states (d absent): the top-left 2×2 block, poles (z − p)².
    const Eigen::Matrix3d M2 = error_dynamics(model_observer_gains(omega, kDt, false), kDt);
    const Eigen::Matrix2d B = M2.topLeftCorner<2, 2>();
    EXPECT_NEAR(B.trace(), 2 * p, 1e-12);
    EXPECT_NEAR(B.determinant(), p * p, 1e-12);
  }
}

TEST(ModelObserverGains, TwoStateGainsAreTheAlphaBetaFilters) {
  // Same poles, same structure: the observer without model input is the α–β filter.
  AlphaBetaFilter<double> ab(250.0);
  ModelObserver<double> mo(ModelObserverConfig{250.0, false, 0});
  const Vec3<double> h0(0.1, 0.2, 0.3);
  ab.reset(h0);
  mo.reset(h0);
  mo.correct(h0, kDt);  // the first correction does not predict; the α–β filter's first update
  ab.update(h0, kDt);   // predicts from zero rate: the same here
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1e-5);
  for (int k = 1; k < 500; ++k) {
    const Vec3<double> y = h0 + Vec3<double>(n(rng), n(rng), 0.01 * k * kDt);
    ab.update(y, kDt);
    mo.correct(y, kDt);
    ASSERT_NEAR((ab.position() - mo.h()).norm(), 0.0, 1e-15);
    ASSERT_NEAR((ab.rate() - mo.hd()).norm(), 0.0, 1e-12);
  }
}

/// The α–β filter's steady-state rate error under a constant acceleration a:
/// from e⁻ₓ = −aT²/β and eₓ = (1 − α) e⁻ₓ, e_v = a T (½ − α/β) (≈ −2a/ω for ωT ≪ 1).
double alpha_beta_rate_lag(double omega, double a) {
  const double p = std::exp(-omega * kDt);
  const double alpha = 1 - p * p, beta = (1 - p) * (1 - p);
  return a * kDt * (0.5 - alpha / beta);
}

/// A slider at constant acceleration a, measured exactly; the model knows a.
struct AcceleratingSlider {
  Vec3<double> h0{0.2, 0.25, 0.3}, v0{0.01, -0.02, 0.0}, a{0.1, -0.3, 2.0};
  Vec3<double> h(double t) const { return h0 + v0 * t + 0.5 * t * t * a; }
  Vec3<double> hd(double t) const { return v0 + t * a; }
};

TEST(ModelObserver, UnbiasedOnAConstantAccelerationWithExactSensors) {
  const AcceleratingSlider s;
  const double omega = 300.0;
  ModelObserver<double> mo(ModelObserverConfig{omega, false, 0});
  AlphaBetaFilter<double> ab(omega);
  mo.reset(s.h(0));
  ab.reset(s.h(0));
  double mo_rate_err = 0, ab_rate_err = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * kDt;
    mo.correct(s.h(t), kDt);
    mo.set_applied_acceleration(s.a);
    ab.update(s.h(t), kDt);
    if (t > 0.1) {  // after the start transient (both start at rest)
      mo_rate_err = std::max(mo_rate_err, (mo.hd() - s.hd(t)).cwiseAbs().maxCoeff());
      ab_rate_err = std::max(ab_rate_err, (ab.rate() - s.hd(t)).cwiseAbs().maxCoeff());
    }
  }
  // α–β: its steady-state rate lag on the fastest axis (a = 2 m/s²).
  EXPECT_NEAR(ab_rate_err, -alpha_beta_rate_lag(omega, 2.0), 1e-3 * -alpha_beta_rate_lag(omega, 2.0));
  // The observer: nothing but rounding.
  EXPECT_LE(mo_rate_err, 1e-9);
  EXPECT_LE((mo.h() - s.h(2.0)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ModelObserver, TheDisturbanceStateRemovesTheBiasOfAnUnmodelledAcceleration) {
  // The model thinks the slider is at rest (a = 0); it accelerates at a.
  const AcceleratingSlider s;
  ModelObserver<double> plain(ModelObserverConfig{300.0, false, 0});
  ModelObserver<double> eso(ModelObserverConfig{300.0, true, 0});
  plain.reset(s.h(0));
  eso.reset(s.h(0));
  for (int k = 0; k <= 2000; ++k) {
    plain.correct(s.h(k * kDt), kDt);
    eso.correct(s.h(k * kDt), kDt);
  }
  EXPECT_GT((plain.hd() - s.hd(2.0)).cwiseAbs().maxCoeff(), 1e-3);  // the α–β lag, ≈ 2a/ω
  EXPECT_LE((eso.hd() - s.hd(2.0)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((eso.disturbance() - s.a).cwiseAbs().maxCoeff(), 1e-6);
}

/// The steady-state rate variance of the α–β filter with white measurement
/// noise σ: σ_v² = σ² 2b² / (T² a (4 − 2a − b)) (Kalata 1984).
double alpha_beta_rate_sigma(double omega, double sigma) {
  const double p = std::exp(-omega * kDt);
  const double a = 1 - p * p, b = (1 - p) * (1 - p);
  return sigma * std::sqrt(2 * b * b / (kDt * kDt * a * (4 - 2 * a - b)));
}

TEST(ModelObserver, NoiseRejectionEqualsTheAlphaBetaFiltersAtTheSameBandwidthWithoutItsBias) {
  // A slider accelerating at 1 m/s², heights with white noise σ (≈ 0.5 counts
  // of a 17-bit encoder on a 5 mm lead): rate error = bias + noise for both.
  const double omega = 300.0, sigma = 2e-8;
  const AcceleratingSlider s{Vec3<double>(0.2, 0.2, 0.2), Vec3<double>::Zero(), Vec3<double>::Constant(1.0)};
  ModelObserver<double> mo(ModelObserverConfig{omega, false, 0});
  AlphaBetaFilter<double> ab(omega);
  mo.reset(s.h(0));
  ab.reset(s.h(0));
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0, sigma);
  double mo_sum = 0, mo_sq = 0, ab_sum = 0, ab_sq = 0;
  int n = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * kDt;
    const Vec3<double> y = s.h(t) + Vec3<double>(noise(rng), noise(rng), noise(rng));
    mo.correct(y, kDt);
    mo.set_applied_acceleration(s.a);
    ab.update(y, kDt);
    if (t < 0.1) continue;
    for (int i = 0; i < 3; ++i) {
      const double em = mo.hd()[i] - s.hd(t)[i], ea = ab.rate()[i] - s.hd(t)[i];
      mo_sum += em, mo_sq += em * em, ab_sum += ea, ab_sq += ea * ea;
      ++n;
    }
  }
  const double mo_bias = mo_sum / n, ab_bias = ab_sum / n;
  const double mo_std = std::sqrt(mo_sq / n - mo_bias * mo_bias), ab_std = std::sqrt(ab_sq / n - ab_bias * ab_bias);
  const double expected = alpha_beta_rate_sigma(omega, sigma);
  // Same linear noise response: both match the closed form to sampling error (≈ 2 %).
  EXPECT_NEAR(ab_std, expected, 0.05 * expected);
  EXPECT_NEAR(mo_std, expected, 0.05 * expected);
  // The α–β filter's bias −2a/ω dwarfs its noise; the observer's is within the noise's standard error.
  const double lag = alpha_beta_rate_lag(omega, 1.0);  // < 0: it lags
  EXPECT_NEAR(ab_bias, lag, 5 * expected / std::sqrt(n / 50.0));
  EXPECT_LE(std::abs(mo_bias), 5 * expected / std::sqrt(n / 50.0));
  EXPECT_GT(std::sqrt(ab_sq / n), 10 * std::sqrt(mo_sq / n));
}

TEST(ModelObserver, TheLatencyVariantCancelsOnePeriodOfFeedbackDelay) {
  // The measurement of cycle k is h(t_{k−1}), as the CiA 402 TPDO sampled at
  // the SYNC that applies the new torque. The latency observer's estimate is
  // the state at t_k; the plain observer's lags it by one period.
  const AcceleratingSlider s;
  ModelObserver<double> delayed(ModelObserverConfig{300.0, false, 1});
  ModelObserver<double> plain(ModelObserverConfig{300.0, false, 0});
  delayed.reset(s.h(0));
  plain.reset(s.h(0));
  double delayed_h = 0, delayed_hd = 0, plain_h = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * kDt;
    const Vec3<double> y = s.h(k == 0 ? 0.0 : t - kDt);
    delayed.correct(y, kDt);
    delayed.set_applied_acceleration(s.a);
    plain.correct(y, kDt);
    plain.set_applied_acceleration(s.a);
    if (t > 0.1) {
      delayed_h = std::max(delayed_h, (delayed.h() - s.h(t)).cwiseAbs().maxCoeff());
      delayed_hd = std::max(delayed_hd, (delayed.hd() - s.hd(t)).cwiseAbs().maxCoeff());
      plain_h = std::max(plain_h, (plain.h() - s.h(t)).cwiseAbs().maxCoeff());
    }
  }
  // One period of motion: |ḣ| T ≈ 4 m/s · 1 ms = 4 mm at the end.
  EXPECT_GT(plain_h, 0.5 * (s.hd(2.0).cwiseAbs().maxCoeff() * kDt));
  EXPECT_LE(delayed_h, 1e-12);
  EXPECT_LE(delayed_hd, 1e-9);
}

TEST(ModelObserver, CorrectAndPredictAreAllocationFree) {
  ModelObserver<double> mo(ModelObserverConfig{300.0, true, 1});
  mo.reset(Vec3<double>::Constant(0.2));
  test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    mo.correct(Vec3<double>::Constant(0.2 + 1e-6 * k), kDt);
    mo.set_applied_acceleration(Vec3<double>::Constant(0.1));
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(mo.hd().allFinite());
}

}  // namespace
}  // namespace pkm::control
