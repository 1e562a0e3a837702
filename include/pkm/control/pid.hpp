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
/// Allocation-free; update() is O(1) per axis.

#include <algorithm>
#include <array>
#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm::control {

struct PidGains {
  double kp{0};               ///< N/m
  double ki{0};               ///< N/(m·s)
  double kd{0};               ///< N·s/m
  double derivative_filter_s{0.002};  ///< T_f of the derivative low-pass (0: raw difference)
  double output_limit{INFINITY};      ///< |u| bound used for anti-windup, N
  double integral_limit{INFINITY};    ///< |K_i ∫e| bound, N
};

class JointPid {
 public:
  JointPid() = default;
  explicit JointPid(const std::array<PidGains, 3>& gains) : gains_(gains) {}

  void reset() {
    integral_.setZero();
    derivative_.setZero();
    last_measurement_.setZero();
    initialised_ = false;
  }

  /// One control period. `reference`, `measurement` in m (slider heights),
  /// `reference_rate` m/s (used as velocity feed-forward of the D term:
  /// −K_d (ẏ_f − ṙ)), `feedforward` N, `dt` s > 0. Returns the force, N.
  Vec3<double> update(const Vec3<double>& reference, const Vec3<double>& reference_rate,
                      const Vec3<double>& measurement, const Vec3<double>& feedforward, double dt) {
    if (!initialised_) {
      last_measurement_ = measurement;
      derivative_ = reference_rate;
      initialised_ = true;
    }
    Vec3<double> u;
    for (int i = 0; i < 3; ++i) {
      const PidGains& g = gains_[i];
      const double e = reference[i] - measurement[i];
      const double raw_rate = (measurement[i] - last_measurement_[i]) / dt;
      // Exact discretisation of the first-order low-pass.
      const double a = g.derivative_filter_s > 0 ? std::exp(-dt / g.derivative_filter_s) : 0.0;
      derivative_[i] = a * derivative_[i] + (1 - a) * raw_rate;
      const double p_term = g.kp * e;
      const double d_term = -g.kd * (derivative_[i] - reference_rate[i]);
      const double candidate_integral = integral_[i] + g.ki * e * dt;
      const double unsaturated = p_term + candidate_integral + d_term + feedforward[i];
      const bool saturated_high = unsaturated > g.output_limit && e > 0;
      const bool saturated_low = unsaturated < -g.output_limit && e < 0;
      if (!saturated_high && !saturated_low) {
        integral_[i] = std::clamp(candidate_integral, -g.integral_limit, g.integral_limit);
      }
      u[i] = std::clamp(p_term + integral_[i] + d_term + feedforward[i], -g.output_limit, g.output_limit);
    }
    last_measurement_ = measurement;
    return u;
  }

  const Vec3<double>& integral() const { return integral_; }
  const Vec3<double>& filtered_rate() const { return derivative_; }

 private:
  std::array<PidGains, 3> gains_{};
  Vec3<double> integral_{Vec3<double>::Zero()};
  Vec3<double> derivative_{Vec3<double>::Zero()};
  Vec3<double> last_measurement_{Vec3<double>::Zero()};
  bool initialised_{false};
};

}  // namespace pkm::control
