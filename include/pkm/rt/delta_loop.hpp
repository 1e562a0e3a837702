#pragma once
/// \file delta_loop.hpp
/// The linear-delta control cycle (control_loop.hpp): counts → h; the state
/// estimator (control/joint_state_estimator.hpp: α–β filter, or the model observer
/// fed with ḧ = M̄⁻¹(F − C̄ḣ − ḡ)) → (h, ḣ); closed-form FK → p; reference p_d(t)
/// → h_d (IK), ḣ_d = J_h ṗ_d, ḧ_d = J_h p̈_d + ḧ_bias; then, on the projected
/// model M̄ ḧ + C̄ ḣ + ḡ = F (Minh 2020 eq. (20)–(21), delta/projected_dynamics.hpp),
///   kJointPid:        F = PID(h_d − h) [+ ḡ]
///   kComputedTorque:  F = M̄ v + C̄ ḣ + ḡ,  v = ḧ_d − K_D ė − K_P e − K_I ∫e
///                     (Minh 2020 eq. (24) PD, (31) PID)
/// → ActuatorLimiter. Task coordinates are (x, y, z).

#include <optional>

#include "pkm/control/computed_torque.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/joint_state_estimator.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/motion_state.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/rt/control_loop.hpp"

namespace pkm::rt {

class DeltaControlLoop final : public ControlLoop {
 public:
  /// Throws std::invalid_argument for an unsupported law (sliding mode and
  /// decoupling are 3-PRS only) or non-Hurwitz gains (validate_loop_config).
  DeltaControlLoop(const delta::Model<double>& controller_model, const LoopConfig& config,
                   delta::DeltaDynamicsModel dynamics = delta::DeltaDynamicsModel::kModel1RigidBars);

  void start(const SensorFrame& sensors, Nanoseconds t0_ns) override;
  const Vec3<double>& step(const SensorFrame& sensors, Nanoseconds now_ns) override;

  /// Samples the reference at the control rate over [0, duration] and checks
  /// every position with delta::check_position; the first failure (delta::describe), or nothing.
  std::optional<TrajectoryViolation> find_workspace_violation(double duration_s) const;
  const Vec3<double>& position() const { return p_; }

 private:
  delta::Model<double> model_;
  delta::DeltaDynamicsModel dynamics_;
  control::JointPid pid_;
  control::JointSpaceOuterLoop outer_;
  control::JointStateEstimator estimator_;
  delta::DeltaDynamicsData<double> data_{};
  delta::MotionState<double> ref_state_{};
  Vec3<double> p_{Vec3<double>::Zero()};
};

}  // namespace pkm::rt
