/// \file prs3_loop.cpp
/// The 3-PRS control cycle; equations in prs3_loop.hpp and docs/control.md.
#include "pkm/rt/prs3_loop.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "pkm/control/feedback_linearization.hpp"
#include "pkm/core/friction.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::rt {

namespace {

void require(bool ok, const std::string& key, const std::string& reason) {
  if (!ok) throw std::invalid_argument("controller." + key + ": " + reason);
}

void validate(const LoopConfig& c) {
  require(c.period_ns > 0, "rate", "the period must be > 0");
  require(c.stall_timeout_ns > 0, "watchdog_timeout", "must be > 0");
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

std::string describe(const prs3::WorkspaceCheck& w) {
  std::string out(prs3::to_string(w.reason));
  if (w.leg >= 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, " on leg %d: %.6g > %.6g limit", w.leg + 1, w.value, w.limit);
    if (w.reason == prs3::Reachability::kSliderBelowStroke) {
      std::snprintf(buf, sizeof buf, " on leg %d: h = %.6g m < %.6g m", w.leg + 1, w.value, w.limit);
    } else if (w.reason == prs3::Reachability::kSliderAboveStroke) {
      std::snprintf(buf, sizeof buf, " on leg %d: h = %.6g m > %.6g m", w.leg + 1, w.value, w.limit);
    } else if (w.reason == prs3::Reachability::kRodAngleLimit) {
      std::snprintf(buf, sizeof buf, " on leg %d: |%.4g°| > %.4g°", w.leg + 1, w.value * 180 / std::numbers::pi,
                    w.limit * 180 / std::numbers::pi);
    }
    out += buf;
  } else if (w.reason == prs3::Reachability::kIllConditioned) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ": rcond %.3g < %.3g", w.value, w.limit);
    out += buf;
  }
  return out;
}

}  // namespace

Prs3ControlLoop::Prs3ControlLoop(const prs3::Model<double>& controller_model, const LoopConfig& config)
    : ControlLoop(config), model_(controller_model) {
  validate(config);
  estimator_ = control::Prs3StateEstimator(model_, config.estimator);
  pid_ = control::JointPid(config.pid);
  outer_ = control::JointSpaceOuterLoop(config.computed_torque);
  smc_ = control::SlidingModeOuterLoop(config.sliding_mode);
  const auto& a = model_.parameters().actuator;
  lead_m_ = a.screw_lead_m;
  counts_per_rev_ = a.encoder_counts_per_rev;
  // Huang 2025 eq. (56): M = F P / (2π η).
  torque_per_force_m_ = a.screw_lead_m / (2 * std::numbers::pi * a.efficiency);
}

control::TrajectorySample Prs3ControlLoop::reference(double t_s) const {
  if (config_.controller == ControllerKind::kDecoupling) {
    // Three exact double integrators from rest at q₀ (Huang 2025 eq. (42)–(45)).
    control::TrajectorySample s;
    s.q = q0_ + 0.5 * t_s * t_s * config_.virtual_input;
    s.qd = t_s * config_.virtual_input;
    s.qdd = config_.virtual_input;
    return s;
  }
  return config_.trajectory.sample(t_s);
}

std::optional<TrajectoryViolation> Prs3ControlLoop::find_workspace_violation(double duration_s,
                                                                             const Vec3<double>& q0) const {
  Prs3ControlLoop probe(*this);
  probe.q0_ = q0;
  prs3::Configuration<double> cfg;
  prs3::VelocityKinematics<double> vel;
  const double dt = to_seconds(config_.period_ns);
  const auto n = static_cast<long>(std::floor(duration_s / dt + 1e-9));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Vec3<double> q = probe.reference(t).q;
    const prs3::WorkspaceCheck w = prs3::check_pose(model_, q, cfg, vel);
    if (!w.reachable()) return TrajectoryViolation{t, describe(w)};
  }
  const prs3::WorkspaceCheck w0 = prs3::check_pose(model_, q0, cfg, vel);
  if (!w0.reachable()) return TrajectoryViolation{0.0, "start pose: " + describe(w0)};
  return std::nullopt;
}

