#pragma once
/// \file inverse_kinematics.hpp
/// Inverse kinematics of the linear delta: platform position p → slider
/// heights hᵢ, joint points, leg vectors and leg angles. Closed form,
/// allocation-free, Scalar-templated (double and ceres::Jet).

#include <cmath>

#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/model.hpp"

namespace pkm::delta {

/// Fills `config` for the platform position p_WP = (x, y, z) [m].
///
/// Minh 2020 eq. (4) with dᵢ = −hᵢ:  |p − cᵢ − hᵢ e_z|² = l², so with the
/// horizontal offset ρᵢ² = |(p − cᵢ)_xy|²
///   hᵢ = z + s √(l² − ρᵢ²),  s = +1 sliders above the platform (Minh 2020), −1 below.
/// Returns kNonFiniteInput (config untouched) for a NaN/inf input and
/// kRodTooShort when l ≤ ρᵢ for some leg (config then holds p and the legs
/// that could be solved; the others are stale).
template <class Scalar>
KinematicsStatus compute_inverse_kinematics(const Model<Scalar>& model, const Vec3<Scalar>& p_WP,
                                            Configuration<Scalar>& config) {
  using std::sqrt;
  if (!is_finite(p_WP[0]) || !is_finite(p_WP[1]) || !is_finite(p_WP[2])) {
    return KinematicsStatus::kNonFiniteInput;
  }
  const Scalar l = model.parameters().rod_length_m;
  const Scalar l2 = l * l;
  const Scalar s = model.branch_sign();
  config.p_WP = p_WP;
  KinematicsStatus status = KinematicsStatus::kOk;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& c = model.leg_offset(i);
    const Scalar dx = p_WP[0] - c[0];
    const Scalar dy = p_WP[1] - c[1];
    const Scalar discriminant = l2 - dx * dx - dy * dy;
    if (!(real_value(discriminant) > Real<Scalar>(0))) {
      status = KinematicsStatus::kRodTooShort;
      continue;
    }
    // Minh 2020 eq. (4) solved for dᵢ = −hᵢ on the configured branch.
    config.h_m[i] = p_WP[2] + s * sqrt(discriminant);
    update_leg_geometry(model, i, config);
  }
  return status;
}

}  // namespace pkm::delta
