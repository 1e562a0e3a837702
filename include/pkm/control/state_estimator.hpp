#pragma once
/// \file state_estimator.hpp
/// From what a real machine measures to the 3-PRS controller's state: encoder
/// counts → slider heights (core/actuator.hpp) → forward kinematics
/// (warm-started) → (z, α, β); rates by the per-slider α–β tracking filter on
/// h (alpha_beta_filter.hpp), then q̇ = J_h⁻¹ ḣ (docs/control.md).
/// Allocation-free.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "pkm/control/alpha_beta_filter.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/forward_kinematics.hpp"

namespace pkm::control {

struct EstimatorConfig {
  double bandwidth_rad_s{300.0};  ///< α–β filter bandwidth ω
};

/// Counts → h lives with the actuator (core/actuator.hpp); reachable here as before.
using pkm::slider_height_from_counts;

class Prs3StateEstimator {
 public:
  Prs3StateEstimator() = default;
  Prs3StateEstimator(const prs3::Model<double>& model, const EstimatorConfig& config)
      : model_(&model), filter_(config.bandwidth_rad_s) {}

  /// Starts the filter at the pose q0 (e.g. the FK of the first reading).
  void reset(const Vec3<double>& h0) {
    filter_.reset(h0);
    initialised_ = true;
    q_ = prs3::forward_kinematics_cold_start(*model_, h0);
  }

  /// One update with measured slider heights. Returns the FK status; on
  /// failure the previous estimate is held (the caller decides to stop).
  [[nodiscard]] KinematicsStatus update(const Vec3<double>& h_measured, double dt) {
    if (!h_measured.allFinite()) return KinematicsStatus::kNonFiniteInput;
    if (!initialised_) reset(h_measured);
    filter_.update(h_measured, dt);
    // Pose from the measured heights (not the filtered ones: FK is exact).
    const prs3::ForwardKinematicsReport rep =
        prs3::compute_forward_kinematics(*model_, h_measured, q_, config_fk_, J_h_q_);
    last_fk_ = rep;
    if (rep.status != KinematicsStatus::kOk) return rep.status;
    q_ = config_fk_.q;
    qd_ = J_h_q_.inverse() * filter_.rate();
    return KinematicsStatus::kOk;
  }

  const Vec3<double>& q() const { return q_; }
  const Vec3<double>& qd() const { return qd_; }
  const Vec3<double>& h() const { return filter_.position(); }
  const Vec3<double>& hd() const { return filter_.rate(); }
  const prs3::Configuration<double>& configuration() const { return config_fk_; }
  const prs3::ForwardKinematicsReport& last_fk() const { return last_fk_; }

 private:
  const prs3::Model<double>* model_{nullptr};
  prs3::Configuration<double> config_fk_{};
  Mat3<double> J_h_q_{Mat3<double>::Identity()};
  prs3::ForwardKinematicsReport last_fk_{};
  AlphaBetaFilter<double> filter_{};
  Vec3<double> q_{Vec3<double>::Zero()}, qd_{Vec3<double>::Zero()};
  bool initialised_{false};
};

}  // namespace pkm::control
