#pragma once
/// \file alpha_beta_filter.hpp
/// A per-axis α–β tracking filter: the rates of three measured positions (a
/// steady-state kinematic Kalman filter on a constant-velocity model).
/// Predict x⁺ = x + ẋ dt, correct x = x⁺ + a r, ẋ += (b/dt) r with the
/// residual r = x_meas − x⁺. The gains place both poles of the error dynamics
/// z² − (2 − a − b) z + (1 − a) at p = e^{−ω dt} (critically damped,
/// bandwidth ω): a = 1 − p², b = (1 − p)² (docs/control.md, "State
/// estimation"). Used on the slider heights by both mechanisms' loops.
/// Allocation-free, Scalar-templated.

#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm::control {

template <class Scalar>
class AlphaBetaFilter {
 public:
  AlphaBetaFilter() = default;
  /// `bandwidth_rad_s` is ω, the pole of the error dynamics in continuous time.
  explicit AlphaBetaFilter(const Scalar& bandwidth_rad_s) : bandwidth_rad_s_(bandwidth_rad_s) {}

  /// Starts at position x0 with zero rate.
  void reset(const Vec3<Scalar>& x0) {
    x_ = x0;
    xd_.setZero();
  }

  /// One predict–correct step with the measurement `x_measured` taken dt [s]
  /// after the previous one.
  void update(const Vec3<Scalar>& x_measured, const Scalar& dt) {
    using std::exp;
    const Scalar p = exp(-bandwidth_rad_s_ * dt);
    const Scalar a = Scalar(1) - p * p;
    const Scalar b = (Scalar(1) - p) * (Scalar(1) - p);
    const Vec3<Scalar> predicted = x_ + xd_ * dt;
    const Vec3<Scalar> residual = x_measured - predicted;
    x_ = predicted + a * residual;
    xd_ += (b / dt) * residual;
  }

  const Vec3<Scalar>& position() const { return x_; }  ///< filtered position
  const Vec3<Scalar>& rate() const { return xd_; }     ///< estimated rate
  const Scalar& bandwidth_rad_s() const { return bandwidth_rad_s_; }

 private:
  Scalar bandwidth_rad_s_{300};
  Vec3<Scalar> x_{Vec3<Scalar>::Zero()};
  Vec3<Scalar> xd_{Vec3<Scalar>::Zero()};
};

}  // namespace pkm::control
