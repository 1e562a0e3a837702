#pragma once
/// \file delta_controller.hpp
/// The linear-delta controller step, the pure part of a control cycle:
/// encoder counts in, slider forces and motor torques out (no clock, no
/// trajectory, no I/O; the caller gives the reference sample and dt):
///
///   counts → h; the state estimator (joint_state_estimator.hpp: α–β filter,
///   or the model observer fed with ḧ = M̄⁻¹(F − C̄ḣ − ḡ)) → (h, ḣ);
///   closed-form FK → p; reference p_d → h_d (IK), ḣ_d = J_h ṗ_d,
///   ḧ_d = J_h p̈_d + ḧ_bias; then, on the projected model
///   M̄ ḧ + C̄ ḣ + ḡ = F (Minh 2020 eq. (20)–(21), delta/projected_dynamics.hpp),
///     kJointPid:        F = PID(h_d − h) [+ ḡ]
///     kComputedTorque:  F = M̄ v + C̄ ḣ + ḡ,  v = ḧ_d − K_D ė − K_P e − K_I ∫e
///                       (Minh 2020 eq. (24) PD, (31) PID)
///   → ActuatorLimiter → motor torque. Task coordinates are (x, y, z).
///
/// Allocation-free and exception-free, Scalar-templated. The configuration is
/// checked at setup (rt::validate_loop_config: the task-space laws are 3-PRS only).

#include <cstdint>

#include "pkm/control/computed_torque.hpp"
#include "pkm/control/controller_base.hpp"
#include "pkm/control/controller_config.hpp"
#include "pkm/control/controller_signals.hpp"
#include "pkm/control/joint_state_estimator.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/core/status.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/motion_state.hpp"
#include "pkm/delta/projected_dynamics.hpp"

namespace pkm::control {

template <class Scalar>
class DeltaControllerTpl final : public ControllerBaseTpl<Scalar> {
  using Base = ControllerBaseTpl<Scalar>;

 public:
  /// `model` must outlive the controller. `dynamics`: the controller's model of the legs.
  DeltaControllerTpl(const delta::Model<Scalar>& model, const ControllerConfigTpl<Scalar>& config,
                     delta::DeltaDynamicsModel dynamics = delta::DeltaDynamicsModel::kModel1RigidBars)
      : Base(config, model.parameters().actuator),
        model_(&model),
        dynamics_(dynamics),
        estimator_(config.estimator),
        pid_(config.pid),
        outer_(config.computed_torque) {}

  /// (Re)starts with the first measurement (clears the integrators and a
  /// latched stop). Returns the stop reasons (kStopNone: running).
  [[nodiscard]] std::uint16_t start(const ControllerInputTpl<Scalar>& first) {
    this->reset_common();
    pid_.reset();
    outer_.reset();
    const Vec3<Scalar> h0 = this->heights(first);
    estimator_.reset(h0);
    if (!h0.allFinite()) this->stop_reason_ |= kStopNonFiniteInput;
    return this->stop_reason_;
  }

  /// One cycle: measurements, the reference (p_d, ṗ_d, p̈_d), dt since the
  /// previous step. Returns the output (zero force in safe stop).
  const ControllerOutputTpl<Scalar>& step(const ControllerInputTpl<Scalar>& in, const TrajectorySampleTpl<Scalar>& ref,
                                          Scalar dt_s) {
    this->begin_cycle();
    if (this->stopped()) return this->output_stopped();
    ControllerOutputTpl<Scalar>& out = this->output_;
    const Scalar dt = dt_s;
    const ControllerConfigTpl<Scalar>& config = this->config_;

    Vec3<Scalar> h;
    if (!this->measure_heights(in, h)) return this->output_stopped();
    estimator_.update(h, dt);
    const Vec3<Scalar> hd = in.use_rates ? in.hd_m_s : estimator_.hd();
    if (!this->check_speed(hd)) return this->output_stopped();
    // The state: measured heights with the α–β filter, the observer's estimate
    // (now, across the feedback latency) with the model observer.
    const Vec3<Scalar> h_state = estimator_.uses_model() ? estimator_.h() : h;

    // Forward kinematics and the projected model at the estimated state.
    if (delta::compute_projected_dynamics_at_joints(*model_, dynamics_, h_state, hd, data_,
                                                    delta::ProjectedTerms::kJointSpaceForces) != KinematicsStatus::kOk) {
      this->stop_reason_ |= kStopEstimator;
      return this->output_stopped();
    }
    const delta::ProjectedDynamics<Scalar>& pd = data_.projected;
    p_ = data_.state.config.p_WP;
    out.q = p_;
    out.error = p_ - ref.q;

    const bool ref_ok =
        delta::compute_motion_state_at_position(*model_, ref.q, ref.qd, ref_state_) == KinematicsStatus::kOk;
    const Vec3<Scalar> h_ref = ref_ok ? ref_state_.config.h_m : h_state;
    const Vec3<Scalar> hd_ref = ref_ok ? ref_state_.rates.hd : Vec3<Scalar>::Zero();
    const Vec3<Scalar> hdd_ref =
        ref_ok ? Vec3<Scalar>(ref_state_.vel.J_h_p * ref.qdd + ref_state_.rates.hdd_bias) : Vec3<Scalar>::Zero();
    out.h_ref_m = h_ref;

    Vec3<Scalar> F;
    if (config.controller == ControllerKind::kJointPid) {
      const Vec3<Scalar> ff = config.gravity_feedforward ? pd.g_bar : Vec3<Scalar>::Zero();
      F = pid_.update(h_ref, hd_ref, h_state, ff, dt);
    } else {
      // Minh 2020 eq. (24)/(31) on the projected model: F = M̄ v + C̄ ḣ + ḡ.
      Vec3<Scalar> v = outer_.update(h_state, hd, h_ref, hd_ref, hdd_ref, dt);
      // The observer's estimate of the acceleration the model misses (disturbance_compensation).
      if (config.disturbance_compensation) v -= estimator_.observer().disturbance();
      F = delta::joint_space_forces(pd, v);
    }
    const ControllerOutputTpl<Scalar>& result = this->finish_step(F, h, dt);
    // The observer predicts the next period with ḧ = M̄⁻¹(F − C̄ḣ − ḡ) (Minh 2020 eq. (20)).
    if (estimator_.uses_model()) estimator_.set_applied_acceleration(delta::joint_space_accelerations(pd, result.force_N));
    return result;
  }

  /// The platform position of the last step's estimate (x, y, z), m.
  const Vec3<Scalar>& position() const { return p_; }
  const JointStateEstimatorTpl<Scalar>& estimator() const { return estimator_; }
  const delta::Model<Scalar>& model() const { return *model_; }
  delta::DeltaDynamicsModel dynamics_model() const { return dynamics_; }

 private:
  const delta::Model<Scalar>* model_;
  delta::DeltaDynamicsModel dynamics_;
  JointStateEstimatorTpl<Scalar> estimator_;
  JointPidTpl<Scalar> pid_;
  JointSpaceOuterLoopTpl<Scalar> outer_;
  delta::DeltaDynamicsData<Scalar> data_{};
  delta::MotionState<Scalar> ref_state_{};
  Vec3<Scalar> p_{Vec3<Scalar>::Zero()};
};
using DeltaController = DeltaControllerTpl<double>;

}  // namespace pkm::control
