#pragma once
/// \file prs3_loop.hpp
/// The 3-PRS control cycle (control_loop.hpp) on a controller model that may
/// differ from the plant's (model mismatch):
///
///   counts → h → state estimator (control/state_estimator.hpp): the α–β
///   filter, or the model observer fed with ḧ_model = J_h M⁻¹(J_hᵀF − C q̇ − G)
///   + ḣ_bias for the command sent → (h, ḣ) → warm-started FK → q, q̇ = J_h⁻¹ ḣ
///   reference q_d(t) → h_d by IK, ḣ_d = J_h q̇_d, ḧ_d = J_h q̈_d + ḣ_bias
///   kJointPid:        F = PID(h_d − h) [+ J_h⁻ᵀ G(q)] [+ friction(ḣ_d)]
///   kComputedTorque:  F = J_h⁻ᵀ[M J_h⁻¹(v − ḣ_bias) + C q̇ + G],
///                     v = ḧ_d − K_D ė − K_P e − K_I ∫e  (Minh 2020 eq. (24), (31))
///   kSlidingMode:     F = J_h⁻ᵀ(M v + C q̇ + G),  v from (Huang 2025 eq. (46)–(51))
///   kDecoupling:      F = J_h⁻ᵀ(M v + C q̇ + G),  v constant (Huang 2025 eq. (42), Fig. 6–9)
///   [disturbance_compensation: v − d̂ (joint space) or v − J_h⁻¹ d̂ (task space),
///    d̂ the observer's estimate of the acceleration the model misses]
///   → ActuatorLimiter (non-finite → safe stop, saturation, slew, stroke)
///   → motor torque τ = F P / (2π η)  (Huang 2025 eq. (56)).

#include <optional>

#include "pkm/control/computed_torque.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/control/state_estimator.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/rt/control_loop.hpp"

namespace pkm::rt {

class Prs3ControlLoop final : public ControlLoop {
 public:
  /// Validates `config` (Hurwitz gains for kComputedTorque, positive sliding-mode
  /// gains, a positive period); throws std::invalid_argument naming the key.
  Prs3ControlLoop(const prs3::Model<double>& controller_model, const LoopConfig& config);

  void start(const SensorFrame& sensors, Nanoseconds t0_ns) override;
  const Vec3<double>& step(const SensorFrame& sensors, Nanoseconds now_ns) override;

  /// The reference at time t from the start (the trajectory, or q₀ + ½ v t² for kDecoupling).
  control::TrajectorySample reference(double t_s) const { return reference(t_s, q0_); }
  /// The same from the start pose q0 (the decoupling reference starts there).
  control::TrajectorySample reference(double t_s, const Vec3<double>& q0) const;

  /// Samples the reference at the control rate over [0, duration] and checks
  /// every pose with prs3::check_pose; the first failure (prs3::describe), or nothing.
  /// `q0` is the start pose (used by kDecoupling).
  std::optional<TrajectoryViolation> find_workspace_violation(double duration_s, const Vec3<double>& q0) const;

  const control::Prs3StateEstimator& estimator() const { return estimator_; }
  const prs3::Model<double>& model() const { return model_; }

 private:
  prs3::Model<double> model_;
  control::Prs3StateEstimator estimator_;
  control::JointPid pid_;
  control::JointSpaceOuterLoop outer_;
  control::SlidingModeOuterLoop smc_;
  prs3::DynamicsData<double> data_{};
  prs3::DynamicsData<double> data_ref_{};
  Vec3<double> q0_{Vec3<double>::Zero()};
};

}  // namespace pkm::rt
