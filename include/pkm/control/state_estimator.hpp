#pragma once
/// \file state_estimator.hpp
/// From what a real machine measures to the 3-PRS controller's state: encoder
/// counts → slider heights (core/actuator.hpp) → (h, ḣ) → forward kinematics
/// (warm-started) → (z, α, β), q̇ = J_h⁻¹ ḣ (docs/control.md, "State
/// estimation"). The joint states come from one of two estimators
/// (EstimatorKind, the run file's `estimator.type`):
///  - kAlphaBeta: the per-slider α–β tracking filter (alpha_beta_filter.hpp)
///    for ḣ; the pose from the measured heights;
///  - kModelObserver: the model-based observer (model_observer.hpp), which
///    predicts with the model's acceleration for the applied forces (the loop
///    hands it over: set_applied_acceleration) and may look across one period
///    of feedback latency; the pose from the estimated heights.
/// Allocation-free, Scalar-templated (`Prs3StateEstimator` is the double one).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "pkm/control/joint_state_estimator.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/forward_kinematics.hpp"

namespace pkm::control {

/// Counts → h lives with the actuator (core/actuator.hpp); reachable here as before.
using pkm::slider_height_from_counts;

template <class Scalar>
class Prs3StateEstimatorTpl {
 public:
  Prs3StateEstimatorTpl() = default;
  Prs3StateEstimatorTpl(const prs3::Model<Scalar>& model, const EstimatorConfigTpl<Scalar>& config)
      : model_(&model), joints_(config) {}

  /// Starts the estimator at rest at the heights h0 (e.g. the first reading).
  void reset(const Vec3<Scalar>& h0) {
    joints_.reset(h0);
    initialised_ = true;
    q_ = prs3::forward_kinematics_cold_start(*model_, h0);
  }

  /// One update with measured slider heights. Returns the FK status; on
  /// failure the previous estimate is held (the caller decides to stop).
  [[nodiscard]] KinematicsStatus update(const Vec3<Scalar>& h_measured, Scalar dt) {
    if (!h_measured.allFinite()) return KinematicsStatus::kNonFiniteInput;
    if (!initialised_) reset(h_measured);
    joints_.update(h_measured, dt);
    // The pose from the measured heights with the α–β filter (FK is exact);
    // from the estimated ones with the observer (filtered, and with latency
    // the measured heights are a period old).
    const Vec3<Scalar>& h_pose = joints_.uses_model() ? joints_.h() : h_measured;
    if (!h_pose.allFinite()) return KinematicsStatus::kNonFiniteInput;
    const FkReport rep = prs3::compute_forward_kinematics(*model_, h_pose, q_, config_fk_, J_h_q_, fk_options());
    last_fk_ = rep;
    if (rep.status != KinematicsStatus::kOk) return rep.status;
    q_ = config_fk_.q;
    qd_ = J_h_q_.inverse() * joints_.hd();
    return KinematicsStatus::kOk;
  }

  const Vec3<Scalar>& q() const { return q_; }
  const Vec3<Scalar>& qd() const { return qd_; }
  /// Estimated heights (the α–β filter's smoothed ones, or the observer's now).
  const Vec3<Scalar>& h() const { return joints_.h(); }
  const Vec3<Scalar>& hd() const { return joints_.hd(); }
  /// kModelObserver: ḧ_model for the command just applied (the next prediction).
  void set_applied_acceleration(const Vec3<Scalar>& hdd_model) { joints_.set_applied_acceleration(hdd_model); }
  bool uses_model() const { return joints_.uses_model(); }
  const JointStateEstimatorTpl<Scalar>& joints() const { return joints_; }
  const prs3::Configuration<Scalar>& configuration() const { return config_fk_; }
  const prs3::BasicForwardKinematicsReport<Real<Scalar>>& last_fk() const { return last_fk_; }

 private:
  using FkReport = prs3::BasicForwardKinematicsReport<Real<Scalar>>;
  /// The estimator's FK settings: the library's defaults in double; in a
  /// lower precision Newton runs to the precision's rounding floor
  /// (tolerance_ulps = 1; FK's floor rule stops it there): the default
  /// 8 ulps let a float pose settle up to 0.8 µm from the double one, and a
  /// sliding surface with a sign function turns that into different
  /// switching (docs/firmware.md, "Closed loop in float").
  static constexpr prs3::BasicForwardKinematicsOptions<Real<Scalar>> fk_options() {
    prs3::BasicForwardKinematicsOptions<Real<Scalar>> options;
    if constexpr (!std::is_same_v<Real<Scalar>, double>) options.tolerance_ulps = 1;
    return options;
  }

  const prs3::Model<Scalar>* model_{nullptr};
  prs3::Configuration<Scalar> config_fk_{};
  Mat3<Scalar> J_h_q_{Mat3<Scalar>::Identity()};
  FkReport last_fk_{};
  JointStateEstimatorTpl<Scalar> joints_{};
  Vec3<Scalar> q_{Vec3<Scalar>::Zero()}, qd_{Vec3<Scalar>::Zero()};
  bool initialised_{false};
};
using Prs3StateEstimator = Prs3StateEstimatorTpl<double>;

}  // namespace pkm::control
