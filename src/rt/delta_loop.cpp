/// \file delta_loop.cpp
/// The linear-delta control cycle; equations in delta_loop.hpp and docs/control.md.
#include "pkm/rt/delta_loop.hpp"

#include <cmath>

#include "pkm/delta/workspace.hpp"

namespace pkm::rt {

DeltaControlLoop::DeltaControlLoop(const delta::Model<double>& controller_model, const LoopConfig& config,
                                   delta::DeltaDynamicsModel dynamics)
    : ControlLoop(config, controller_model.parameters().actuator),
      model_(controller_model),
      dynamics_(dynamics),
      estimator_(config.estimator) {
  validate_loop_config(config, "linear delta", /*supports_task_space_laws=*/false);
  pid_ = control::JointPid(config.pid);
  outer_ = control::JointSpaceOuterLoop(config.computed_torque);
}

std::optional<TrajectoryViolation> DeltaControlLoop::find_workspace_violation(double duration_s) const {
  delta::Configuration<double> cfg;
  delta::VelocityKinematics<double> vel;
  delta::DeltaDynamicsData<double> data;
  return first_violation(duration_s, [&](double t) -> std::optional<TrajectoryViolation> {
    const control::TrajectorySample ref = config_.trajectory.sample(t);
    if (!ref.q.allFinite()) return TrajectoryViolation{t, "the reference position is not finite"};
    const delta::WorkspaceCheck w = delta::check_position(model_, ref.q, cfg, vel);
    if (!w.reachable()) return TrajectoryViolation{t, delta::describe(w)};
    if (auto why = stroke_violation(cfg.h_m)) return TrajectoryViolation{t, *why};
    if (auto why = speed_violation(vel.J_h_p * ref.qd)) return TrajectoryViolation{t, *why};
    // The safety envelope: the forces that follow the reference exactly, on the controller's model.
    Vec3<double> F;
    if (delta::compute_inverse_dynamics(model_, dynamics_, ref.q, ref.qd, ref.qdd, data, F) != KinematicsStatus::kOk) {
      return TrajectoryViolation{t, "inverse dynamics of the reference failed"};
    }
    if (auto why = force_violation(F)) return TrajectoryViolation{t, *why};
    return std::nullopt;
  });
}

void DeltaControlLoop::start(const SensorFrame& sensors, Nanoseconds t0_ns) {
  reset_common(t0_ns);
  pid_.reset();
  outer_.reset();
  const Vec3<double> h0 = heights(sensors);
  estimator_.reset(h0);
  if (!h0.allFinite()) stop_reason_ |= kStopNonFiniteInput;
}

const Vec3<double>& DeltaControlLoop::step(const SensorFrame& sensors, Nanoseconds now_ns) {
  const auto [dt, t] = begin_step(now_ns);
  CycleRecord& r = record_;
  const control::TrajectorySample ref = config_.trajectory.sample(t);
  r.q_ref = ref.q;
  if (stopped()) return output_stopped();

  Vec3<double> h;
  if (!measure_heights(sensors, h)) return output_stopped();
  estimator_.update(h, dt);
  const Vec3<double> hd = sensors.use_rates ? sensors.hd_m_s : estimator_.hd();
  if (!check_speed(hd)) return output_stopped();
  // The state: measured heights with the α–β filter, the observer's estimate
  // (now, across the feedback latency) with the model observer.
  const Vec3<double> h_state = estimator_.uses_model() ? estimator_.h() : h;

  // Forward kinematics and the projected model at the estimated state.
  if (delta::compute_projected_dynamics_at_joints(model_, dynamics_, h_state, hd, data_,
                                                  delta::ProjectedTerms::kJointSpaceForces) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return output_stopped();
  }
  const delta::ProjectedDynamics<double>& pd = data_.projected;
  p_ = data_.state.config.p_WP;
  r.q = p_;
  r.error = p_ - ref.q;

  const bool ref_ok =
      delta::compute_motion_state_at_position(model_, ref.q, ref.qd, ref_state_) == KinematicsStatus::kOk;
  const Vec3<double> h_ref = ref_ok ? ref_state_.config.h_m : h_state;
  const Vec3<double> hd_ref = ref_ok ? ref_state_.rates.hd : Vec3<double>::Zero();
  const Vec3<double> hdd_ref =
      ref_ok ? Vec3<double>(ref_state_.vel.J_h_p * ref.qdd + ref_state_.rates.hdd_bias) : Vec3<double>::Zero();
  r.h_ref_m = h_ref;

  Vec3<double> F;
  if (config_.controller == ControllerKind::kJointPid) {
    const Vec3<double> ff = config_.gravity_feedforward ? pd.g_bar : Vec3<double>::Zero();
    F = pid_.update(h_ref, hd_ref, h_state, ff, dt);
  } else {
    // Minh 2020 eq. (24)/(31) on the projected model: F = M̄ v + C̄ ḣ + ḡ.
    Vec3<double> v = outer_.update(h_state, hd, h_ref, hd_ref, hdd_ref, dt);
    // The observer's estimate of the acceleration the model misses (disturbance_compensation).
    if (config_.disturbance_compensation) v -= estimator_.observer().disturbance();
    F = delta::joint_space_forces(pd, v);
  }
  const Vec3<double>& command = finish_step(F, h, dt);
  // The observer predicts the next period with ḧ = M̄⁻¹(F − C̄ḣ − ḡ) (Minh 2020 eq. (20)).
  if (estimator_.uses_model()) estimator_.set_applied_acceleration(delta::joint_space_accelerations(pd, command));
  return command;
}

}  // namespace pkm::rt
