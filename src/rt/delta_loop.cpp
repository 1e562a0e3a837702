/// \file delta_loop.cpp
#include "pkm/rt/delta_loop.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "pkm/delta/workspace.hpp"

namespace pkm::rt {

DeltaControlLoop::DeltaControlLoop(const delta::Model<double>& controller_model, const LoopConfig& config,
                                   DeltaDynamicsModel dynamics)
    : ControlLoop(config), model_(controller_model), dynamics_(dynamics) {
  if (config.period_ns <= 0) throw std::invalid_argument("controller.rate: the period must be > 0");
  if (config.controller == ControllerKind::kSlidingMode || config.controller == ControllerKind::kDecoupling) {
    throw std::invalid_argument("controller.type: '" + std::string(to_string(config.controller)) +
                                "' is implemented for the 3-PRS only; use joint_pid or computed_torque");
  }
  if (config.controller == ControllerKind::kComputedTorque) {
    if (const auto why = control::check_hurwitz(config.computed_torque)) {
      throw std::invalid_argument("controller.gains: not Hurwitz: " + *why);
    }
  }
  pid_ = control::JointPid(config.pid);
  outer_ = control::JointSpaceOuterLoop(config.computed_torque);
  const auto& a = model_.parameters().actuator;
  lead_m_ = a.screw_lead_m;
  counts_per_rev_ = a.encoder_counts_per_rev;
  torque_per_force_m_ = a.screw_lead_m / (2 * std::numbers::pi * a.efficiency);  // Huang 2025 eq. (56)
}

std::optional<TrajectoryViolation> DeltaControlLoop::find_workspace_violation(double duration_s) const {
  delta::Configuration<double> cfg;
  delta::VelocityKinematics<double> vel;
  const double dt = to_seconds(config_.period_ns);
  const auto n = static_cast<long>(std::floor(duration_s / dt + 1e-9));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const delta::WorkspaceCheck w = delta::check_position(model_, config_.trajectory.sample(t).q, cfg, vel);
    if (!w.reachable()) {
      std::string why(delta::to_string(w.reason));
      if (w.leg >= 0) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " on leg %d: %.6g vs limit %.6g", w.leg + 1, w.value, w.limit);
        why += buf;
      }
      return TrajectoryViolation{t, why};
    }
  }
  return std::nullopt;
}

void DeltaControlLoop::start(const SensorFrame& sensors, Nanoseconds t0_ns) {
  reset_common(t0_ns);
  pid_.reset();
  outer_.reset();
  h_filt_ = heights(sensors, lead_m_, counts_per_rev_);
  hd_filt_.setZero();
  if (!h_filt_.allFinite()) stop_reason_ |= kStopNonFiniteInput;
}

const Vec3<double>& DeltaControlLoop::step(const SensorFrame& sensors, Nanoseconds now_ns) {
  const double dt = begin_cycle(now_ns);
  const double t = to_seconds(now_ns - t0_ns_);
  CycleRecord& r = record_;
  r.cycle = cycle_ - 1;
  r.t_s = t;
  r.limit_flags = 0;
  const control::TrajectorySample ref = config_.trajectory.sample(t);
  r.q_ref = ref.q;
  if (stopped()) return output_stopped();

  const Vec3<double> h = heights(sensors, lead_m_, counts_per_rev_);
  r.h_m = h;
  if (!h.allFinite() || (sensors.use_rates && !sensors.hd_m_s.allFinite())) {
    stop_reason_ |= kStopNonFiniteInput;
    return output_stopped();
  }
  // α–β filter on h (state_estimator.hpp: poles at e^{−ω dt}).
  const double pole = std::exp(-config_.estimator.bandwidth_rad_s * dt);
  const double a = 1 - pole * pole, b = (1 - pole) * (1 - pole);
  const Vec3<double> predicted = h_filt_ + hd_filt_ * dt;
  const Vec3<double> residual = h - predicted;
  h_filt_ = predicted + a * residual;
  hd_filt_ += (b / dt) * residual;
  const Vec3<double> hd = sensors.use_rates ? sensors.hd_m_s : hd_filt_;

  if (compute_delta_joint_model(model_, dynamics_, h, hd, data_, jm_) != KinematicsStatus::kOk) {
    stop_reason_ |= kStopEstimator;
    return output_stopped();
  }
  p_ = data_.state.config.p_WP;
  r.q = p_;
  r.error = p_ - ref.q;

  const bool ref_ok =
      delta::compute_motion_state_at_position(model_, ref.q, ref.qd, ref_state_) == KinematicsStatus::kOk;
  const Vec3<double> h_ref = ref_ok ? ref_state_.config.h_m : h;
  const Vec3<double> hd_ref = ref_ok ? ref_state_.rates.hd : Vec3<double>::Zero();
  const Vec3<double> hdd_ref =
      ref_ok ? Vec3<double>(ref_state_.vel.J_h_p * ref.qdd + ref_state_.rates.hdd_bias) : Vec3<double>::Zero();
  r.h_ref_m = h_ref;

  Vec3<double> F;
  const Mat3<double> B_inv_T = jm_.B.transpose().inverse();
  if (config_.controller == ControllerKind::kJointPid) {
    const Vec3<double> ff = config_.gravity_feedforward ? Vec3<double>(B_inv_T * jm_.g_bar) : Vec3<double>::Zero();
    F = pid_.update(h_ref, hd_ref, h, ff, dt);
  } else {
    const Vec3<double> v = outer_.update(h, hd, h_ref, hd_ref, hdd_ref, dt);
    // Minh 2020 eq. (24)/(31) on the projected model.
    F = B_inv_T * (jm_.M_bar * v + jm_.Cbar_hd + jm_.g_bar);
  }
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
