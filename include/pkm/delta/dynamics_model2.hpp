#pragma once
/// \file dynamics_model2.hpp
/// Model 2 of Minh & Quyen 2020 (Minh 2020 eq. (2)–(5)): every parallelogram leg
/// is a massless bar with half its mass m₂/2 at each end, so the machine is
/// four translating point masses in the redundant coordinates
///   s = (h₁, h₂, h₃, x, y, z) ∈ ℝ⁶   (Minh 2020: dᵢ = −hᵢ),
/// with three constraints and multipliers λ (Minh 2020 eq. (3)–(4)):
///   M s̈ + C(s, ṡ) ṡ + g(s) + Φ_sᵀ λ = τ = [F; 0],   f(s) = 0,
///   M = diag(m_h, m_h, m_h, m_P, m_P, m_P)  constant, so C = 0 (Minh 2020 eq. (5)),
///   m_h = m₁ + m₂/2 + J_m (2π/P)²  (reflected rotor; inertia, no weight),
///   m_P = m_p + m_payload + 3 m₂/2,
///   fᵢ = l² − |p − cᵢ − hᵢ e_z|²  (Minh 2020 eq. (4) with dᵢ = −hᵢ).
/// Signs: F along +Z (the paper's τ acts along +dᵢ, i.e. down: F = −τ_paper);
/// keeping the paper's sign of f makes λ equal to the paper's λ. The force of
/// leg i on the platform is 2 λᵢ nᵢ (λᵢ < 0: the leg pulls the platform toward
/// its slider). Derivation and paper differences: docs/delta-dynamics.md.

#include <cmath>

#include "pkm/core/types.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/motion_state.hpp"

