#pragma once
/// \file pid.hpp
/// Joint-space PID per slider — the baseline every user tries first. Per axis:
///
///   u = K_p e + K_i ∫e dt − K_d ẏ_f + u_ff,     e = r − y,
///
/// derivative on the measurement (no kick on reference steps) through a
/// first-order low-pass ẏ_f' = (ẏ − ẏ_f)/T_f (discretised exactly), and
/// anti-windup by conditional integration: the integrator is frozen whenever
/// the output is saturated and the error would drive it further into
/// saturation (clamping), plus a hard bound |K_i ∫e| ≤ integral_limit.
/// Allocation-free; update() is O(1) per axis. Scalar-templated
/// (`JointPidTpl<float>` on a single-precision FPU); `JointPid` and `PidGains`
/// are the double instantiations.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pkm/core/types.hpp"

namespace pkm::control {

template <class Scalar>
struct PidGainsTpl {
  Scalar kp{0};               ///< N/m
  Scalar ki{0};               ///< N/(m·s)
  Scalar kd{0};               ///< N·s/m
  Scalar derivative_filter_s{Scalar(0.002)};  ///< T_f of the derivative low-pass (0: raw difference)
  Scalar output_limit{std::numeric_limits<Scalar>::infinity()};    ///< |u| bound used for anti-windup, N
  Scalar integral_limit{std::numeric_limits<Scalar>::infinity()};  ///< |K_i ∫e| bound, N

  template <class NewScalar>
  PidGainsTpl<NewScalar> cast() const {
    return {NewScalar(kp), NewScalar(ki), NewScalar(kd), NewScalar(derivative_filter_s), NewScalar(output_limit),
            NewScalar(integral_limit)};
  }
};
using PidGains = PidGainsTpl<double>;

/// The three axes' gains in another scalar.
template <class NewScalar, class Scalar>
std::array<PidGainsTpl<NewScalar>, 3> cast_gains(const std::array<PidGainsTpl<Scalar>, 3>& gains) {
  return {gains[0].template cast<NewScalar>(), gains[1].template cast<NewScalar>(),
          gains[2].template cast<NewScalar>()};
}

template <class Scalar>
class JointPidTpl {
 public:
  JointPidTpl() = default;
  explicit JointPidTpl(const std::array<PidGainsTpl<Scalar>, 3>& gains) : gains_(gains) {}

  void reset() {
    integral_.setZero();
    derivative_.setZero();
    last_measurement_.setZero();
    initialised_ = false;
  }

  /// One control period. `reference`, `measurement` in m (slider heights),
  /// `reference_rate` m/s (used as velocity feed-forward of the D term:
  /// −K_d (ẏ_f − ṙ)), `feedforward` N, `dt` s > 0. Returns the force, N.
  Vec3<Scalar> update(const Vec3<Scalar>& reference, const Vec3<Scalar>& reference_rate,
                      const Vec3<Scalar>& measurement, const Vec3<Scalar>& feedforward, Scalar dt) {
    using std::exp;
    if (!initialised_) {
      last_measurement_ = measurement;
      derivative_ = reference_rate;
      initialised_ = true;
    }
    Vec3<Scalar> u;
    for (int i = 0; i < 3; ++i) {
      const PidGainsTpl<Scalar>& g = gains_[i];
      const Scalar e = reference[i] - measurement[i];
      const Scalar raw_rate = (measurement[i] - last_measurement_[i]) / dt;
      // Exact discretisation of the first-order low-pass.
      const Scalar a = g.derivative_filter_s > Scalar(0) ? exp(-dt / g.derivative_filter_s) : Scalar(0);
      derivative_[i] = a * derivative_[i] + (Scalar(1) - a) * raw_rate;
      const Scalar p_term = g.kp * e;
      const Scalar d_term = -g.kd * (derivative_[i] - reference_rate[i]);
      const Scalar candidate_integral = integral_[i] + g.ki * e * dt;
      const Scalar unsaturated = p_term + candidate_integral + d_term + feedforward[i];
      const bool saturated_high = unsaturated > g.output_limit && e > Scalar(0);
      const bool saturated_low = unsaturated < -g.output_limit && e < Scalar(0);
      if (!saturated_high && !saturated_low) {
        integral_[i] = std::clamp(candidate_integral, -g.integral_limit, g.integral_limit);
      }
      u[i] = std::clamp(p_term + integral_[i] + d_term + feedforward[i], -g.output_limit, g.output_limit);
    }
    last_measurement_ = measurement;
    return u;
  }

  const Vec3<Scalar>& integral() const { return integral_; }
  const Vec3<Scalar>& filtered_rate() const { return derivative_; }

 private:
  std::array<PidGainsTpl<Scalar>, 3> gains_{};
  Vec3<Scalar> integral_{Vec3<Scalar>::Zero()};
  Vec3<Scalar> derivative_{Vec3<Scalar>::Zero()};
  Vec3<Scalar> last_measurement_{Vec3<Scalar>::Zero()};
  bool initialised_{false};
};
using JointPid = JointPidTpl<double>;

}  // namespace pkm::control
