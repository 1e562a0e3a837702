#pragma once
/// \file model_observer.hpp
/// A model-based observer of the three slider states (h, ḣ), per axis, that
/// predicts with the acceleration the model gives for the applied forces,
/// ḧ_model = M̄⁻¹(F − C̄ ḣ − ḡ) (the mechanism computes it: prs3 or delta
/// joint_space_accelerations), and corrects with the measured heights
/// (docs/control.md, "State estimation"). Mechanism-independent,
/// allocation-free, Scalar-templated.
///
/// Model (per axis, period T, a = ḧ_model held over the period):
///   h⁺ = h + ḣ T + ½ (a + d) T²,   ḣ⁺ = ḣ + (a + d) T,   d⁺ = d,
/// with d the acceleration the model misses (payload, friction, gains), kept
/// only when `estimate_disturbance` is set (an extended-state observer).
/// Correction with the residual r = h_meas − h⁺ (a current estimator):
///   h = h⁺ + l₁ r,   ḣ = ḣ⁺ + (l₂/T) r,   d = d + (l₃/T²) r.
/// The gains place every pole of the error dynamics (I − L C) A at
/// p = e^{−ω T} (critically damped, bandwidth ω), derived in docs/control.md:
///   two states:   l₁ = 1 − p²,  l₂ = (1 − p)²                  (= the α–β filter)
///   three states: l₁ = 1 − p³,  l₂ = (3/2)(1 − p)²(1 + p),  l₃ = (1 − p)³.
/// Because the model input enters the prediction exactly, the estimate is
/// unbiased on any trajectory the model explains (the α–β filter lags a
/// reference accelerating at ḧ by ≈ 2ḧ/ω in rate); its noise response is the
/// α–β filter's at the same bandwidth.
///
/// Feedback latency: with `latency_periods = 1` the measurement of cycle k is
/// the height at the previous control instant (the CiA 402 TPDO is sampled at
/// the SYNC that applies the new torque; docs/canopen.md §Cycle). The observer
/// then corrects its estimate *at that instant* and predicts it one period
/// forward with the acceleration applied in between, so the controller sees
/// the state now, not one period ago.
///
/// Per cycle: correct(h_measured, T) → use h(), hd() → the controller's
/// command F → set_applied_acceleration(ḧ_model(F)) for the next prediction.

#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm::control {

template <class Scalar>
struct ModelObserverConfigTpl {
  Scalar bandwidth_rad_s{Scalar(300)};  ///< ω: every error pole at e^{−ω T}
  bool estimate_disturbance{false};     ///< third state: the acceleration the model misses
  int latency_periods{0};               ///< 0 or 1: the measurement is this many periods old
};
using ModelObserverConfig = ModelObserverConfigTpl<double>;

/// The discrete gains (l₁, l₂, l₃) of the observer for pole p = e^{−ω T}
/// (the file comment); l₃ = 0 without the disturbance state.
template <class Scalar>
struct ModelObserverGains {
  Scalar l1{0}, l2{0}, l3{0};
};

template <class Scalar>
ModelObserverGains<Scalar> model_observer_gains(const Scalar& bandwidth_rad_s, const Scalar& dt_s,
                                                bool estimate_disturbance) {
  using std::exp;
  const Scalar p = exp(-bandwidth_rad_s * dt_s);
  const Scalar one_minus_p = Scalar(1) - p;
  ModelObserverGains<Scalar> g;
  if (estimate_disturbance) {
    g.l1 = Scalar(1) - p * p * p;
    g.l2 = Scalar(1.5) * one_minus_p * one_minus_p * (Scalar(1) + p);
    g.l3 = one_minus_p * one_minus_p * one_minus_p;
  } else {
    g.l1 = Scalar(1) - p * p;
    g.l2 = one_minus_p * one_minus_p;
  }
  return g;
}

template <class Scalar>
class ModelObserver {
 public:
  ModelObserver() = default;
  template <class ConfigScalar>
  explicit ModelObserver(const ModelObserverConfigTpl<ConfigScalar>& config)
      : bandwidth_rad_s_(static_cast<Scalar>(config.bandwidth_rad_s)),
        estimate_disturbance_(config.estimate_disturbance),
        delayed_(config.latency_periods > 0) {}

  /// Starts at rest at the heights h0 (no disturbance, no applied acceleration).
  void reset(const Vec3<Scalar>& h0) {
    h_ = h0;
    hd_.setZero();
    d_.setZero();
    a_applied_.setZero();
    first_ = true;
  }

  /// The measured heights of this cycle; `dt_s` is the time since the
  /// previous cycle. With latency the measurement belongs to the previous
  /// control instant (the file comment). On the first call after reset() the
  /// state is only corrected, not predicted.
  void correct(const Vec3<Scalar>& h_measured, const Scalar& dt_s) {
    const Scalar dt = dt_s;
    const ModelObserverGains<Scalar> g = model_observer_gains(bandwidth_rad_s_, dt, estimate_disturbance_);
    if (!delayed_) {
      // Predict over [t_{k−1}, t_k] with the acceleration applied then, correct at t_k.
      if (!first_) predict(dt);
      correct_at(h_measured, g, dt);
    } else {
      // The measurement belongs to t_{k−1}, where the previous cycle's
      // estimate for "now" is the prior: correct it there, then predict it
      // over [t_{k−1}, t_k] with the acceleration applied in between. Same
      // poles: A(I − LC) and (I − LC)A are similar.
      correct_at(h_measured, g, dt);
      if (!first_) predict(dt);
    }
    first_ = false;
  }

  /// The model's slider acceleration ḧ_model (m/s²) for the command just
  /// applied; it drives the prediction over the next period.
  void set_applied_acceleration(const Vec3<Scalar>& hdd_model) { a_applied_ = hdd_model; }

  const Vec3<Scalar>& h() const { return h_; }    ///< estimated heights now (m)
  const Vec3<Scalar>& hd() const { return hd_; }  ///< estimated rates now (m/s)
  /// The estimated acceleration the model misses (m/s²); zero without the disturbance state.
  const Vec3<Scalar>& disturbance() const { return d_; }
  const Scalar& bandwidth_rad_s() const { return bandwidth_rad_s_; }
  bool estimates_disturbance() const { return estimate_disturbance_; }
  int latency_periods() const { return delayed_ ? 1 : 0; }

 private:
  void predict(const Scalar& dt) {
    const Vec3<Scalar> a = a_applied_ + d_;
    h_ += hd_ * dt + (Scalar(0.5) * dt * dt) * a;
    hd_ += dt * a;
  }
  void correct_at(const Vec3<Scalar>& h_measured, const ModelObserverGains<Scalar>& g, const Scalar& dt) {
    const Vec3<Scalar> r = h_measured - h_;
    h_ += g.l1 * r;
    hd_ += (g.l2 / dt) * r;
    if (estimate_disturbance_) d_ += (g.l3 / (dt * dt)) * r;
  }

  Scalar bandwidth_rad_s_{300};
  bool estimate_disturbance_{false};
  bool delayed_{false};
  bool first_{true};
  Vec3<Scalar> h_{Vec3<Scalar>::Zero()}, hd_{Vec3<Scalar>::Zero()}, d_{Vec3<Scalar>::Zero()};
  Vec3<Scalar> a_applied_{Vec3<Scalar>::Zero()};
};

}  // namespace pkm::control