namespace pkm::delta {

template <class Scalar>
struct Model2Dynamics {
  Vec6<Scalar> s{Vec6<Scalar>::Zero()};   ///< (h₁, h₂, h₃, x, y, z) [m]
  Vec6<Scalar> sd{Vec6<Scalar>::Zero()};  ///< ṡ = R ḣ [m/s]
  Scalar slider_mass_kg{0};    ///< m_h = m₁ + m₂/2 + J_m (2π/P)² (inertia)
  Scalar slider_weight_kg{0};  ///< m₁ + m₂/2 (weight: the rotor has none)
  Scalar platform_mass_kg{0};  ///< m_P = m_p + payload + 3 m₂/2
  Mat6<Scalar> M{Mat6<Scalar>::Zero()};  ///< constant diagonal mass matrix [kg]
  Vec6<Scalar> g{Vec6<Scalar>::Zero()};  ///< gravity generalised force ∂V/∂s [N]
  /// Φ_s = ∂f/∂s (3×6), row i = [2 n_iz eᵢᵀ, −2 nᵢᵀ] (= state.vel.Phi_s).
  Mat36<Scalar> Phi_s{Mat36<Scalar>::Zero()};
  Vec3<Scalar> f{Vec3<Scalar>::Zero()};  ///< constraint residual l² − |nᵢ|² [m²] (≈ 0)
  /// ṡ = R ḣ, R = [I; J_p_h] (Minh 2020 eq. (17), (19), derived sign; Φ_s R = 0).
  Mat63<Scalar> R{Mat63<Scalar>::Zero()};
  Mat63<Scalar> Rd{Mat63<Scalar>::Zero()};   ///< Ṙ = [0; J̇_p_h]
  Vec6<Scalar> Rd_hd{Vec6<Scalar>::Zero()};  ///< Ṙ ḣ = [0; p̈_bias]
};

/// Fills `dyn` at the kinematic state `state` (compute_motion_state_* returned
/// kOk). Allocation-free, no failure mode.
template <class Scalar>
void compute_model2_dynamics(const Model<Scalar>& model, const MotionState<Scalar>& state,
                             Model2Dynamics<Scalar>& dyn) {
  const Parameters<Scalar>& par = model.parameters();
  const Configuration<Scalar>& c = state.config;
  const Vec3<Scalar>& gravity = par.gravity_W;
  const Scalar half_leg = Scalar(0.5) * par.leg_mass_kg;
  // Minh 2020 eq. (3): M = diag(m₁ + m₂/2 (×3), m_p + 3m₂/2 (×3)) (+ rotor, payload).
  dyn.slider_weight_kg = par.slider_mass_kg + half_leg;
  dyn.slider_mass_kg = dyn.slider_weight_kg + reflected_rotor_mass_kg(par);
  dyn.platform_mass_kg = par.platform_mass_kg + par.payload_mass_kg + Scalar(3) * half_leg;
  dyn.M.setZero();
  for (int i = 0; i < 3; ++i) {
    dyn.M(i, i) = dyn.slider_mass_kg;
    dyn.M(3 + i, 3 + i) = dyn.platform_mass_kg;
  }
  // g = ∂V/∂s, V = −Σ (m₁ + m₂/2) g·Bᵢ − m_P g·p  (Minh 2020 eq. (3) prints the z row
  // with the sign of a downward z; ours is Z up, docs/delta-dynamics.md §5).
  for (int i = 0; i < 3; ++i) dyn.g[i] = -dyn.slider_weight_kg * gravity[2];
  dyn.g.template tail<3>() = -dyn.platform_mass_kg * gravity;

  dyn.s.template head<3>() = c.h_m;
  dyn.s.template tail<3>() = c.p_WP;
  dyn.sd.template head<3>() = state.rates.hd;
  dyn.sd.template tail<3>() = state.rates.pd;
  dyn.Phi_s = state.vel.Phi_s;
  const Scalar l = par.rod_length_m;
  for (int i = 0; i < 3; ++i) dyn.f[i] = l * l - c.n_BD_W[i].squaredNorm();
  dyn.R = state.vel.R_s_h;
  dyn.Rd.setZero();
  dyn.Rd.template bottomRows<3>() = state.Jd_p_h;
  dyn.Rd_hd = state.rates.sdd_bias;
}

/// The multipliers λ and slider forces F of Minh 2020 eq. (3) for the motion with
/// slider accelerations hdd at the state of `dyn`: s̈ = R ḧ + Ṙ ḣ, then
///   platform rows:  m_P p̈ + g_p + Φ_zᵀ λ = 0,  Φ_z = −2 N (rows nᵢᵀ)
///   slider rows:    Fᵢ = m_h ḧᵢ + g_hᵢ + 2 n_iz λᵢ.
/// `sdd` receives s̈. Needs N invertible (no forward singularity).
template <class Scalar>
void compute_model2_multipliers(const Model2Dynamics<Scalar>& dyn, const Vec3<Scalar>& hdd, Vec6<Scalar>& sdd,
                                Vec3<Scalar>& lambda, Vec3<Scalar>& F_N) {
  sdd.noalias() = dyn.R * hdd;
  sdd += dyn.Rd_hd;
  const Mat3<Scalar> Phi_z = dyn.Phi_s.template rightCols<3>();
  const Vec3<Scalar> platform = dyn.platform_mass_kg * sdd.template tail<3>() + dyn.g.template tail<3>();
  lambda = -(Phi_z.transpose().inverse() * platform);
  for (int i = 0; i < 3; ++i) {
    F_N[i] = dyn.slider_mass_kg * sdd[i] + dyn.g[i] + dyn.Phi_s(i, i) * lambda[i];
  }
}

/// ½ ṡᵀ M ṡ [J].
template <class Scalar>
Scalar model2_kinetic_energy(const Model2Dynamics<Scalar>& dyn) {
  return Scalar(0.5) * dyn.sd.dot(dyn.M * dyn.sd);
}

/// −Σ (m₁ + m₂/2) g·Bᵢ − m_P g·p [J] (zero at the base plane and origin).
template <class Scalar>
Scalar model2_potential_energy(const Model<Scalar>& model, const Model2Dynamics<Scalar>& dyn,
                               const MotionState<Scalar>& state) {
  const Vec3<Scalar>& gravity = model.parameters().gravity_W;
  Scalar V = -dyn.platform_mass_kg * gravity.dot(state.config.p_WP);
  for (int i = 0; i < 3; ++i) V -= dyn.slider_weight_kg * gravity.dot(state.config.p_WB[i]);
  return V;
}

}  // namespace pkm::delta
