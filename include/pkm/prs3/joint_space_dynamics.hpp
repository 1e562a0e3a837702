#pragma once
/// \file joint_space_dynamics.hpp
/// The dynamics seen by the drives: slider-space inertia, the motor-side
/// inertia matrix M_I of Wang 2016 eq. (25), the inertia coupling index
/// (eq. (27)) and the slider-force ⇄ motor-torque conversion of Huang 2025
/// eq. (56).

#include <numbers>

#include "pkm/core/types.hpp"
#include "pkm/prs3/dynamics.hpp"

namespace pkm::prs3 {

/// Slider-space inertia M_h = J_h⁻ᵀ M J_h⁻¹ (kg): F = M_h ḧ + … . Includes the
/// reflected rotor inertia J_m (2π/P)² on the diagonal (it is part of M).
template <class Scalar>
Mat3<Scalar> slider_space_inertia(const DynamicsData<Scalar>& data) {
  const Mat3<Scalar> J_inv = data.vel.J_h_q.inverse();
  return J_inv.transpose() * data.M * J_inv;
}

/// Motor-side inertia matrix of Wang 2016 eq. (25):
///   M_I = (P/2π) [ (2π/P)² J_m + M_s + Σ Gᵀ M_b G ] = (P/2π) M_h   (kg·m),
/// mapping slider accelerations (m/s²) to motor torques (N·m).
template <class Scalar>
Mat3<Scalar> motor_side_inertia(const Model<Scalar>& model, const DynamicsData<Scalar>& data) {
  const Scalar lead_over_2pi = model.parameters().actuator.screw_lead_m / Scalar(2 * std::numbers::pi);
  return lead_over_2pi * slider_space_inertia(data);
}

/// Inertia coupling index ICIᵢ = Σ_{k≠i} |M_I[i,k]| (Wang 2016 eq. (27)), kg·m.
template <class Scalar>
Vec3<Scalar> inertia_coupling_index(const Mat3<Scalar>& M_I) {
  using std::abs;
  Vec3<Scalar> ici;
  for (int i = 0; i < 3; ++i) {
    ici[i] = Scalar(0);
    for (int k = 0; k < 3; ++k) {
      if (k != i) ici[i] += abs(M_I(i, k));
    }
  }
  return ici;
}

/// Motor torque for a slider force: τ = F P / (2π η) (Huang 2025 eq. (56)).
template <class Scalar>
Scalar motor_torque_from_force(const Model<Scalar>& model, const Scalar& force_N) {
  return pkm::motor_torque_from_force(model.parameters().actuator, force_N);
}

/// Slider force for a motor torque, the inverse of motor_torque_from_force.
template <class Scalar>
Scalar force_from_motor_torque(const Model<Scalar>& model, const Scalar& torque_Nm) {
  return pkm::force_from_motor_torque(model.parameters().actuator, torque_Nm);
}

}  // namespace pkm::prs3
