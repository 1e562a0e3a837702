#pragma once
/// \file velocity_kinematics.hpp
/// Velocity-level kinematics of the linear delta at a configuration: the
/// actuation Jacobian ḣ = J_h_p ṗ and its inverse, the constraint Jacobians
/// and null-space matrices of Minh & Quyen 2020 Model 2 (6 redundant
/// coordinates, eq. (2)–(4), (17)–(19)) and Model 1 (12 coordinates, eq.
/// (6), (12)–(13)), and the Jacobians of the legs. Derivation:
/// docs/delta-kinematics.md §5. Fixed size, allocation-free.

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/leg_angles.hpp"
#include "pkm/delta/model.hpp"

namespace pkm::delta {

/// A leg counts as horizontal (actuation singular) when |n_iz| ≤ this × l in
/// the precision of Real: 64 √ε. n_iz = √(l² − ρ²) is resolved to about √ε l
/// near zero (l² − ρ² to ε l²), so below 64 of those units the rows of J_h_p
/// (∝ 1/n_iz) carry more than ~2 % rounding error. double: 9.5e-7 (within
/// 1e-6 rad of horizontal, J_h_p entries above 10⁶); float: 0.022 (1.3°).
template <class Real>
constexpr Real leg_horizontal_tolerance() {
  return Real(64) * sqrt_epsilon_of<Real>();
}
/// The double value of leg_horizontal_tolerance (9.5e-7).
inline constexpr double kLegHorizontalTolerance = leg_horizontal_tolerance<double>();

template <class Scalar> using Mat912 = Eigen::Matrix<Scalar, 9, 12>;
template <class Scalar> using Mat123 = Eigen::Matrix<Scalar, 12, 3>;

template <class Scalar>
struct VelocityKinematics {
  /// ḣ = J_h_p ṗ, row i = nᵢᵀ / n_iz (from nᵢ·ṅᵢ = 0, ṅᵢ = ṗ − ḣᵢ e_z).
  Mat3<Scalar> J_h_p{Mat3<Scalar>::Zero()};
  /// ṗ = J_p_h ḣ = J_h_p⁻¹ ḣ.
  Mat3<Scalar> J_p_h{Mat3<Scalar>::Zero()};
  /// Model 2: Φ_s = ∂f/∂s, s = (h₁, h₂, h₃, x, y, z),
  /// fᵢ = l² − |p − cᵢ − hᵢ e_z|² (Minh 2020 eq. (4), d = −h): row i = [2 n_iz eᵢᵀ, −2 nᵢᵀ].
  Mat36<Scalar> Phi_s{Mat36<Scalar>::Zero()};
  /// Model 2 null space ṡ = R ḣ, R = [I; −Φ_z⁻¹ Φ_a] = [I; J_p_h] (Minh 2020 eq. (17), (19);
  /// the printed (17) lacks the minus sign that (18) Φ_s R = 0 requires).
  Mat63<Scalar> R_s_h{Mat63<Scalar>::Zero()};
  /// ṅᵢ = J_n_p[i] ṗ = (I − e_z J_h_p.row(i)) ṗ.
  std::array<Mat3<Scalar>, 3> J_n_p{};
  /// Leg angular velocity ω_Lᵢ = nᵢ × ṅᵢ / l² = J_wleg_p[i] ṗ: the part ⊥ nᵢ, which is
  /// all a parallelogram bar has (its bars stay parallel to nᵢ; spin about nᵢ has
  /// no inertia, I_x = 0 in Minh 2020).
  std::array<Mat3<Scalar>, 3> J_wleg_p{};
  /// Leg COM (bar midpoint, Minh 2020 Model 1) velocity v_Lᵢ = ½(ṗ + ḣᵢ e_z) = J_vleg_p[i] ṗ.
  std::array<Mat3<Scalar>, 3> J_vleg_p{};
  /// Model-1 chart at this configuration (e, derivatives, Cardan axes) per leg.
  std::array<LegDirection<Scalar>, 3> leg_direction{};
  /// θ̇ = J_theta_p ṗ, γ̇ = J_gamma_p ṗ (row i = leg i):
  /// θ̇ᵢ = e_θ·ṅᵢ / (l cos²γᵢ), γ̇ᵢ = e_γ·ṅᵢ / l (e_θ ⊥ e_γ, |e_θ| = cos γ, |e_γ| = 1).
  Mat3<Scalar> J_theta_p{Mat3<Scalar>::Zero()};
  Mat3<Scalar> J_gamma_p{Mat3<Scalar>::Zero()};
  /// Model-1 bar angular velocity (Cardan joint) ω = θ̇ axis_θ + γ̇ axis_γ = J_wcardan_p[i] ṗ;
  /// its part ⊥ nᵢ equals J_wleg_p[i] ṗ, plus a spin θ̇ sin γ about eᵢ.
  std::array<Mat3<Scalar>, 3> J_wcardan_p{};
  /// Model 1: Φ = ∂f/∂s (9×12), s = (h₁, θ₁, γ₁, h₂, θ₂, γ₂, h₃, θ₃, γ₃, x, y, z),
  /// f_{3i..3i+2} = cᵢ + hᵢ e_z + l eᵢ(θᵢ, γᵢ) − p (Minh 2020 eq. (12)–(13), d = −h).
  Mat912<Scalar> Phi_s12{Mat912<Scalar>::Zero()};
  /// Model 1 null space ṡ = R₁₂ ḣ (12×3).
  Mat123<Scalar> R_s12_h{Mat123<Scalar>::Zero()};
};

/// Fills `vel` at `config` (from compute_inverse_kinematics or
/// compute_forward_kinematics). Returns kActuationSingular when a leg is
/// (nearly) horizontal, |n_iz| ≤ leg_horizontal_tolerance l, or at Model-1 gimbal
/// lock cos γᵢ ≤ leg_horizontal_tolerance
/// (that needs a horizontal leg too); outputs are then incomplete.
template <class Scalar>
KinematicsStatus compute_velocity_kinematics(const Model<Scalar>& model,
                                             const Configuration<Scalar>& config,
                                             VelocityKinematics<Scalar>& vel) {
  using std::abs;
  using std::cos;
  using R_t = Real<Scalar>;
  const Scalar l = model.parameters().rod_length_m;
  const R_t horizontal = leg_horizontal_tolerance<R_t>();
  const R_t horizontal_l = horizontal * real_value(l);
  const Vec3<Scalar> e_z(Scalar(0), Scalar(0), Scalar(1));
  Mat3<Scalar> N;          // rows nᵢᵀ
  Vec3<Scalar> n_z;        // n_iz
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& n = config.n_BD_W[i];
    if (!(abs(real_value(n[2])) > horizontal_l)) return KinematicsStatus::kActuationSingular;
    N.row(i) = n.transpose();
    n_z[i] = n[2];
    // Minh 2020 eq. (4) differentiated: nᵢ·(ṗ − ḣᵢ e_z) = 0.
    vel.J_h_p.row(i) = n.transpose() / n[2];
  }
  // J_p_h = N⁻¹ diag(n_z): inverse of diag(1/n_z) N.
  vel.J_p_h = N.inverse() * n_z.asDiagonal();

