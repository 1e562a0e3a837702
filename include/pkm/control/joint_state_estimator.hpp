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
/// loop uses this alone. Allocation-free.

#include <cstdint>

#include "pkm/control/alpha_beta_filter.hpp"
#include "pkm/control/model_observer.hpp"
#include "pkm/core/types.hpp"

namespace pkm::control {

enum class EstimatorKind : std::uint8_t {
  kAlphaBeta,      ///< α–β filter on the measured heights (no model)
  kModelObserver,  ///< model-based observer (model_observer.hpp)
};

struct EstimatorConfig {
  double bandwidth_rad_s{300.0};     ///< ω of either estimator: error poles at e^{−ω T}
  EstimatorKind kind{EstimatorKind::kAlphaBeta};
  bool estimate_disturbance{false};  ///< kModelObserver: + the acceleration the model misses
  int latency_periods{0};            ///< kModelObserver: the feedback is this many periods old (0 or 1)

  ModelObserverConfig observer() const { return {bandwidth_rad_s, estimate_disturbance, latency_periods}; }
};

/// The state estimator's estimates of (h, ḣ) from the measured heights, either kind.
class JointStateEstimator {
 public:
  JointStateEstimator() = default;
  explicit JointStateEstimator(const EstimatorConfig& config)
      : kind_(config.kind), filter_(config.bandwidth_rad_s), observer_(config.observer()) {}

  void reset(const Vec3<double>& h0) {
    filter_.reset(h0);
    observer_.reset(h0);
  }
  void update(const Vec3<double>& h_measured, double dt_s) {
    if (kind_ == EstimatorKind::kModelObserver) {
      observer_.correct(h_measured, dt_s);
    } else {
      filter_.update(h_measured, dt_s);
    }
  }
  /// kModelObserver: ḧ_model for the command just applied; ignored by the α–β filter.
  void set_applied_acceleration(const Vec3<double>& hdd_model) { observer_.set_applied_acceleration(hdd_model); }

  bool uses_model() const { return kind_ == EstimatorKind::kModelObserver; }
  EstimatorKind kind() const { return kind_; }
  const Vec3<double>& h() const { return uses_model() ? observer_.h() : filter_.position(); }
  const Vec3<double>& hd() const { return uses_model() ? observer_.hd() : filter_.rate(); }
  const ModelObserver<double>& observer() const { return observer_; }

 private:
  EstimatorKind kind_{EstimatorKind::kAlphaBeta};
  AlphaBetaFilter<double> filter_{};
  ModelObserver<double> observer_{};
};

}  // namespace pkm::control