void Prs3ControlLoop::start(const SensorFrame& sensors, Nanoseconds t0_ns) {
  reset_common(t0_ns);
  pid_.reset();
  outer_.reset();
  smc_.reset();
  const Vec3<double> h0 = heights(sensors, lead_m_, counts_per_rev_);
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
  const double dt = begin_cycle(now_ns);
  const double t = to_seconds(now_ns - t0_ns_);
  CycleRecord& r = record_;
  r.cycle = cycle_ - 1;
  r.t_s = t;
  r.limit_flags = 0;
  r.surface.setZero();
  const control::TrajectorySample ref = reference(t);
  r.q_ref = ref.q;
  if (stopped()) return output_stopped();

  // 1. Sensors → state.
  const Vec3<double> h = heights(sensors, lead_m_, counts_per_rev_);
  r.h_m = h;
  if (!h.allFinite() || (sensors.use_rates && !sensors.hd_m_s.allFinite())) {
    stop_reason_ |= kStopNonFiniteInput;
    return output_stopped();
  }
  if (estimator_.update(h, dt) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return output_stopped();
  }
  const Vec3<double>& q = estimator_.q();
  Vec3<double> qd = estimator_.qd();
  Vec3<double> hd = estimator_.hd();
  if (sensors.use_rates) hd = sensors.hd_m_s;

  // 2. Model terms at the estimate and the reference.
  if (prs3::compute_dynamics_terms(model_, q, qd, data_) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return output_stopped();
  }
  if (sensors.use_rates) {
    qd = data_.vel.J_h_q.inverse() * hd;
    prs3::compute_dynamics_terms(model_, q, qd, data_);
  }
  const bool ref_ok = prs3::compute_dynamics_terms(model_, ref.q, ref.qd, data_ref_) == KinematicsStatus::kOk;
  const Vec3<double> h_ref = ref_ok ? data_ref_.config.h_m : h;
  const Vec3<double> hd_ref = ref_ok ? Vec3<double>(data_ref_.vel.J_h_q * ref.qd) : Vec3<double>::Zero();
  const Vec3<double> hdd_ref =
      ref_ok ? Vec3<double>(data_ref_.vel.J_h_q * ref.qdd + data_ref_.rates.hdd_bias) : Vec3<double>::Zero();
  r.h_ref_m = h_ref;
  r.q = q;
  r.error = q - ref.q;

  // 3. Controller.
  Vec3<double> F = Vec3<double>::Zero();
  switch (config_.controller) {
    case ControllerKind::kJointPid: {
      Vec3<double> ff = Vec3<double>::Zero();
      if (config_.gravity_feedforward) ff = data_.vel.J_h_q.transpose().inverse() * data_.G;
      F = pid_.update(h_ref, hd_ref, h, ff, dt);
      break;
    }
    case ControllerKind::kComputedTorque: {
      const Vec3<double> v = outer_.update(h, hd, h_ref, hd_ref, hdd_ref, dt);
      F = control::prs3_joint_space_forces(data_, v);
      break;
    }
    case ControllerKind::kSlidingMode: {
      const Vec3<double> v = smc_.update(q, qd, ref.q, ref.qd, ref.qdd, dt);
      r.surface = smc_.surface();
      F = control::feedback_linearizing_forces(data_, v);
      break;
    }
    case ControllerKind::kDecoupling:
      F = control::feedback_linearizing_forces(data_, config_.virtual_input);
      break;
  }
  if (config_.friction_feedforward) {
    const auto& fr = model_.parameters().friction.prismatic;
    for (int i = 0; i < 3; ++i) F[i] += friction_force(fr, hd_ref[i], 0.0);
  }

  // 4. Limits (non-finite → safe stop inside the limiter too).
  if (!F.allFinite()) {
    stop_reason_ |= kStopNonFiniteOutput;
    return output_stopped();
  }
  r.limit_flags = limiter_.apply(F, h, dt);
  command_ = F;
  r.force_N = F;
  r.torque_Nm = torque_per_force_m_ * F;
  r.stop_reason = stop_reason_;
  return command_;
}

}  // namespace pkm::rt