  // Model 2 (Minh 2020 eq. (4), (17)–(19)).
  vel.Phi_s.setZero();
  vel.R_s_h.setZero();
  for (int i = 0; i < 3; ++i) {
    vel.Phi_s(i, i) = Scalar(2) * n_z[i];
    vel.Phi_s.template block<1, 3>(i, 3) = Scalar(-2) * N.row(i);
    vel.R_s_h(i, i) = Scalar(1);
  }
  vel.R_s_h.template bottomRows<3>() = vel.J_p_h;

  const Scalar inv_l = Scalar(1) / l;
  const Scalar inv_l2 = inv_l * inv_l;
  vel.Phi_s12.setZero();
  vel.R_s12_h.setZero();
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& n = config.n_BD_W[i];
    vel.J_n_p[i] = Mat3<Scalar>::Identity() - e_z * vel.J_h_p.row(i);
    vel.J_wleg_p[i] = inv_l2 * (skew(n) * vel.J_n_p[i]);
    vel.J_vleg_p[i] = Scalar(0.5) * Mat3<Scalar>::Identity();
    vel.J_vleg_p[i].row(2) += Scalar(0.5) * vel.J_h_p.row(i);

    LegDirection<Scalar>& d = vel.leg_direction[i];
    compute_leg_direction(model.column_direction(i), config.theta_rad[i], config.gamma_rad[i], d);
    const Scalar cg = cos(config.gamma_rad[i]);
    if (!(real_value(cg) > horizontal)) return KinematicsStatus::kActuationSingular;
    // ṅ = l (e_θ θ̇ + e_γ γ̇), project on the orthogonal pair (e_θ, e_γ).
    vel.J_theta_p.row(i) = (d.e_theta.transpose() * vel.J_n_p[i]) * (inv_l / (cg * cg));
    vel.J_gamma_p.row(i) = (d.e_gamma.transpose() * vel.J_n_p[i]) * inv_l;
    vel.J_wcardan_p[i] = d.axis_theta * vel.J_theta_p.row(i) + d.axis_gamma * vel.J_gamma_p.row(i);

    // Model 1 constraint Jacobian, rows 3i..3i+2 (Minh 2020 eq. (12)–(13), d = −h).
    vel.Phi_s12.template block<3, 1>(3 * i, 3 * i) = e_z;
    vel.Phi_s12.template block<3, 1>(3 * i, 3 * i + 1) = l * d.e_theta;
    vel.Phi_s12.template block<3, 1>(3 * i, 3 * i + 2) = l * d.e_gamma;
    vel.Phi_s12.template block<3, 3>(3 * i, 9) = -Mat3<Scalar>::Identity();
    // Model 1 null space: ḣ passes through, (θ̇, γ̇) and ṗ via J_p_h.
    vel.R_s12_h(3 * i, i) = Scalar(1);
    vel.R_s12_h.row(3 * i + 1) = vel.J_theta_p.row(i) * vel.J_p_h;
    vel.R_s12_h.row(3 * i + 2) = vel.J_gamma_p.row(i) * vel.J_p_h;
  }
  vel.R_s12_h.template bottomRows<3>() = vel.J_p_h;
  return KinematicsStatus::kOk;
}

}  // namespace pkm::delta
