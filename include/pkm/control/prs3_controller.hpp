#pragma once
/// \file prs3_controller.hpp
/// The 3-PRS controller step, the pure part of a control cycle: encoder
/// counts in, slider forces and motor torques out, on a controller model that
/// may differ from the plant's (model mismatch). No clock, no trajectory, no
/// I/O: the caller (pkm::rt's loop on Linux, a firmware interrupt) gives the
/// reference sample and the time since the previous step.
///
///   counts → h → state estimator (state_estimator.hpp): the α–β filter, or
///   the model observer fed with ḧ_model = J_h M⁻¹(J_hᵀF − C q̇ − G) + ḣ_bias
///   for the command sent → (h, ḣ) → warm-started FK → q, q̇ = J_h⁻¹ ḣ
///   reference q_d → h_d by IK, ḣ_d = J_h q̇_d, ḧ_d = J_h q̈_d + ḣ_bias
///   kJointPid:        F = PID(h_d − h) [+ J_h⁻ᵀ G(q)] [+ friction(ḣ_d)]
///   kComputedTorque:  F = J_h⁻ᵀ[M J_h⁻¹(v − ḣ_bias) + C q̇ + G],
///                     v = ḧ_d − K_D ė − K_P e − K_I ∫e  (Minh 2020 eq. (24), (31))
///   kSlidingMode:     F = J_h⁻ᵀ(M v + C q̇ + G),  v from (Huang 2025 eq. (46)–(51))
///   kDecoupling:      F = J_h⁻ᵀ(M v + C q̇ + G),  v constant (Huang 2025 eq. (42), Fig. 6–9)
///   [disturbance_compensation: v − d̂ (joint space) or v − J_h⁻¹ d̂ (task space),
///    d̂ the observer's estimate of the acceleration the model misses]
///   → ActuatorLimiter (non-finite → safe stop, saturation, slew, stroke)
///   → motor torque τ = F P / (2π η)  (Huang 2025 eq. (56)).
///
/// Allocation-free and exception-free; Scalar-templated (`Prs3ControllerTpl<float>`
/// runs on a single-precision FPU: docs/firmware.md). The configuration is
/// checked once at setup by rt::validate_loop_config (or the firmware's own
/// build step); the step trusts it.

#include <cstdint>

#include "pkm/control/computed_torque.hpp"
#include "pkm/control/controller_base.hpp"
#include "pkm/control/controller_config.hpp"
#include "pkm/control/controller_signals.hpp"
#include "pkm/control/feedback_linearization.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/control/state_estimator.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/core/friction.hpp"
#include "pkm/core/status.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::control {

template <class Scalar>
class Prs3ControllerTpl final : public ControllerBaseTpl<Scalar> {
  using Base = ControllerBaseTpl<Scalar>;

 public:
  /// `model` must outlive the controller (the estimator keeps a pointer to it).
  Prs3ControllerTpl(const prs3::Model<Scalar>& model, const ControllerConfigTpl<Scalar>& config)
      : Base(config, model.parameters().actuator),
        model_(&model),
        estimator_(model, config.estimator),
        pid_(config.pid),
        outer_(config.computed_torque),
        smc_(config.sliding_mode) {}

  /// (Re)starts with the first measurement: clears the integrators and a
  /// latched stop, and converges the estimator's FK at the measured pose
  /// (q0()). `period_s` is the nominal control period. Returns the stop
  /// reasons (kStopNone: running).
  [[nodiscard]] std::uint16_t start(const ControllerInputTpl<Scalar>& first, Scalar period_s) {
    this->reset_common();
    pid_.reset();
    outer_.reset();
    smc_.reset();
    const Vec3<Scalar> h0 = this->heights(first);
    if (!h0.allFinite()) {
      this->stop_reason_ |= kStopNonFiniteInput;
      return this->stop_reason_;
    }
    estimator_.reset(h0);
    // One update at the start pose converges the FK: q₀ is the measured pose.
    if (estimator_.update(h0, period_s) != KinematicsStatus::kOk) {
      this->stop_reason_ |= kStopEstimator;
      return this->stop_reason_;
    }
    q0_ = estimator_.q();
    return this->stop_reason_;
  }

