#pragma once
/// \file velocity_kinematics.hpp
/// Velocity-level kinematics of the 3-PRS at a configuration: the actuation
/// and constraint Jacobians (Wang 2016 eq. (6)–(8)), the map from
/// q̇ = (ż, α̇, β̇) to the platform twist and to the slider rates, and the
/// Jacobians of every moving body (rods, sliders) that dynamics needs
/// (Wang 2016 eq. (10)–(12), Chen 2021 eq. (12)–(20)). Derivation:
/// docs/kinematics.md §4. Fixed size, allocation-free.

#include <array>
#include <cmath>

#include "pkm/core/rotation.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::prs3 {

template <class Scalar>
struct VelocityKinematics {
  /// Rows [tᵢᵀ, (rᵢ × tᵢ)ᵀ]: 0 = J_c V (Wang 2016 eq. (7)), rᵢ = B_i − P.
  Mat36<Scalar> J_c{Mat36<Scalar>::Zero()};
  /// Rows [dᵢᵀ, (rᵢ × dᵢ)ᵀ] / d_iz: ḣ = J_a V (Wang 2016 eq. (6)), dᵢ = B_i − A_i.
  Mat36<Scalar> J_a{Mat36<Scalar>::Zero()};
  /// Euler-rate map ω = E Θ̇ at this configuration (Θ = α, β, γ).
  Mat3<Scalar> E{Mat3<Scalar>::Identity()};
  /// Pose rates ξ̇ = (ẋ, ẏ, ż, α̇, β̇, γ̇) = J_xi_q q̇.
  Mat63<Scalar> J_xi_q{Mat63<Scalar>::Zero()};
  /// Platform twist V = [v_P; ω]_W = J_V_q q̇ (v_P of the platform centre P).
  Mat63<Scalar> J_V_q{Mat63<Scalar>::Zero()};
  /// Slider rates ḣ = J_h_q q̇ — "the Jacobian" J of Huang 2025 eq. (15).
  Mat3<Scalar> J_h_q{Mat3<Scalar>::Zero()};
  /// Velocity of spherical joint B_i: Ḃ_i = J_B_q[i] q̇.
  std::array<Mat3<Scalar>, 3> J_B_q{};
  /// Rod angular velocity ω_Lᵢ = J_wrod_q[i] q̇ (world; always along ±tᵢ).
  std::array<Mat3<Scalar>, 3> J_wrod_q{};
  /// Rod centre-of-mass velocity v_Lᵢ = J_vrod_q[i] q̇.
  std::array<Mat3<Scalar>, 3> J_vrod_q{};
  /// Rod angle rates θ̇ = J_theta_q q̇ (angle as in compute_rod_angles).
  Mat3<Scalar> J_theta_q{Mat3<Scalar>::Zero()};
  /// Inverse of the dependent block of the plane constraints, reused by
  /// acceleration kinematics: columns (x, y, γ).
  Mat3<Scalar> plane_dependent_inverse{Mat3<Scalar>::Identity()};
};

/// A rod counts as perpendicular to its column (actuation singular) when
/// |d_iz| ≤ kActuationSingularSqrtEps · √ε · l. d_iz = √(l² − ρᵢ²) is resolved
/// to about √ε · l near zero, so below 64 of those units the rows of J_a (∝ 1/d_iz)
/// carry more than ~2 % rounding error: double 9.5e-7 l (∂h/∂q entries above
/// 10⁶), float 0.022 l (a rod within 1.3° of horizontal).
inline constexpr int kActuationSingularSqrtEps = 64;
/// The plane constraints do not fix (x, y, γ) when the determinant of their
/// dependent block (of size r) is within kConstraintSingularUlps · ε · r of zero.
inline constexpr int kConstraintSingularUlps = 64;

