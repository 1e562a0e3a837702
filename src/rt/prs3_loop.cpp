/// \file prs3_loop.cpp
/// The 3-PRS control cycle; equations in prs3_loop.hpp and docs/control.md.
#include "pkm/rt/prs3_loop.hpp"

#include <cmath>

#include "pkm/control/feedback_linearization.hpp"
#include "pkm/core/friction.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::rt {

Prs3ControlLoop::Prs3ControlLoop(const prs3::Model<double>& controller_model, const LoopConfig& config)
    : ControlLoop(config, controller_model.parameters().actuator), model_(controller_model) {
  validate_loop_config(config, "3-PRS", /*supports_task_space_laws=*/true);
  estimator_ = control::Prs3StateEstimator(model_, config.estimator);
  pid_ = control::JointPid(config.pid);
  outer_ = control::JointSpaceOuterLoop(config.computed_torque);
  smc_ = control::SlidingModeOuterLoop(config.sliding_mode);
}

control::TrajectorySample Prs3ControlLoop::reference(double t_s, const Vec3<double>& q0) const {
  if (config_.controller == ControllerKind::kDecoupling) {
    // Three exact double integrators from rest at q₀ (Huang 2025 eq. (42)–(45)).
    control::TrajectorySample s;
    s.q = q0 + 0.5 * t_s * t_s * config_.virtual_input;
    s.qd = t_s * config_.virtual_input;
    s.qdd = config_.virtual_input;
    return s;
  }
  return config_.trajectory.sample(t_s);
}

std::optional<TrajectoryViolation> Prs3ControlLoop::find_workspace_violation(double duration_s,
                                                                             const Vec3<double>& q0) const {
  prs3::Configuration<double> cfg;
  prs3::VelocityKinematics<double> vel;
  prs3::DynamicsData<double> data;
  const auto v = first_violation(duration_s, [&](double t) -> std::optional<TrajectoryViolation> {
    const control::TrajectorySample ref = reference(t, q0);
    if (!ref.q.allFinite()) return TrajectoryViolation{t, "the reference pose is not finite"};
    const prs3::WorkspaceCheck w = prs3::check_pose(model_, ref.q, cfg, vel);
    if (!w.reachable()) return TrajectoryViolation{t, prs3::describe(w)};
    if (auto why = stroke_violation(cfg.h_m)) return TrajectoryViolation{t, *why};
    if (auto why = speed_violation(vel.J_h_q * ref.qd)) return TrajectoryViolation{t, *why};
    // The safety envelope: the forces that follow the reference exactly.
    Vec3<double> F;
    if (prs3::compute_inverse_dynamics(model_, ref.q, ref.qd, ref.qdd, prs3::PlatformWrench<double>{}, data, F) !=
        KinematicsStatus::kOk) {
      return TrajectoryViolation{t, "inverse dynamics of the reference failed"};
    }
    if (auto why = force_violation(F)) return TrajectoryViolation{t, *why};
    return std::nullopt;
  });
  if (v) return v;
  const prs3::WorkspaceCheck w0 = prs3::check_pose(model_, q0, cfg, vel);
  if (!w0.reachable()) return TrajectoryViolation{0.0, "start pose: " + prs3::describe(w0)};
  return std::nullopt;
}

void Prs3ControlLoop::start(const SensorFrame& sensors, Nanoseconds t0_ns) {
  reset_common(t0_ns);
  pid_.reset();
  outer_.reset();
  smc_.reset();
  const Vec3<double> h0 = heights(sensors);
  if (!h0.allFinite()) {
    stop_reason_ |= kStopNonFiniteInput;
    return;
  }
  estimator_.reset(h0);
  // One update at the start pose converges the FK: q₀ is the measured pose.
  if (estimator_.update(h0, to_seconds(config_.period_ns)) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return;
  }
  q0_ = estimator_.q();
}

