#pragma once
/// \file inverse_kinematics.hpp
/// Inverse kinematics of the 3-PRS: (z, α, β) → parasitic (x, y, γ), slider
/// heights hᵢ, joint positions and rod angles. Closed form, allocation-free.

#include <cmath>

#include "pkm/core/rotation.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/parasitic_motion.hpp"

namespace pkm::prs3 {

/// Fills `config` for the pose q = (z, α, β). Costs two sin/cos pairs, one atan2
/// and four square roots.
///
/// Huang 2025 eq. (9) / Wang 2016 eq. (5): with B_i = p + R bᵢ and the
/// horizontal distance ρᵢ from column i to B_i,
///   hᵢ = B_iz + s √(l² − ρᵢ²),  s = +1 slider above, −1 below.
/// Returns kRodTooShort (config partially written) when l < ρᵢ for some leg,
/// kNonFiniteInput (config untouched) for a NaN/inf input.
template <class Scalar>
KinematicsStatus compute_inverse_kinematics(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                            Configuration<Scalar>& config) {
  using std::atan2;
  using std::sqrt;
  if (!is_finite(q[0]) || !is_finite(q[1]) || !is_finite(q[2])) {
    return KinematicsStatus::kNonFiniteInput;
  }
  const Parameters<Scalar>& p = model.parameters();
  ParasiticMotion<Scalar> parasitic;
  const KinematicsStatus parasitic_status = compute_parasitic_motion(model, q[1], q[2], parasitic);
  if (parasitic_status != KinematicsStatus::kOk) return parasitic_status;

  config.q = q;
  config.x_m = parasitic.x_m;
  config.y_m = parasitic.y_m;
  config.gamma_rad = parasitic.gamma_rad;
  config.trig = parasitic.trig;
  config.R_WP = rotation_from_trig(p.rotation_chart, parasitic.trig);
  config.p_WP << parasitic.x_m, parasitic.y_m, q[0];

  const Scalar l2 = p.rod_length_m * p.rod_length_m;
  const Scalar s = model.branch_sign();
  KinematicsStatus status = KinematicsStatus::kOk;
  for (int i = 0; i < 3; ++i) {
    config.r_PB_W[i] = config.R_WP * model.platform_joint(i);
    config.p_WB[i] = config.p_WP + config.r_PB_W[i];
    const Vec3<Scalar>& foot = model.column_foot(i);
    const Scalar dx = foot[0] - config.p_WB[i][0];
    const Scalar dy = foot[1] - config.p_WB[i][1];
    const Scalar discriminant = l2 - dx * dx - dy * dy;
    if (!(value_of(discriminant) > 0.0)) {
      status = KinematicsStatus::kRodTooShort;
      continue;
    }
    const Scalar vertical = sqrt(discriminant);
    config.h_m[i] = config.p_WB[i][2] + s * vertical;
    config.p_WA[i] << foot[0], foot[1], config.h_m[i];
    config.d_AB_W[i] = config.p_WB[i] - config.p_WA[i];
  }
  return status;
}

/// Rod angles from their columns (rad), positive when the rod leans inward,
/// toward the Z axis: θᵢ = atan2(−uᵢ·dᵢ, −s d_iz). Not on the IK hot path
/// (three atan2); limits compare cos θ instead where speed matters.
template <class Scalar>
Vec3<Scalar> compute_rod_angles(const Model<Scalar>& model, const Configuration<Scalar>& config) {
  using std::atan2;
  Vec3<Scalar> theta;
  const Scalar s = model.branch_sign();
  for (int i = 0; i < 3; ++i) {
    theta[i] = atan2(-model.column_direction(i).dot(config.d_AB_W[i]), -s * config.d_AB_W[i][2]);
  }
  return theta;
}

}  // namespace pkm::prs3
