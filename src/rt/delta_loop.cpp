/// \file delta_loop.cpp
/// The linear-delta control cycle around the controller step (control/delta_controller.hpp).
#include "pkm/rt/delta_loop.hpp"

#include <cmath>
#include <type_traits>

#include "pkm/delta/workspace.hpp"

namespace pkm::rt {

template <class S>
DeltaControlLoopTpl<S>::DeltaControlLoopTpl(const delta::Model<double>& controller_model, const LoopConfig& config,
                                            delta::DeltaDynamicsModel dynamics)
    : ControlLoop(config),
      model_(controller_model),
      dynamics_(dynamics),
      controller_model_(controller_model.parameters().template cast<S>()),
      controller_(controller_model_, config.template cast<S>(), dynamics) {
  validate_loop_config(config, "linear delta", /*supports_task_space_laws=*/false);
}

template <class S>
std::optional<TrajectoryViolation> DeltaControlLoopTpl<S>::find_workspace_violation(double duration_s) const {
  delta::Configuration<double> cfg;
  delta::VelocityKinematics<double> vel;
  delta::DeltaDynamicsData<double> data;
  return first_violation(duration_s, [&](double t) -> std::optional<TrajectoryViolation> {
    const control::TrajectorySample ref = config_.trajectory.sample(t);
    if (!ref.q.allFinite()) return TrajectoryViolation{t, "the reference position is not finite"};
    const delta::WorkspaceCheck w = delta::check_position(model_, ref.q, cfg, vel);
    if (!w.reachable()) return TrajectoryViolation{t, delta::describe(w)};
    if (auto why = stroke_violation(cfg.h_m)) return TrajectoryViolation{t, *why};
    if (auto why = speed_violation(vel.J_h_p * ref.qd)) return TrajectoryViolation{t, *why};
    // The safety envelope: the forces that follow the reference exactly, on the controller's model.
    Vec3<double> F;
    if (delta::compute_inverse_dynamics(model_, dynamics_, ref.q, ref.qd, ref.qdd, data, F) != KinematicsStatus::kOk) {
      return TrajectoryViolation{t, "inverse dynamics of the reference failed"};
    }
    if (auto why = force_violation(F)) return TrajectoryViolation{t, *why};
    return std::nullopt;
  });
}

template <class S>
void DeltaControlLoopTpl<S>::start(const SensorFrame& sensors, Nanoseconds t0_ns) {
  reset_common(t0_ns);
  stop_reason_ |= controller_.start(controller_input<S>(sensors));
}

template <class S>
const Vec3<double>& DeltaControlLoopTpl<S>::step(const SensorFrame& sensors, Nanoseconds now_ns) {
  const auto [dt, t] = begin_step(now_ns);
  const control::TrajectorySample ref = config_.trajectory.sample(t);
  record_.q_ref = ref.q;
  if (stopped()) return output_stopped();
  if constexpr (std::is_same_v<S, double>) {
    return take_output(controller_.step(controller_input<S>(sensors), ref, dt));
  } else {
    return take_output(controller_.step(controller_input<S>(sensors), config_.trajectory.template sample_as<S>(S(t)),
                                        S(dt)));
  }
}

template class DeltaControlLoopTpl<double>;
template class DeltaControlLoopTpl<float>;

}  // namespace pkm::rt