namespace detail {
inline constexpr int kDependent[3] = {0, 1, 5};   // x, y, γ in ξ
inline constexpr int kIndependent[3] = {2, 3, 4};  // z, α, β in ξ

/// The platform-level part shared by the full velocity set and the lean slider
/// Jacobian: J_c, J_a, E, the plane solve and the twist map. docs/kinematics.md §4.
template <class Scalar>
KinematicsStatus solve_platform_twist(const Model<Scalar>& model, const Configuration<Scalar>& config,
                                      Mat36<Scalar>& J_c, Mat36<Scalar>& J_a, Mat3<Scalar>& E,
                                      Mat3<Scalar>& plane_dependent_inverse, Mat63<Scalar>& J_xi_q,
                                      Mat63<Scalar>& J_V_q) {
  using std::abs;
  using R_t = Real<Scalar>;
  const Parameters<Scalar>& p = model.parameters();
  const R_t actuation_singular = R_t(kActuationSingularSqrtEps) * sqrt_epsilon_of<Scalar>() * real_value(p.rod_length_m);
  E = angular_velocity_map_from_trig(p.rotation_chart, config.trig);
  // Plane constraints in pose-rate coordinates: K ξ̇ = J_c T ξ̇ = 0, T = blkdiag(I, E)
  // (Wang 2016 eq. (7)); actuation rows ḣᵢ = [dᵢ; rᵢ × dᵢ]ᵀ V / d_iz (eq. (6)).
  Mat3<Scalar> K_dependent, K_independent;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& t = model.hinge_axis(i);
    const Vec3<Scalar>& r = config.r_PB_W[i];
    const Vec3<Scalar>& d = config.d_AB_W[i];
    const Vec3<Scalar> r_x_t = r.cross(t);
    J_c.row(i) << t.transpose(), r_x_t.transpose();
    if (!(abs(real_value(d[2])) > actuation_singular)) return KinematicsStatus::kActuationSingular;
    const Scalar inv_dz = Scalar(1) / d[2];
    const Vec3<Scalar> r_x_d = r.cross(d);
    J_a.row(i) << inv_dz * d.transpose(), inv_dz * r_x_d.transpose();
    const Vec3<Scalar> rot = E.transpose() * r_x_t;  // ∂/∂(α̇, β̇, γ̇)
    K_dependent.row(i) << t[0], t[1], rot[2];
    K_independent.row(i) << t[2], rot[0], rot[1];
  }
  const R_t constraint_singular = R_t(kConstraintSingularUlps) * epsilon_of<Scalar>() * real_value(p.platform_radius_m);
  if (!(abs(real_value(K_dependent.determinant())) > constraint_singular)) {
    return KinematicsStatus::kConstraintSingular;
  }
  plane_dependent_inverse = K_dependent.inverse();
  const Mat3<Scalar> dependent_q = -(plane_dependent_inverse * K_independent);
  J_xi_q.setZero();
  for (int k = 0; k < 3; ++k) {
    J_xi_q(kIndependent[k], k) = Scalar(1);
    J_xi_q.row(kDependent[k]) = dependent_q.row(k);
  }
  // V = T ξ̇: linear part (ẋ, ẏ, ż), angular part E (α̇, β̇, γ̇).
  J_V_q.template topRows<3>() = J_xi_q.template topRows<3>();
  J_V_q.template bottomRows<3>() = E * J_xi_q.template bottomRows<3>();
  return KinematicsStatus::kOk;
}
}  // namespace detail

/// Fills `vel` at `config` (from compute_inverse_kinematics).
/// Returns kActuationSingular when a rod is perpendicular to its column
/// (|d_iz| ≤ kActuationSingularSqrtEps · √ε · l: double 9.5e-7 l, where ∂h/∂q
/// exceeds 10⁶) and kConstraintSingular when the plane constraints do not fix
/// (x, y, γ); outputs are then incomplete.
template <class Scalar>
KinematicsStatus compute_velocity_kinematics(const Model<Scalar>& model,
                                             const Configuration<Scalar>& config,
                                             VelocityKinematics<Scalar>& vel) {
  const KinematicsStatus status = detail::solve_platform_twist(
      model, config, vel.J_c, vel.J_a, vel.E, vel.plane_dependent_inverse, vel.J_xi_q, vel.J_V_q);
  if (status != KinematicsStatus::kOk) return status;
  vel.J_h_q = vel.J_a * vel.J_V_q;

  const Parameters<Scalar>& p = model.parameters();
  const Scalar l = p.rod_length_m;
  const Scalar inv_l2 = Scalar(1) / (l * l);
  const Scalar k_com = p.rod.com_from_slider_m / l;
  const Scalar s = model.branch_sign();
  const auto J_v = vel.J_V_q.template topRows<3>();
  const auto J_w = vel.J_V_q.template bottomRows<3>();
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& r = config.r_PB_W[i];
    const Vec3<Scalar>& d = config.d_AB_W[i];
    const Vec3<Scalar>& t = model.hinge_axis(i);
    // ω_L = d × ḋ / l² (ω_L ⊥ d, Wang 2016 eq. (11)); d and ḋ lie in the plane
    // ⊥ t, so ω_L = (t·ω_L) t with t·(d × ḋ) = (t × d)·ḋ, and θ̇ = s t·ω_L.
    const Vec3<Scalar> theta_gradient = (s * inv_l2) * t.cross(d);  // ∂θ̇/∂ḋ
    for (int k = 0; k < 3; ++k) {
      // Ḃ = v_P + ω × r
      vel.J_B_q[i].col(k) = J_v.col(k) + J_w.col(k).cross(r);
    }
    // ḋ = Ḃ − ḣ e_z
    vel.J_theta_q.row(i) = theta_gradient.transpose() * vel.J_B_q[i] - theta_gradient[2] * vel.J_h_q.row(i);
    vel.J_wrod_q[i] = s * (t * vel.J_theta_q.row(i));
    // COM at A + k d: v_L = (1 − k) ḣ e_z + k Ḃ (Wang 2016 eq. (12) with k = ½)
    vel.J_vrod_q[i] = k_com * vel.J_B_q[i];
    vel.J_vrod_q[i].row(2) += (Scalar(1) - k_com) * vel.J_h_q.row(i);
  }
  return KinematicsStatus::kOk;
}

/// Only ∂h/∂q (what forward kinematics iterates on); cheaper than the full set.
template <class Scalar>
KinematicsStatus compute_slider_jacobian(const Model<Scalar>& model,
                                         const Configuration<Scalar>& config, Mat3<Scalar>& J_h_q) {
  Mat36<Scalar> J_c, J_a;
  Mat3<Scalar> E, dependent_inverse;
  Mat63<Scalar> J_xi_q, J_V_q;
  const KinematicsStatus status =
      detail::solve_platform_twist(model, config, J_c, J_a, E, dependent_inverse, J_xi_q, J_V_q);
  if (status == KinematicsStatus::kOk) J_h_q = J_a * J_V_q;
  return status;
}

}  // namespace pkm::prs3
