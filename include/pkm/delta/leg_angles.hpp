#pragma once
/// \file leg_angles.hpp
/// The leg-direction chart of Minh & Quyen 2020 Model 1 (Minh 2020 eq. (12), Fig. 3):
/// two Cardan angles (θᵢ, γᵢ) per leg, the unit leg direction eᵢ(θᵢ, γᵢ), its
/// first and second partial derivatives, the inverse chart n → (θ, γ) and the
/// Cardan angular-velocity axes. Derivation: docs/delta-kinematics.md §3.
///
/// With uᵢ = (cos αᵢ, sin αᵢ, 0) (radial), tᵢ = e_z × uᵢ (tangential) and the
/// leg vector nᵢ = D_i − B_i (platform joint minus slider joint, |nᵢ| = l):
///   nᵢ = l eᵢ,  eᵢ = cos θ cos γ uᵢ + sin γ tᵢ − sin θ cos γ e_z.
/// Projected on x, y, z this is exactly Minh 2020 eq. (12) once the slider depth is
/// written as dᵢ = −hᵢ (z_p = −dᵢ − l sin θᵢ cos γᵢ = hᵢ + n_iz).
/// Sign consequences in our frame: a leg whose slider is above the platform
/// (n_iz < 0) has sin θᵢ > 0; a leg leaning toward the axis (nᵢ·uᵢ < 0) has
/// cos θᵢ < 0, so the minh2020 machine runs at θᵢ ∈ (π/2, π). γᵢ ∈ [−π/2, π/2].

#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm::delta {

/// eᵢ(θ, γ) and its partial derivatives, all in world axes (unit-free).
template <class Scalar>
struct LegDirection {
  Vec3<Scalar> e{Vec3<Scalar>::Zero()};                ///< unit leg direction, nᵢ = l e
  Vec3<Scalar> e_theta{Vec3<Scalar>::Zero()};          ///< ∂e/∂θ (|·| = cos γ, ⊥ e)
  Vec3<Scalar> e_gamma{Vec3<Scalar>::Zero()};          ///< ∂e/∂γ (|·| = 1, ⊥ e, ⊥ e_θ)
  Vec3<Scalar> e_theta_theta{Vec3<Scalar>::Zero()};    ///< ∂²e/∂θ²
  Vec3<Scalar> e_theta_gamma{Vec3<Scalar>::Zero()};    ///< ∂²e/∂θ∂γ
  Vec3<Scalar> e_gamma_gamma{Vec3<Scalar>::Zero()};    ///< ∂²e/∂γ²
  /// Cardan axes: the bar's angular velocity is ω = θ̇ axis_theta + γ̇ axis_gamma
  /// (θ about the fixed tangential axis tᵢ, then γ about the once-rotated e_z).
  Vec3<Scalar> axis_theta{Vec3<Scalar>::Zero()};
  Vec3<Scalar> axis_gamma{Vec3<Scalar>::Zero()};
};

/// Fills `out` for leg axes (uᵢ, tᵢ = e_z × uᵢ) at the angles (θ, γ).
/// Minh 2020 eq. (12): e = cθ cγ u + sγ t − sθ cγ e_z.
template <class Scalar>
void compute_leg_direction(const Vec3<Scalar>& u_W, const Scalar& theta_rad, const Scalar& gamma_rad,
                           LegDirection<Scalar>& out) {
  using std::cos;
  using std::sin;
  const Vec3<Scalar> t_W(-u_W[1], u_W[0], Scalar(0));
  const Vec3<Scalar> z_W(Scalar(0), Scalar(0), Scalar(1));
  const Scalar ct = cos(theta_rad), st = sin(theta_rad);
  const Scalar cg = cos(gamma_rad), sg = sin(gamma_rad);
  out.e = (ct * cg) * u_W + sg * t_W - (st * cg) * z_W;
  // ∂/∂θ and ∂/∂γ of the line above.
  out.e_theta = -(st * cg) * u_W - (ct * cg) * z_W;
  out.e_gamma = -(ct * sg) * u_W + cg * t_W + (st * sg) * z_W;
  out.e_theta_theta = -(ct * cg) * u_W + (st * cg) * z_W;
  out.e_theta_gamma = (st * sg) * u_W + (ct * sg) * z_W;
  out.e_gamma_gamma = -(ct * cg) * u_W - sg * t_W + (st * cg) * z_W;
  // e = R_t(θ) R_z(γ) u: ω = θ̇ t + γ̇ R_t(θ) e_z,  R_t(θ) e_z = sθ u + cθ e_z.
  out.axis_theta = t_W;
  out.axis_gamma = st * u_W + ct * z_W;
}

/// The inverse chart: (θ, γ) of the leg vector n_W (any length > 0) of the
/// leg with radial axis u_W. γ = atan2(n·t, √((n·u)² + n_z²)) ∈ [−π/2, π/2],
/// θ = atan2(−n_z, n·u). Undefined (gimbal lock) when n ∥ tᵢ.
template <class Scalar>
void compute_leg_angles(const Vec3<Scalar>& u_W, const Vec3<Scalar>& n_W, Scalar& theta_rad,
                        Scalar& gamma_rad) {
  using std::atan2;
  using std::sqrt;
  const Scalar n_u = u_W[0] * n_W[0] + u_W[1] * n_W[1];
  const Scalar n_t = -u_W[1] * n_W[0] + u_W[0] * n_W[1];
  const Scalar n_z = n_W[2];
  theta_rad = atan2(-n_z, n_u);
  gamma_rad = atan2(n_t, sqrt(n_u * n_u + n_z * n_z));
}

}  // namespace pkm::delta
