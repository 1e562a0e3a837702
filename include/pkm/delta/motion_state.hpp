#pragma once
/// \file motion_state.hpp
/// The kinematic state of the linear delta at (position, velocity) that both
/// dynamic models of Minh & Quyen 2020 read: configuration, Jacobians (incl.
/// Model-1/-2 Φ and R) and the velocity-product (bias) accelerations. Two
/// entry points: from the platform (p, ṗ) by inverse kinematics (trajectory
/// planning, inverse dynamics) and from the sliders (h, ḣ) by forward
/// kinematics (what a joint-space controller measures). Preallocated,
/// allocation-free; a step returns a status and never throws.

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/acceleration_kinematics.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/forward_kinematics.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/velocity_kinematics.hpp"

namespace pkm::delta {

template <class Scalar>
struct MotionState {
  Configuration<Scalar> config{};
  VelocityKinematics<Scalar> vel{};
  MotionRates<Scalar> rates{};  ///< rates.pd = ṗ, rates.hd = ḣ, all bias terms
  /// d/dt J_h_p, row i = ṅᵢᵀ / n_iz − nᵢᵀ ṅ_iz / n_iz²  (so J̇_h_p ṗ = ḧ_bias).
  Mat3<Scalar> Jd_h_p{Mat3<Scalar>::Zero()};
  /// d/dt J_p_h = −J_p_h J̇_h_p J_p_h  (so J̇_p_h ḣ = p̈_bias); the p-block of Ṙ
  /// in both models (Minh 2020 eq. (21) needs the matrix Ṙ, not only Ṙ ḣ).
  Mat3<Scalar> Jd_p_h{Mat3<Scalar>::Zero()};
};

namespace detail {
/// J̇_h_p and J̇_p_h from the leg vectors and their rates.
template <class Scalar>
void compute_jacobian_rates(MotionState<Scalar>& state) {
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& n = state.config.n_BD_W[i];
    const Vec3<Scalar>& nd = state.rates.nd[i];
    const Scalar inv_nz = Scalar(1) / n[2];
    // d/dt (nᵢᵀ / n_iz)
    state.Jd_h_p.row(i) = (nd.transpose() - (nd[2] * inv_nz) * n.transpose()) * inv_nz;
  }
  state.Jd_p_h.noalias() = -(state.vel.J_p_h * state.Jd_h_p * state.vel.J_p_h);
}
}  // namespace detail

/// From the platform position p_WP [m] and velocity pd [m/s]: IK, velocity
/// kinematics, rates. Returns the first non-kOk status (outputs incomplete).
template <class Scalar>
KinematicsStatus compute_motion_state_at_position(const Model<Scalar>& model, const Vec3<Scalar>& p_WP,
                                                  const Vec3<Scalar>& pd, MotionState<Scalar>& state) {
  KinematicsStatus status = compute_inverse_kinematics(model, p_WP, state.config);
  if (status != KinematicsStatus::kOk) return status;
  status = compute_velocity_kinematics(model, state.config, state.vel);
  if (status != KinematicsStatus::kOk) return status;
  compute_motion_rates(model, state.config, state.vel, pd, state.rates);
  detail::compute_jacobian_rates(state);
  return KinematicsStatus::kOk;
}

/// From the slider heights h_m [m] and rates hd [m/s]: FK (closed form),
/// velocity kinematics, ṗ = J_p_h ḣ, rates (then rates.hd reproduces hd to
/// rounding). Returns the FK status or kActuationSingular.
template <class Scalar>
KinematicsStatus compute_motion_state_at_joints(const Model<Scalar>& model, const Vec3<Scalar>& h_m,
                                                const Vec3<Scalar>& hd, MotionState<Scalar>& state) {
  const auto report = compute_forward_kinematics(model, h_m, state.config);
  if (report.status != KinematicsStatus::kOk) return report.status;
  const KinematicsStatus status = compute_velocity_kinematics(model, state.config, state.vel);
  if (status != KinematicsStatus::kOk) return status;
  const Vec3<Scalar> pd = state.vel.J_p_h * hd;
  compute_motion_rates(model, state.config, state.vel, pd, state.rates);
  detail::compute_jacobian_rates(state);
  return KinematicsStatus::kOk;
}

}  // namespace pkm::delta
