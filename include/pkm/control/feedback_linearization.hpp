#pragma once
/// \file feedback_linearization.hpp
/// Task-space feedback-linearisation decoupling of the 3-PRS (Huang 2025
/// eq. (34)–(45)). With D = M⁻¹ the state-space form is
/// ẍ = −D(C q̇ + G) + D Jᵀ u, relative degree (2, 2, 2), A(x) = D Jᵀ (41),
/// b(x) = −D(C q̇ + G) (43), and the law u = A⁻¹(v − b) (42) gives q̈ = v:
///
///   u = α(x) + β(x) v = J⁻ᵀ (M v + C q̇ + G),
///
/// three independent double integrators from v = (z̈, α̈, β̈) to (z, α, β).
/// An external wrench estimate can be compensated too.

#include "pkm/core/types.hpp"
#include "pkm/prs3/dynamics.hpp"

namespace pkm::control {

/// Slider forces that make q̈ = v at the state in `data` (compute_dynamics_terms).
template <class Scalar>
Vec3<Scalar> feedback_linearizing_forces(const prs3::DynamicsData<Scalar>& data, const Vec3<Scalar>& v) {
  return data.vel.J_h_q.transpose().inverse() * (data.M * v + data.C_qd + data.G);
}

}  // namespace pkm::control
