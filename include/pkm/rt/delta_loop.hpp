#pragma once
/// \file delta_loop.hpp
/// The linear-delta control cycle (control_loop.hpp): counts → h; α–β filter
/// → ḣ; closed-form FK → p; reference p_d(t) → h_d (IK), ḣ_d = J_h ṗ_d,
/// ḧ_d = J_h p̈_d + ḧ_bias; then
///   kJointPid:        F = PID(h_d − h) [+ B⁻ᵀ ḡ]
///   kComputedTorque:  F = B⁻ᵀ (M̄ v + C̄ ḣ + ḡ),  v = ḧ_d − K_D ė − K_P e − K_I ∫e
///                     (Minh 2020 eq. (24) PD, (31) PID; projected model delta_joint_model.hpp)
/// → ActuatorLimiter. Task coordinates are (x, y, z).

#include <optional>
#include <string>

#include "pkm/delta/model.hpp"
#include "pkm/rt/control_loop.hpp"
#include "pkm/rt/delta_joint_model.hpp"
#include "pkm/rt/prs3_loop.hpp"

namespace pkm::rt {

class DeltaControlLoop final : public ControlLoop {
 public:
  /// Throws std::invalid_argument for an unsupported law (sliding mode and
  /// decoupling are 3-PRS only) or non-Hurwitz gains.
  DeltaControlLoop(const delta::Model<double>& controller_model, const LoopConfig& config,
                   DeltaDynamicsModel dynamics = DeltaDynamicsModel::kModel1);

  void start(const SensorFrame& sensors, Nanoseconds t0_ns) override;
  const Vec3<double>& step(const SensorFrame& sensors, Nanoseconds now_ns) override;

  std::optional<TrajectoryViolation> find_workspace_violation(double duration_s) const;
  const Vec3<double>& position() const { return p_; }

 private:
  delta::Model<double> model_;
  DeltaDynamicsModel dynamics_;
  control::JointPid pid_;
  control::JointSpaceOuterLoop outer_;
  DeltaJointModelData data_{};
  DeltaJointModel jm_{};
  delta::MotionState<double> ref_state_{};
  Vec3<double> h_filt_{Vec3<double>::Zero()}, hd_filt_{Vec3<double>::Zero()};
  Vec3<double> p_{Vec3<double>::Zero()};
  double lead_m_{0}, counts_per_rev_{1}, torque_per_force_m_{0};
};

}  // namespace pkm::rt
