/// \file prs3_loop.cpp
/// The 3-PRS control cycle around the controller step (control/prs3_controller.hpp).
#include "pkm/rt/prs3_loop.hpp"

#include <cmath>
#include <type_traits>

#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::rt {

template <class S>
Prs3ControlLoopTpl<S>::Prs3ControlLoopTpl(const prs3::Model<double>& controller_model, const LoopConfig& config)
    : ControlLoop(config),
      model_(controller_model),
      controller_model_(controller_model.parameters().template cast<S>()),
      controller_(controller_model_, config.template cast<S>()) {
  validate_loop_config(config, "3-PRS", /*supports_task_space_laws=*/true);
}

template <class S>
control::TrajectorySample Prs3ControlLoopTpl<S>::reference(double t_s, const Vec3<double>& q0) const {
  if (config_.controller == ControllerKind::kDecoupling) {
    // Three exact double integrators from rest at q₀ (Huang 2025 eq. (42)–(45)).
    control::TrajectorySample s;
    s.q = q0 + 0.5 * t_s * t_s * config_.virtual_input;
    s.qd = t_s * config_.virtual_input;
    s.qdd = config_.virtual_input;
    return s;
  }
  return config_.trajectory.sample(t_s);
}

template <class S>
std::optional<TrajectoryViolation> Prs3ControlLoopTpl<S>::find_workspace_violation(double duration_s,
                                                                                   const Vec3<double>& q0) const {
  prs3::Configuration<double> cfg;
  prs3::VelocityKinematics<double> vel;
  prs3::DynamicsData<double> data;
  const auto v = first_violation(duration_s, [&](double t) -> std::optional<TrajectoryViolation> {
    const control::TrajectorySample ref = reference(t, q0);
    if (!ref.q.allFinite()) return TrajectoryViolation{t, "the reference pose is not finite"};
    const prs3::WorkspaceCheck w = prs3::check_pose(model_, ref.q, cfg, vel);
    if (!w.reachable()) return TrajectoryViolation{t, prs3::describe(w)};
    if (auto why = stroke_violation(cfg.h_m)) return TrajectoryViolation{t, *why};
    if (auto why = speed_violation(vel.J_h_q * ref.qd)) return TrajectoryViolation{t, *why};
    // The safety envelope: the forces that follow the reference exactly.
    Vec3<double> F;
    if (prs3::compute_inverse_dynamics(model_, ref.q, ref.qd, ref.qdd, prs3::PlatformWrench<double>{}, data, F) !=
        KinematicsStatus::kOk) {
      return TrajectoryViolation{t, "inverse dynamics of the reference failed"};
    }
    if (auto why = force_violation(F)) return TrajectoryViolation{t, *why};
    return std::nullopt;
  });
  if (v) return v;
  const prs3::WorkspaceCheck w0 = prs3::check_pose(model_, q0, cfg, vel);
  if (!w0.reachable()) return TrajectoryViolation{0.0, "start pose: " + prs3::describe(w0)};
  return std::nullopt;
}

template <class S>
void Prs3ControlLoopTpl<S>::start(const SensorFrame& sensors, Nanoseconds t0_ns) {
  reset_common(t0_ns);
  stop_reason_ |= controller_.start(controller_input<S>(sensors), S(to_seconds(config_.period_ns)));
}

template <class S>
const Vec3<double>& Prs3ControlLoopTpl<S>::step(const SensorFrame& sensors, Nanoseconds now_ns) {
  const auto [dt, t] = begin_step(now_ns);
  const control::TrajectorySample ref = reference(t);
  record_.q_ref = ref.q;
  if (stopped()) return output_stopped();
  if constexpr (std::is_same_v<S, double>) {
    return take_output(controller_.step(controller_input<S>(sensors), ref, dt));
  } else {
    // The reference in the controller's scalar, as a firmware image samples it.
    const control::TrajectorySampleTpl<S> ref_s =
        config_.controller == ControllerKind::kDecoupling ? ref.template cast<S>()
                                                          : config_.trajectory.template sample_as<S>(S(t));
    return take_output(controller_.step(controller_input<S>(sensors), ref_s, S(dt)));
  }
}

template class Prs3ControlLoopTpl<double>;
template class Prs3ControlLoopTpl<float>;

}  // namespace pkm::rt
