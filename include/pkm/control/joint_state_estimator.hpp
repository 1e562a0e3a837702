#pragma once
/// \file joint_state_estimator.hpp
/// The joint part of the state estimator both mechanisms' loops share: the
/// slider heights and rates (h, ḣ) from the measured heights, by one of two
/// estimators (the run file's `estimator.type`, docs/control.md "State
/// estimation"):
///  - kAlphaBeta: the per-slider α–β tracking filter (alpha_beta_filter.hpp);
///  - kModelObserver: the model-based observer (model_observer.hpp), fed by the
///    loop with the model's acceleration for the command it applied.
/// The 3-PRS adds forward kinematics on top (state_estimator.hpp); the delta
/// loop uses this alone. Allocation-free, Scalar-templated (`JointStateEstimator`
/// is the double instantiation).

#include <cstdint>

#include "pkm/control/alpha_beta_filter.hpp"
#include "pkm/control/model_observer.hpp"
#include "pkm/core/types.hpp"

namespace pkm::control {

enum class EstimatorKind : std::uint8_t {
  kAlphaBeta,      ///< α–β filter on the measured heights (no model)
  kModelObserver,  ///< model-based observer (model_observer.hpp)
};

template <class Scalar>
struct EstimatorConfigTpl {
  Scalar bandwidth_rad_s{Scalar(300)};  ///< ω of either estimator: error poles at e^{−ω T}
  EstimatorKind kind{EstimatorKind::kAlphaBeta};
  bool estimate_disturbance{false};  ///< kModelObserver: + the acceleration the model misses
  int latency_periods{0};            ///< kModelObserver: the feedback is this many periods old (0 or 1)

  ModelObserverConfigTpl<Scalar> observer() const { return {bandwidth_rad_s, estimate_disturbance, latency_periods}; }
  template <class NewScalar>
  EstimatorConfigTpl<NewScalar> cast() const {
    return {NewScalar(bandwidth_rad_s), kind, estimate_disturbance, latency_periods};
  }
};
using EstimatorConfig = EstimatorConfigTpl<double>;

/// The state estimator's estimates of (h, ḣ) from the measured heights, either kind.
template <class Scalar>
class JointStateEstimatorTpl {
 public:
  JointStateEstimatorTpl() = default;
  explicit JointStateEstimatorTpl(const EstimatorConfigTpl<Scalar>& config)
      : kind_(config.kind), filter_(config.bandwidth_rad_s), observer_(config.observer()) {}

  void reset(const Vec3<Scalar>& h0) {
    filter_.reset(h0);
    observer_.reset(h0);
  }
  void update(const Vec3<Scalar>& h_measured, Scalar dt_s) {
    if (kind_ == EstimatorKind::kModelObserver) {
      observer_.correct(h_measured, dt_s);
    } else {
      filter_.update(h_measured, dt_s);
    }
  }
  /// kModelObserver: ḧ_model for the command just applied; ignored by the α–β filter.
  void set_applied_acceleration(const Vec3<Scalar>& hdd_model) { observer_.set_applied_acceleration(hdd_model); }

  bool uses_model() const { return kind_ == EstimatorKind::kModelObserver; }
  EstimatorKind kind() const { return kind_; }
  const Vec3<Scalar>& h() const { return uses_model() ? observer_.h() : filter_.position(); }
  const Vec3<Scalar>& hd() const { return uses_model() ? observer_.hd() : filter_.rate(); }
  const ModelObserver<Scalar>& observer() const { return observer_; }

 private:
  EstimatorKind kind_{EstimatorKind::kAlphaBeta};
  AlphaBetaFilter<Scalar> filter_{};
  ModelObserver<Scalar> observer_{};
};
using JointStateEstimator = JointStateEstimatorTpl<double>;

}  // namespace pkm::control