const Vec3<double>& Prs3ControlLoop::step(const SensorFrame& sensors, Nanoseconds now_ns) {
  const auto [dt, t] = begin_step(now_ns);
  CycleRecord& r = record_;
  const control::TrajectorySample ref = reference(t);
  r.q_ref = ref.q;
  if (stopped()) return output_stopped();

  // 1. Sensors → state.
  Vec3<double> h;
  if (!measure_heights(sensors, h)) return output_stopped();
  if (estimator_.update(h, dt) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return output_stopped();
  }
  const Vec3<double>& q = estimator_.q();
  Vec3<double> qd = estimator_.qd();
  Vec3<double> hd = estimator_.hd();
  if (sensors.use_rates) hd = sensors.hd_m_s;
  if (!check_speed(hd)) return output_stopped();
  // The joint-space laws act on the measured heights with the α–β filter, on
  // the estimated ones (now, across the feedback latency) with the observer.
  const Vec3<double> h_state = estimator_.uses_model() ? estimator_.h() : h;

  // 2. Model terms at the estimate and the reference.
  if (prs3::compute_dynamics_terms(model_, q, qd, data_) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return output_stopped();
  }
  if (sensors.use_rates) {
    qd = data_.vel.J_h_q.inverse() * hd;
    if (prs3::compute_dynamics_terms(model_, q, qd, data_) != KinematicsStatus::kOk) {
      stop_reason_ |= kStopEstimator;
      return output_stopped();
    }
  }
  const bool ref_ok = prs3::compute_dynamics_terms(model_, ref.q, ref.qd, data_ref_) == KinematicsStatus::kOk;
  const Vec3<double> h_ref = ref_ok ? data_ref_.config.h_m : h_state;
  const Vec3<double> hd_ref = ref_ok ? Vec3<double>(data_ref_.vel.J_h_q * ref.qd) : Vec3<double>::Zero();
  const Vec3<double> hdd_ref =
      ref_ok ? Vec3<double>(data_ref_.vel.J_h_q * ref.qdd + data_ref_.rates.hdd_bias) : Vec3<double>::Zero();
  r.h_ref_m = h_ref;
  r.q = q;
  r.error = q - ref.q;

  // 3. Controller. d̂: the observer's estimate of the slider acceleration the
  // model misses (zero unless estimated), subtracted from v when asked.
  const Vec3<double>& d_hat = estimator_.joints().observer().disturbance();
  Vec3<double> F = Vec3<double>::Zero();
  switch (config_.controller) {
    case ControllerKind::kJointPid: {
      Vec3<double> ff = Vec3<double>::Zero();
      if (config_.gravity_feedforward) ff = data_.vel.J_h_q.transpose().inverse() * data_.G;
      F = pid_.update(h_ref, hd_ref, h_state, ff, dt);
      break;
    }
    case ControllerKind::kComputedTorque: {
      Vec3<double> v = outer_.update(h_state, hd, h_ref, hd_ref, hdd_ref, dt);
      if (config_.disturbance_compensation) v -= d_hat;
      F = control::prs3_joint_space_forces(data_, v);
      break;
    }
    case ControllerKind::kSlidingMode: {
      Vec3<double> v = smc_.update(q, qd, ref.q, ref.qd, ref.qdd, dt);
      r.surface = smc_.surface();
      if (config_.disturbance_compensation) v -= data_.vel.J_h_q.inverse() * d_hat;
      F = control::feedback_linearizing_forces(data_, v);
      break;
    }
    case ControllerKind::kDecoupling: {
      Vec3<double> v = config_.virtual_input;
      if (config_.disturbance_compensation) v -= data_.vel.J_h_q.inverse() * d_hat;
      F = control::feedback_linearizing_forces(data_, v);
      break;
    }
  }
  if (config_.friction_feedforward) {
    const auto& fr = model_.parameters().friction.prismatic;
    for (int i = 0; i < 3; ++i) F[i] += friction_force(fr, hd_ref[i], 0.0);
  }

  // 4. Limits, torque, record (non-finite → safe stop).
  const Vec3<double>& command = finish_step(F, h, dt);

  // 5. The observer predicts the next period with the model's acceleration
  // for the command applied (its friction included, at the estimated rates).
  if (estimator_.uses_model()) {
    Vec3<double> F_net = command;
    const auto& fr = model_.parameters().friction.prismatic;
    for (int i = 0; i < 3; ++i) F_net[i] -= friction_force(fr, hd[i], 0.0);
    estimator_.set_applied_acceleration(prs3::joint_space_accelerations(data_, F_net));
  }
  return command;
}

}  // namespace pkm::rt
