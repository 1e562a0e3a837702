#pragma once
/// \file delta_loop.hpp
/// The linear-delta control cycle (control_loop.hpp): the reference p_d(t) at
/// the cycle's time, then the delta controller step
/// (control/delta_controller.hpp: counts → h → state estimate → FK → joint
/// PID or computed torque on the projected model, Minh 2020 eq. (20)–(31) →
/// ActuatorLimiter; its equations are written there), then the cycle record.
/// Task coordinates are (x, y, z).

#include <optional>

#include "pkm/control/delta_controller.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/rt/control_loop.hpp"

namespace pkm::rt {

/// `ControllerScalar`: double (`DeltaControlLoop`) or float (the run file's
/// `controller.scalar: float`, docs/firmware.md), as for the 3-PRS loop.
template <class ControllerScalar>
class DeltaControlLoopTpl final : public ControlLoop {
 public:
  /// Throws std::invalid_argument for an unsupported law (sliding mode and
  /// decoupling are 3-PRS only) or non-Hurwitz gains (validate_loop_config).
  DeltaControlLoopTpl(const delta::Model<double>& controller_model, const LoopConfig& config,
                      delta::DeltaDynamicsModel dynamics = delta::DeltaDynamicsModel::kModel1RigidBars);

  void start(const SensorFrame& sensors, Nanoseconds t0_ns) override;
  const Vec3<double>& step(const SensorFrame& sensors, Nanoseconds now_ns) override;

  /// Samples the reference at the control rate over [0, duration] and checks
  /// every position with delta::check_position; the first failure (delta::describe), or nothing.
  std::optional<TrajectoryViolation> find_workspace_violation(double duration_s) const;
  /// The platform position of the last step's estimate (x, y, z), m.
  Vec3<double> position() const { return controller_.position().template cast<double>(); }
  /// The controller step this loop runs.
  const control::DeltaControllerTpl<ControllerScalar>& controller() const { return controller_; }

 private:
  delta::Model<double> model_;  ///< the pre-run checks' model
  delta::DeltaDynamicsModel dynamics_;
  delta::Model<ControllerScalar> controller_model_;  ///< the same in the controller's scalar
  control::DeltaControllerTpl<ControllerScalar> controller_;
};
using DeltaControlLoop = DeltaControlLoopTpl<double>;
extern template class DeltaControlLoopTpl<double>;
extern template class DeltaControlLoopTpl<float>;

}  // namespace pkm::rt
