#pragma once
/// \file state_estimator.hpp
/// From what a real machine measures to the controller's state: encoder
/// counts → slider heights → forward kinematics (warm-started) → (z, α, β);
/// rates by a per-slider α–β tracking filter on h (a steady-state kinematic
/// Kalman filter: predict h⁺ = h + ḣ dt, correct h += a r, ḣ += (b/dt) r with
/// the residual r = h_meas − h⁺), then q̇ = J_h⁻¹ ḣ. The gains place both poles
/// of the error dynamics z² − (2 − a − b) z + (1 − a) at p = e^{−ω dt}
/// (critically damped, bandwidth ω): a = 1 − p², b = (1 − p)² (docs/control.md).
/// Allocation-free.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/forward_kinematics.hpp"

namespace pkm::control {

struct EstimatorConfig {
  double bandwidth_rad_s{300.0};  ///< α–β filter bandwidth ω
};

/// Slider height (m) from encoder counts: h = counts · P / counts_per_rev + offset.
inline double slider_height_from_counts(std::int64_t counts, double screw_lead_m, double counts_per_rev,
                                        double offset_m) {
  return static_cast<double>(counts) * screw_lead_m / counts_per_rev + offset_m;
}

class Prs3StateEstimator {
 public:
  Prs3StateEstimator() = default;
  Prs3StateEstimator(const prs3::Model<double>& model, const EstimatorConfig& config)
      : model_(&model), config_(config) {}

  /// Starts the filter at the pose q0 (e.g. the FK of the first reading).
  void reset(const Vec3<double>& h0) {
    h_ = h0;
    hd_.setZero();
    initialised_ = true;
    q_ = prs3::forward_kinematics_cold_start(*model_, h0);
  }

  /// One update with measured slider heights. Returns the FK status; on
  /// failure the previous estimate is held (the caller decides to stop).
  KinematicsStatus update(const Vec3<double>& h_measured, double dt) {
    if (!h_measured.allFinite()) return KinematicsStatus::kNonFiniteInput;
    if (!initialised_) reset(h_measured);
    const double p = std::exp(-config_.bandwidth_rad_s * dt);
    const double a = 1 - p * p;
    const double b = (1 - p) * (1 - p);
    const Vec3<double> predicted = h_ + hd_ * dt;
    const Vec3<double> residual = h_measured - predicted;
    h_ = predicted + a * residual;
    hd_ += (b / dt) * residual;
    // Pose from the measured heights (not the filtered ones: FK is exact).
    const prs3::ForwardKinematicsReport rep =
        prs3::compute_forward_kinematics(*model_, h_measured, q_, config_fk_, J_h_q_);
    last_fk_ = rep;
    if (rep.status != KinematicsStatus::kOk) return rep.status;
    q_ = config_fk_.q;
    qd_ = J_h_q_.inverse() * hd_;
    return KinematicsStatus::kOk;
  }

  const Vec3<double>& q() const { return q_; }
  const Vec3<double>& qd() const { return qd_; }
  const Vec3<double>& h() const { return h_; }
  const Vec3<double>& hd() const { return hd_; }
  const prs3::Configuration<double>& configuration() const { return config_fk_; }
  const prs3::ForwardKinematicsReport& last_fk() const { return last_fk_; }

 private:
  const prs3::Model<double>* model_{nullptr};
  EstimatorConfig config_{};
  prs3::Configuration<double> config_fk_{};
  Mat3<double> J_h_q_{Mat3<double>::Identity()};
  prs3::ForwardKinematicsReport last_fk_{};
  Vec3<double> h_{Vec3<double>::Zero()}, hd_{Vec3<double>::Zero()};
  Vec3<double> q_{Vec3<double>::Zero()}, qd_{Vec3<double>::Zero()};
  bool initialised_{false};
};

}  // namespace pkm::control