  /// One cycle: the measurements `in`, the reference `ref` (q_d, q̇_d, q̈_d in
  /// (z, α, β)) and `dt_s`, the time since the previous step. Returns the
  /// output (zero force in safe stop). Allocation-free, never throws.
  const ControllerOutputTpl<Scalar>& step(const ControllerInputTpl<Scalar>& in, const TrajectorySampleTpl<Scalar>& ref,
                                          Scalar dt_s) {
    this->begin_cycle();
    if (this->stopped()) return this->output_stopped();
    ControllerOutputTpl<Scalar>& out = this->output_;
    const Scalar dt = dt_s;
    const ControllerConfigTpl<Scalar>& config = this->config_;

    // 1. Sensors → state.
    Vec3<Scalar> h;
    if (!this->measure_heights(in, h)) return this->output_stopped();
    if (estimator_.update(h, dt) != KinematicsStatus::kOk) {
      this->stop_reason_ |= kStopEstimator;
      return this->output_stopped();
    }
    const Vec3<Scalar>& q = estimator_.q();
    Vec3<Scalar> qd = estimator_.qd();
    Vec3<Scalar> hd = estimator_.hd();
    if (in.use_rates) hd = in.hd_m_s;
    if (!this->check_speed(hd)) return this->output_stopped();
    // The joint-space laws act on the measured heights with the α–β filter, on
    // the estimated ones (now, across the feedback latency) with the observer.
    const Vec3<Scalar> h_state = estimator_.uses_model() ? estimator_.h() : h;

    // 2. Model terms at the estimate and the reference.
    if (prs3::compute_dynamics_terms(*model_, q, qd, data_) != KinematicsStatus::kOk) {
      this->stop_reason_ |= kStopEstimator;
      return this->output_stopped();
    }
    if (in.use_rates) {
      qd = data_.vel.J_h_q.inverse() * hd;
      if (prs3::compute_dynamics_terms(*model_, q, qd, data_) != KinematicsStatus::kOk) {
        this->stop_reason_ |= kStopEstimator;
        return this->output_stopped();
      }
    }
    const bool ref_ok = prs3::compute_dynamics_terms(*model_, ref.q, ref.qd, data_ref_) == KinematicsStatus::kOk;
    const Vec3<Scalar> h_ref = ref_ok ? data_ref_.config.h_m : h_state;
    const Vec3<Scalar> hd_ref = ref_ok ? Vec3<Scalar>(data_ref_.vel.J_h_q * ref.qd) : Vec3<Scalar>::Zero();
    const Vec3<Scalar> hdd_ref =
        ref_ok ? Vec3<Scalar>(data_ref_.vel.J_h_q * ref.qdd + data_ref_.rates.hdd_bias) : Vec3<Scalar>::Zero();
    out.h_ref_m = h_ref;
    out.q = q;
    out.error = q - ref.q;

    // 3. Controller. d̂: the observer's estimate of the slider acceleration the
    // model misses (zero unless estimated), subtracted from v when asked.
    const Vec3<Scalar>& d_hat = estimator_.joints().observer().disturbance();
    Vec3<Scalar> F = Vec3<Scalar>::Zero();
    switch (config.controller) {
      case ControllerKind::kJointPid: {
        Vec3<Scalar> ff = Vec3<Scalar>::Zero();
        if (config.gravity_feedforward) ff = data_.vel.J_h_q.transpose().inverse() * data_.G;
        F = pid_.update(h_ref, hd_ref, h_state, ff, dt);
        break;
      }
      case ControllerKind::kComputedTorque: {
        Vec3<Scalar> v = outer_.update(h_state, hd, h_ref, hd_ref, hdd_ref, dt);
        if (config.disturbance_compensation) v -= d_hat;
        F = prs3_joint_space_forces(data_, v);
        break;
      }
      case ControllerKind::kSlidingMode: {
        Vec3<Scalar> v = smc_.update(q, qd, ref.q, ref.qd, ref.qdd, dt);
        out.surface = smc_.surface();
        if (config.disturbance_compensation) v -= data_.vel.J_h_q.inverse() * d_hat;
        F = feedback_linearizing_forces(data_, v);
        break;
      }
      case ControllerKind::kDecoupling: {
        Vec3<Scalar> v = config.virtual_input;
        if (config.disturbance_compensation) v -= data_.vel.J_h_q.inverse() * d_hat;
        F = feedback_linearizing_forces(data_, v);
        break;
      }
    }
    const Scalar zero(0);
    if (config.friction_feedforward) {
      const auto& fr = model_->parameters().friction.prismatic;
      for (int i = 0; i < 3; ++i) F[i] += friction_force(fr, hd_ref[i], zero);
    }

    // 4. Limits, torque, output (non-finite → safe stop).
    const ControllerOutputTpl<Scalar>& result = this->finish_step(F, h, dt);

    // 5. The observer predicts the next period with the model's acceleration
    // for the command applied (its friction included, at the estimated rates).
    if (estimator_.uses_model()) {
      Vec3<Scalar> F_net = result.force_N;
      const auto& fr = model_->parameters().friction.prismatic;
      for (int i = 0; i < 3; ++i) F_net[i] -= friction_force(fr, hd[i], zero);
      estimator_.set_applied_acceleration(prs3::joint_space_accelerations(data_, F_net));
    }
    return result;
  }

  /// The pose the last start() measured.
  const Vec3<Scalar>& q0() const { return q0_; }
  const Prs3StateEstimatorTpl<Scalar>& estimator() const { return estimator_; }
  const prs3::Model<Scalar>& model() const { return *model_; }

 private:
  const prs3::Model<Scalar>* model_;
  Prs3StateEstimatorTpl<Scalar> estimator_;
  JointPidTpl<Scalar> pid_;
  JointSpaceOuterLoopTpl<Scalar> outer_;
  SlidingModeOuterLoopTpl<Scalar> smc_;
  prs3::DynamicsData<Scalar> data_{};
  prs3::DynamicsData<Scalar> data_ref_{};
  Vec3<Scalar> q0_{Vec3<Scalar>::Zero()};
};
using Prs3Controller = Prs3ControllerTpl<double>;

}  // namespace pkm::control
