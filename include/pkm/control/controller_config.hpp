#pragma once
/// \file controller_config.hpp
/// What a controller step is configured with, in its scalar: the law and its
/// gains, the state estimator, the actuator limits and safety envelope, the
/// encoder offsets (docs/control.md). The run file's `controller:`,
/// `estimator:` and `limits:` sections fill the double one (pkm::runs); a
/// firmware image converts it once at start-up (`cast<float>()`) or writes
/// its float values directly. Plain data: no allocation, no validation here
/// (rt::validate_loop_config is the one check, at setup).

#include <array>
#include <cstdint>

#include "pkm/control/actuator_limits.hpp"
#include "pkm/control/computed_torque.hpp"
#include "pkm/control/joint_state_estimator.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/core/types.hpp"

namespace pkm::control {

enum class ControllerKind : std::uint8_t {
  kJointPid,        ///< PID per slider on h (pid.hpp), optional gravity / friction feed-forward
  kComputedTorque,  ///< joint-space computed-torque PD/PID on the model (computed_torque.hpp)
  kSlidingMode,     ///< feedback linearisation + sliding-mode outer law (Huang 2025 §4.1)
  kDecoupling,      ///< feedback linearisation driven by a constant virtual input v (Huang 2025 Fig. 6–9)
};

/// Whether a control law needs a task-space model of the mechanism (the
/// 3-PRS's feedback linearisation); the joint-space laws serve every mechanism.
constexpr bool needs_task_space_model(ControllerKind kind) {
  return kind == ControllerKind::kSlidingMode || kind == ControllerKind::kDecoupling;
}

template <class Scalar>
struct ControllerConfigTpl {
  ControllerKind controller{ControllerKind::kComputedTorque};
  std::array<PidGainsTpl<Scalar>, 3> pid{};
  ComputedTorqueGainsTpl<Scalar> computed_torque{};
  SlidingModeGainsTpl<Scalar> sliding_mode{};
  /// kDecoupling: v = (z̈, α̈, β̈) (3-PRS); the runner's reference is q₀ + ½ v t²
  /// (what three exact double integrators do), so the error measures the decoupling.
  Vec3<Scalar> virtual_input{Vec3<Scalar>::Zero()};
  bool gravity_feedforward{false};   ///< kJointPid: + J⁻ᵀ G(q) from the controller's model
  bool friction_feedforward{false};  ///< all laws: + the model's slider friction at ḣ_ref
  /// Model-based laws: subtract the observer's estimate d̂ of the acceleration
  /// the model misses from the outer law's v (computed torque: v_h − d̂;
  /// FL + SMC and decoupling: v_q − J_h⁻¹ d̂), so the linearised plant is again
  /// q̈ = v under a constant mismatch (payload, inertia, friction). Needs the
  /// model observer with its disturbance state.
  bool disturbance_compensation{false};
  EstimatorConfigTpl<Scalar> estimator{};
  ActuatorLimitsConfigTpl<Scalar> limits{};
  Vec3<Scalar> encoder_offset_m{Vec3<Scalar>::Zero()};  ///< h = counts·lead/cpr + offset

  template <class NewScalar>
  ControllerConfigTpl<NewScalar> cast() const {
    ControllerConfigTpl<NewScalar> c;
    c.controller = controller;
    c.pid = cast_gains<NewScalar>(pid);
    c.computed_torque = computed_torque.template cast<NewScalar>();
    c.sliding_mode = sliding_mode.template cast<NewScalar>();
    c.virtual_input = virtual_input.template cast<NewScalar>();
    c.gravity_feedforward = gravity_feedforward;
    c.friction_feedforward = friction_feedforward;
    c.disturbance_compensation = disturbance_compensation;
    c.estimator = estimator.template cast<NewScalar>();
    c.limits = limits.template cast<NewScalar>();
    c.encoder_offset_m = encoder_offset_m.template cast<NewScalar>();
    return c;
  }
};
using ControllerConfig = ControllerConfigTpl<double>;

}  // namespace pkm::control
