#pragma once
/// \file holding_forces.hpp
/// The slider forces that hold a 3-PRS at rest: inverse dynamics with
/// q̇ = q̈ = 0 and no external wrench, J_hᵀ F = G(q) (prs3/dynamics.hpp). The
/// 3-PRS side of the mechanism-generic HoldingForceModel (core/actuator.hpp):
/// the CAN start-up preload and the simulated plant's start at rest both use it.
/// Allocation-free.

#include "pkm/core/actuator.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::prs3 {

/// Slider forces F [N, along +Z] that hold the platform at rest at pose q = (z, α, β).
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_holding_forces_at_pose(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                                             DynamicsData<Scalar>& data, Vec3<Scalar>& F_N) {
  const Vec3<Scalar> zero = Vec3<Scalar>::Zero();
  return compute_inverse_dynamics(model, q, zero, zero, PlatformWrench<Scalar>{}, data, F_N);
}

/// Slider forces F [N] that hold the machine at rest at slider heights h [m]:
/// forward kinematics from the level cold start (the assembly the loop's
/// estimator finds), then compute_holding_forces_at_pose.
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_holding_forces(const Model<Scalar>& model, const Vec3<Scalar>& h_m,
                                                     Vec3<Scalar>& F_N) {
  Configuration<Scalar> config;
  Mat3<Scalar> J_h_q;
  const auto fk = compute_forward_kinematics(model, h_m, forward_kinematics_cold_start(model, h_m), config, J_h_q);
  if (fk.status != KinematicsStatus::kOk) return fk.status;
  DynamicsData<Scalar> data;
  return compute_holding_forces_at_pose(model, config.q, data, F_N);
}

}  // namespace pkm::prs3
