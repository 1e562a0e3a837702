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

/// Fills `config` for the pose q = (z, α, β). For equally spaced columns it
/// costs two sin/cos pairs, one atan2 and four square roots, and writes every
/// field of the configuration once.
///
/// Huang 2025 eq. (9) / Wang 2016 eq. (5): with B_i = p + R bᵢ and the
/// horizontal distance ρᵢ from column i to B_i,
///   hᵢ = B_iz + s √(l² − ρᵢ²),  s = +1 slider above, −1 below.
/// Returns kRodTooShort (config partially written) when l < ρᵢ for some leg,
/// kNonFiniteInput (config untouched) for a NaN/inf input.
template <class Scalar>
KinematicsStatus compute_inverse_kinematics(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                            Configuration<Scalar>& config) {
  using std::sqrt;
  if (!is_finite(q[0]) || !is_finite(q[1]) || !is_finite(q[2])) {
    return KinematicsStatus::kNonFiniteInput;
  }
  const Parameters<Scalar>& p = model.parameters();
  if (model.equally_spaced()) {
    detail::set_parasitic_motion_closed_form(model, q[1], q[2], config.trig, config.R_WP,
                                             config.x_m, config.y_m, config.gamma_rad);
  } else {
    ParasiticMotion<Scalar> parasitic;
    const KinematicsStatus parasitic_status =
        solve_parasitic_motion_numerically(model, q[1], q[2], parasitic);
    if (parasitic_status != KinematicsStatus::kOk) return parasitic_status;
    config.x_m = parasitic.x_m;
    config.y_m = parasitic.y_m;
    config.gamma_rad = parasitic.gamma_rad;
    config.trig = parasitic.trig;
    set_rotation_from_trig(p.rotation_chart, parasitic.trig, config.R_WP);
  }
  config.q = q;
  config.p_WP << config.x_m, config.y_m, q[0];

  const Scalar l2 = p.rod_length_m * p.rod_length_m;
  const Scalar s = model.branch_sign();
  const Mat3<Scalar>& R = config.R_WP;
  KinematicsStatus status = KinematicsStatus::kOk;
  for (int i = 0; i < 3; ++i) {
    // bᵢ lies in the platform plane (b_z = 0, model.hpp): R bᵢ uses two columns of R.
    const Vec3<Scalar>& b = model.platform_joint(i);
    const Vec3<Scalar> r_PB = R.col(0) * b[0] + R.col(1) * b[1];
    const Vec3<Scalar> p_B = config.p_WP + r_PB;
    config.r_PB_W[i] = r_PB;
    config.p_WB[i] = p_B;
    const Vec3<Scalar>& foot = model.column_foot(i);
    const Scalar dx = p_B[0] - foot[0];
    const Scalar dy = p_B[1] - foot[1];
    const Scalar discriminant = l2 - dx * dx - dy * dy;
    if (!(real_value(discriminant) > Real<Scalar>(0))) {
      status = KinematicsStatus::kRodTooShort;
      continue;
    }
    const Scalar vertical = s * sqrt(discriminant);  // A_iz − B_iz
    const Scalar h = p_B[2] + vertical;
    config.h_m[i] = h;
    config.p_WA[i] << foot[0], foot[1], h;
    config.d_AB_W[i] << dx, dy, p_B[2] - h;  // B_i − A_i from registers, rounded as p_WB − p_WA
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
