/// \file control_loop.cpp
#include "pkm/rt/control_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pkm::rt {

namespace {

void require(bool ok, const std::string& key, const std::string& reason) {
  if (!ok) throw std::invalid_argument("controller." + key + ": " + reason);
}

}  // namespace

void validate_loop_config(const LoopConfig& c, std::string_view mechanism, bool supports_task_space_laws) {
  require(c.period_ns > 0, "rate", "the period must be > 0");
  require(c.stall_timeout_ns > 0, "watchdog_timeout", "must be > 0");
  if (!supports_task_space_laws && needs_task_space_model(c.controller)) {
    require(false, "type",
            "'" + std::string(to_string(c.controller)) + "' is implemented for the 3-PRS only; the " +
                std::string(mechanism) + " takes joint_pid or computed_torque");
  }
  const control::EstimatorConfig& est = c.estimator;
  if (!(est.bandwidth_rad_s > 0) || !std::isfinite(est.bandwidth_rad_s)) {
    throw std::invalid_argument("estimator.bandwidth: must be a finite number > 0 (rad/s)");
  }
  if (est.latency_periods != 0 && est.latency_periods != 1) {
    throw std::invalid_argument("estimator.latency_periods: must be 0 or 1");
  }
  if (est.kind == control::EstimatorKind::kAlphaBeta && (est.estimate_disturbance || est.latency_periods != 0)) {
    throw std::invalid_argument("estimator: disturbance and latency_periods apply to type model_observer only");
  }
  if (c.disturbance_compensation) {
    require(c.controller != ControllerKind::kJointPid, "disturbance_compensation",
            "applies to the model-based laws (computed_torque, sliding_mode, decoupling), not joint_pid");
    require(c.estimator.kind == control::EstimatorKind::kModelObserver && c.estimator.estimate_disturbance,
            "disturbance_compensation", "needs estimator: {type: model_observer, disturbance: true}");
  }
  switch (c.controller) {
    case ControllerKind::kComputedTorque:
      if (const auto why = control::check_hurwitz(c.computed_torque)) {
        require(false, "gains", "not Hurwitz: " + *why);
      }
      break;
    case ControllerKind::kSlidingMode:
      for (int i = 0; i < 3; ++i) {
        const std::string axis = " (axis " + std::to_string(i + 1) + ")";
        require(c.sliding_mode.c[i] > 0, "c", "must be > 0" + axis);
        require(c.sliding_mode.epsilon[i] >= 0, "epsilon", "must be >= 0" + axis);
        require(c.sliding_mode.kappa[i] >= 0, "kappa", "must be >= 0" + axis);
        require(c.sliding_mode.boundary_layer[i] >= 0, "boundary_layer", "must be >= 0" + axis);
      }
      break;
    case ControllerKind::kJointPid:
      for (int i = 0; i < 3; ++i) {
        const auto& g = c.pid[i];
        const std::string axis = " (slider " + std::to_string(i + 1) + ")";
        require(g.kp >= 0 && g.ki >= 0 && g.kd >= 0, "pid", "gains must be >= 0" + axis);
        require(g.kp > 0 || g.ki > 0 || g.kd > 0, "pid", "all gains are zero" + axis);
      }
      break;
    case ControllerKind::kDecoupling:
      require(c.virtual_input.allFinite(), "virtual_input", "must be finite");
      break;
  }
}

std::string_view to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kJointPid: return "joint_pid";
    case ControllerKind::kComputedTorque: return "computed_torque";
    case ControllerKind::kSlidingMode: return "sliding_mode";
    case ControllerKind::kDecoupling: return "decoupling";
  }
  return "unknown";
}

std::string_view stop_reason_name(std::uint16_t bit) {
  switch (bit) {
    case kStopNone: return "none";
    case kStopNonFiniteInput: return "non-finite sensor value";
    case kStopNonFiniteOutput: return "non-finite controller output";
    case kStopEstimator: return "state estimator (forward kinematics) failed";
    case kStopWatchdog: return "watchdog: loop stalled";
    case kStopOverrun: return "overrun (policy stop)";
    case kStopPlant: return "plant fault";
    case kStopRequested: return "stop requested";
    case kStopStroke: return "slider outside its stroke";
    case kStopSpeed: return "slider speed above its limit";
    default: return "several reasons";
  }
}

}  // namespace pkm::rt
