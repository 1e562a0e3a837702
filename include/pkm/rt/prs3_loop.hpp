#pragma once
/// \file prs3_loop.hpp
/// The 3-PRS control cycle (control_loop.hpp) on a controller model that may
/// differ from the plant's (model mismatch): the reference q_d(t) at the
/// cycle's time (the trajectory, or q₀ + ½ v t² for kDecoupling), then the
/// 3-PRS controller step (control/prs3_controller.hpp: counts → h → state
/// estimate → FK → the law → ActuatorLimiter → motor torque; its equations
/// are written there), then the cycle record.
///
/// The controller step runs in `ControllerScalar`: double (`Prs3ControlLoop`,
/// every run by default) or float (`Prs3ControlLoopTpl<float>`, the run file's
/// `controller.scalar: float`: the arithmetic a single-precision MCU does, on
/// the host, against the same plant; docs/firmware.md). The reference is
/// sampled in that scalar too; the pre-run checks stay in double.

#include <optional>

#include "pkm/control/prs3_controller.hpp"
#include "pkm/control/state_estimator.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/rt/control_loop.hpp"

namespace pkm::rt {

template <class ControllerScalar>
class Prs3ControlLoopTpl final : public ControlLoop {
 public:
  /// Validates `config` (Hurwitz gains for kComputedTorque, positive sliding-mode
  /// gains, a positive period); throws std::invalid_argument naming the key.
  Prs3ControlLoopTpl(const prs3::Model<double>& controller_model, const LoopConfig& config);

  void start(const SensorFrame& sensors, Nanoseconds t0_ns) override;
  const Vec3<double>& step(const SensorFrame& sensors, Nanoseconds now_ns) override;

  /// The reference at time t from the start (the trajectory, or q₀ + ½ v t² for kDecoupling).
  control::TrajectorySample reference(double t_s) const {
    return reference(t_s, Vec3<double>(controller_.q0().template cast<double>()));
  }
  /// The same from the start pose q0 (the decoupling reference starts there).
  control::TrajectorySample reference(double t_s, const Vec3<double>& q0) const;

  /// Samples the reference at the control rate over [0, duration] and checks
  /// every pose with prs3::check_pose; the first failure (prs3::describe), or nothing.
  /// `q0` is the start pose (used by kDecoupling).
  std::optional<TrajectoryViolation> find_workspace_violation(double duration_s, const Vec3<double>& q0) const;

  const control::Prs3StateEstimatorTpl<ControllerScalar>& estimator() const { return controller_.estimator(); }
  const prs3::Model<double>& model() const { return model_; }
  /// The controller step this loop runs.
  const control::Prs3ControllerTpl<ControllerScalar>& controller() const { return controller_; }

 private:
  prs3::Model<double> model_;                                ///< the pre-run checks' model
  prs3::Model<ControllerScalar> controller_model_;           ///< the same in the controller's scalar
  control::Prs3ControllerTpl<ControllerScalar> controller_;
};
using Prs3ControlLoop = Prs3ControlLoopTpl<double>;
extern template class Prs3ControlLoopTpl<double>;
extern template class Prs3ControlLoopTpl<float>;

}  // namespace pkm::rt
