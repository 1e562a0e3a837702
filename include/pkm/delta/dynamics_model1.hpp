#pragma once
/// \file dynamics_model1.hpp
/// Model 1 of Minh & Quyen 2020 (Minh 2020 eq. (6)–(14)): each parallelogram leg is
/// one rigid bar (mass m₂, COM at l/2, inertia I_c about its COM) on a Cardan
/// joint at its slider, the platform a translating point mass. Redundant
/// coordinates (Minh 2020 eq. (6), with dᵢ = −hᵢ):
///   s = (h₁, θ₁, γ₁, h₂, θ₂, γ₂, h₃, θ₃, γ₃, x, y, z) ∈ ℝ¹²,
/// nine constraints (Minh 2020 eq. (12)) and multipliers λ ∈ ℝ⁹ (eq. (7), (14)):
///   M(s) s̈ + C(s, ṡ) ṡ + g(s) + Φᵀ λ = τ = [F₁ 0 0 F₂ 0 0 F₃ 0 0 0 0 0],
///   f_{3i..3i+2}(s) = cᵢ + hᵢ e_z + l eᵢ(θᵢ, γᵢ) − p = 0.
/// λᵢ (3 entries per leg, N) is the force of leg i on the platform; its part
/// along eᵢ is the leg's axial force μᵢ.
///
/// Bar frame L (for I_c): x = eᵢ (along the bar, slider → platform),
/// y = ∂e/∂γ, z = R_t(θ) e_z (the γ axis); with ω = θ̇ tᵢ + γ̇ z_L the body
/// components are ω_L = (θ̇ sin γ, θ̇ cos γ, γ̇). Per leg, in (h, θ, γ)
/// (derivation: docs/delta-dynamics.md §3; the paper's Mᵢ is this with
/// ḋ = −ḣ and a diagonal I_c):
///   M_hh = m₁ + m₂ + J_m (2π/P)²,  M_hθ = −½ m₂ l cθ cγ,  M_hγ = ½ m₂ l sθ sγ,
///   M_θθ = ¼ m₂ l² cγ² + I_xx sγ² + 2 I_xy sγ cγ + I_yy cγ²,
///   M_θγ = I_xz sγ + I_yz cγ,  M_γγ = ¼ m₂ l² + I_zz;  M_p = m_P I.
/// C ṡ by virtual power from the chart's second derivatives; the matrix C by
/// Christoffel symbols of the closed-form ∂M/∂s (Ṁ − 2C skew-symmetric).

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "pkm/core/types.hpp"
#include "pkm/delta/leg_angles.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/motion_state.hpp"

namespace pkm::delta {

template <class Scalar> using Mat12 = Eigen::Matrix<Scalar, 12, 12>;
template <class Scalar> using Vec9 = Eigen::Matrix<Scalar, 9, 1>;

/// One leg's 3×3 block of M(s) in (h, θ, γ) and its partial derivatives.
template <class Scalar>
struct Model1LegInertia {
  Mat3<Scalar> M{Mat3<Scalar>::Zero()};
  Mat3<Scalar> dM_dtheta{Mat3<Scalar>::Zero()};
  Mat3<Scalar> dM_dgamma{Mat3<Scalar>::Zero()};
};

/// M block of one leg at (θ, γ) and ∂/∂θ, ∂/∂γ (closed form, header comment).
/// `slider_mass_kg` is m₁ + J_m (2π/P)²; I_c is par.leg_inertia_com_L.
template <class Scalar>
void compute_model1_leg_inertia(const Parameters<Scalar>& par, const Scalar& slider_mass_kg,
                                const Scalar& theta_rad, const Scalar& gamma_rad, Model1LegInertia<Scalar>& out) {
  using std::cos;
  using std::sin;
  const Scalar m2 = par.leg_mass_kg;
  const Scalar l = par.rod_length_m;
  const Mat3<Scalar>& I = par.leg_inertia_com_L;
  const Scalar a = Scalar(0.5) * m2 * l;       // ½ m₂ l
  const Scalar b = Scalar(0.25) * m2 * l * l;  // ¼ m₂ l²
  const Scalar ct = cos(theta_rad), st = sin(theta_rad);
  const Scalar cg = cos(gamma_rad), sg = sin(gamma_rad);
  Mat3<Scalar>& M = out.M;
  // Minh 2020 eq. (9), Mᵢ, in h = −d and with a full I_c.
  M(0, 0) = slider_mass_kg + m2;
  M(0, 1) = -a * ct * cg;
  M(0, 2) = a * st * sg;
  M(1, 1) = b * cg * cg + I(0, 0) * sg * sg + Scalar(2) * I(0, 1) * sg * cg + I(1, 1) * cg * cg;
  M(1, 2) = I(0, 2) * sg + I(1, 2) * cg;
  M(2, 2) = b + I(2, 2);
  M(1, 0) = M(0, 1);
  M(2, 0) = M(0, 2);
  M(2, 1) = M(1, 2);
  out.dM_dtheta.setZero();
  out.dM_dtheta(0, 1) = out.dM_dtheta(1, 0) = a * st * cg;
  out.dM_dtheta(0, 2) = out.dM_dtheta(2, 0) = a * ct * sg;
  out.dM_dgamma.setZero();
  out.dM_dgamma(0, 1) = out.dM_dgamma(1, 0) = a * ct * sg;
  out.dM_dgamma(0, 2) = out.dM_dgamma(2, 0) = a * st * cg;
  out.dM_dgamma(1, 1) = Scalar(2) * (I(0, 0) - I(1, 1) - b) * sg * cg + Scalar(2) * I(0, 1) * (cg * cg - sg * sg);
  out.dM_dgamma(1, 2) = out.dM_dgamma(2, 1) = I(0, 2) * cg - I(1, 2) * sg;
}

template <class Scalar>
struct Model1Dynamics {
  Vec12<Scalar> s{Vec12<Scalar>::Zero()};   ///< (h₁, θ₁, γ₁, …, x, y, z) [m, rad]
  Vec12<Scalar> sd{Vec12<Scalar>::Zero()};  ///< ṡ = R ḣ
  Scalar slider_mass_kg{0};    ///< m₁ + J_m (2π/P)² (inertia)
  Scalar platform_mass_kg{0};  ///< m_P = m_p + payload
  std::array<Model1LegInertia<Scalar>, 3> leg{};  ///< blocks of M and ∂M
  std::array<Mat3<Scalar>, 3> R_WL{};              ///< bar frames [e, ∂e/∂γ, γ axis]
  Mat12<Scalar> M{Mat12<Scalar>::Zero()};  ///< Minh 2020 eq. (9), block diagonal
  Vec12<Scalar> C_sd{Vec12<Scalar>::Zero()};  ///< C(s, ṡ) ṡ by virtual power (Minh 2020 eq. (10))
  Mat12<Scalar> C{Mat12<Scalar>::Zero()};  ///< Christoffel matrix, C ṡ = C_sd, Ṁ − 2C skew
  Vec12<Scalar> g{Vec12<Scalar>::Zero()};  ///< ∂V/∂s (Minh 2020 eq. (11))
  Mat912<Scalar> Phi{Mat912<Scalar>::Zero()};  ///< ∂f/∂s (Minh 2020 eq. (13)) = state.vel.Phi_s12
  Vec9<Scalar> f{Vec9<Scalar>::Zero()};        ///< constraint residual [m] (≈ 0)
  Mat123<Scalar> R{Mat123<Scalar>::Zero()};    ///< ṡ = R ḣ (Φ R = 0)
  Mat123<Scalar> Rd{Mat123<Scalar>::Zero()};   ///< Ṙ (matrix)
  Vec12<Scalar> Rd_hd{Vec12<Scalar>::Zero()};  ///< Ṙ ḣ (= state.rates.s12dd_bias)
};

/// Fills `dyn` at `state` (compute_motion_state_* returned kOk). Allocation-free.
template <class Scalar>
void compute_model1_dynamics(const Model<Scalar>& model, const MotionState<Scalar>& state,
                             Model1Dynamics<Scalar>& dyn) {
  using std::cos;
  using std::sin;
  const Parameters<Scalar>& par = model.parameters();
  const Configuration<Scalar>& c = state.config;
  const VelocityKinematics<Scalar>& vel = state.vel;
  const MotionRates<Scalar>& rates = state.rates;
  const Vec3<Scalar>& gravity = par.gravity_W;
  const Scalar l = par.rod_length_m;
  const Scalar half_l = Scalar(0.5) * l;
  const Scalar m2 = par.leg_mass_kg;
  const Vec3<Scalar> e_z(Scalar(0), Scalar(0), Scalar(1));
  dyn.slider_mass_kg = par.slider_mass_kg + reflected_rotor_mass_kg(par);
  dyn.platform_mass_kg = par.platform_mass_kg + par.payload_mass_kg;

  dyn.M.setZero();
  dyn.C.setZero();
  for (int i = 0; i < 3; ++i) {
    const int o = 3 * i;
    const Scalar th = c.theta_rad[i], ga = c.gamma_rad[i];
    const Scalar thd = rates.theta_d[i], gad = rates.gamma_d[i];
    dyn.s[o] = c.h_m[i];
    dyn.s[o + 1] = th;
    dyn.s[o + 2] = ga;
    dyn.sd[o] = rates.hd[i];
    dyn.sd[o + 1] = thd;
    dyn.sd[o + 2] = gad;
    Model1LegInertia<Scalar>& leg = dyn.leg[i];
    compute_model1_leg_inertia(par, dyn.slider_mass_kg, th, ga, leg);
    dyn.M.template block<3, 3>(o, o) = leg.M;

    // Christoffel matrix C_jk = Σ_m ½(∂_m M_jk + ∂_k M_jm − ∂_j M_km) ṡ_m; only θ, γ
    // enter M, so ∂_h M = 0 (local index 0 = h, 1 = θ, 2 = γ).
    const Mat3<Scalar> zero = Mat3<Scalar>::Zero();
    const Mat3<Scalar>* dM[3] = {&zero, &leg.dM_dtheta, &leg.dM_dgamma};
    const Scalar qd[3] = {rates.hd[i], thd, gad};
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        Scalar sum(0);
        for (int m = 1; m < 3; ++m) sum += ((*dM[m])(j, k) * qd[m]);
        for (int m = 0; m < 3; ++m) sum += ((*dM[k])(j, m) - (*dM[j])(k, m)) * qd[m];
        dyn.C(o + j, o + k) = Scalar(0.5) * sum;
      }
    }

    // Virtual power (Kane) for the slider + bar of leg i in q = (h, θ, γ):
    //   bar COM  v = ḣ e_z + ½ l (e_θ θ̇ + e_γ γ̇),  a_bias = ½ l (e_θθ θ̇² + 2 e_θγ θ̇γ̇ + e_γγ γ̇²)
    //   bar ω = θ̇ tᵢ + γ̇ z_L,  ω̇_bias = θ̇ γ̇ ∂z_L/∂θ,  z_L = sθ uᵢ + cθ e_z
    //   C q̇ = m₂ J_vᵀ a_bias + J_ωᵀ (I_W ω̇_bias + ω × I_W ω)
    const LegDirection<Scalar>& d = vel.leg_direction[i];
    const Vec3<Scalar>& u = model.column_direction(i);
    const Scalar ct = cos(th), st = sin(th);
    Mat3<Scalar>& R_WL = dyn.R_WL[i];
    R_WL.col(0) = d.e;
    R_WL.col(1) = d.e_gamma;
    R_WL.col(2) = d.axis_gamma;
    const Mat3<Scalar> I_W = R_WL * par.leg_inertia_com_L * R_WL.transpose();
    const Vec3<Scalar> a_bias =
        half_l * ((thd * thd) * d.e_theta_theta + (Scalar(2) * thd * gad) * d.e_theta_gamma + (gad * gad) * d.e_gamma_gamma);
    const Vec3<Scalar> w = thd * d.axis_theta + gad * d.axis_gamma;
    const Vec3<Scalar> wd_bias = (thd * gad) * (ct * u - st * e_z);
    const Vec3<Scalar> torque = I_W * wd_bias + w.cross(I_W * w);
    dyn.C_sd[o] = m2 * a_bias[2];
    dyn.C_sd[o + 1] = m2 * half_l * d.e_theta.dot(a_bias) + d.axis_theta.dot(torque);
    dyn.C_sd[o + 2] = m2 * half_l * d.e_gamma.dot(a_bias) + d.axis_gamma.dot(torque);

    // Minh 2020 eq. (11): V = −m₁ g·Bᵢ − m₂ g·(Bᵢ + ½ l eᵢ) (the rotor has no weight).
    dyn.g[o] = -(par.slider_mass_kg + m2) * gravity[2];
    dyn.g[o + 1] = -m2 * half_l * gravity.dot(d.e_theta);
    dyn.g[o + 2] = -m2 * half_l * gravity.dot(d.e_gamma);
  }
  for (int k = 0; k < 3; ++k) dyn.M(9 + k, 9 + k) = dyn.platform_mass_kg;
  dyn.s.template tail<3>() = c.p_WP;
  dyn.sd.template tail<3>() = rates.pd;
  dyn.C_sd.template tail<3>().setZero();
  dyn.g.template tail<3>() = -dyn.platform_mass_kg * gravity;

  dyn.Phi = vel.Phi_s12;
  for (int i = 0; i < 3; ++i) {
    dyn.f.template segment<3>(3 * i) =
        model.leg_offset(i) + c.h_m[i] * e_z + l * vel.leg_direction[i].e - c.p_WP;
  }
  dyn.R = vel.R_s12_h;
  dyn.Rd_hd = rates.s12dd_bias;

  // Ṙ: rows h 0, rows p J̇_p_h; with ṅᵢ = Kᵢ ḣ, Kᵢ = J_p_h − e_z eᵢᵀ (K̇ᵢ = J̇_p_h):
  //   R_θᵢ = e_θᵀ Kᵢ / (l cγ²),  R_γᵢ = e_γᵀ Kᵢ / l, differentiated in time.
  dyn.Rd.setZero();
  dyn.Rd.template bottomRows<3>() = state.Jd_p_h;
  const Scalar inv_l = Scalar(1) / l;
  for (int i = 0; i < 3; ++i) {
    const LegDirection<Scalar>& d = vel.leg_direction[i];
    const Scalar thd = rates.theta_d[i], gad = rates.gamma_d[i];
    const Scalar cg = cos(c.gamma_rad[i]), sg = sin(c.gamma_rad[i]);
    Mat3<Scalar> K = vel.J_p_h;
    K.row(2) -= Mat3<Scalar>::Identity().row(i);
    const Vec3<Scalar> ed_theta = thd * d.e_theta_theta + gad * d.e_theta_gamma;
    const Vec3<Scalar> ed_gamma = thd * d.e_theta_gamma + gad * d.e_gamma_gamma;
    const Scalar inv_c2 = Scalar(1) / (cg * cg);
    dyn.Rd.row(3 * i + 1) = (ed_theta.transpose() * K + d.e_theta.transpose() * state.Jd_p_h) * (inv_l * inv_c2) +
                            (d.e_theta.transpose() * K) * (inv_l * Scalar(2) * sg * gad * inv_c2 / cg);
    dyn.Rd.row(3 * i + 2) = (ed_gamma.transpose() * K + d.e_gamma.transpose() * state.Jd_p_h) * inv_l;
  }
}

/// The multipliers λ and slider forces F of Minh 2020 eq. (7) for the motion with
/// slider accelerations hdd at the state of `dyn`. With s̈ = R ḧ + Ṙ ḣ and
/// r = M s̈ + C ṡ + g, the rows of eq. (7) read
///   platform:  r_p − Σᵢ λᵢ = 0;   leg i, θ and γ:  r_θ + l e_θ·λᵢ = 0,  r_γ + l e_γ·λᵢ = 0;
///   leg i, h:  Fᵢ = r_h + e_z·λᵢ.
/// With the orthogonal frame (eᵢ, e_θ, e_γ), |e_θ| = cos γ: λᵢ = μᵢ eᵢ + λᵢ⊥,
/// λᵢ⊥ = −r_θ e_θ / (l cos²γ) − r_γ e_γ / l, and Σ μᵢ eᵢ = r_p − Σ λᵢ⊥ (3×3,
/// matrix Nᵀ/l, invertible away from forward singularities). `mu_N` receives
/// the axial leg forces μᵢ (> 0: the leg pushes the platform away from the slider).
template <class Scalar>
void compute_model1_multipliers(const Model<Scalar>& model, const MotionState<Scalar>& state,
                                const Model1Dynamics<Scalar>& dyn, const Vec3<Scalar>& hdd, Vec12<Scalar>& sdd,
                                Vec9<Scalar>& lambda, Vec3<Scalar>& F_N, Vec3<Scalar>& mu_N) {
  using std::cos;
  const Scalar l = model.parameters().rod_length_m;
  sdd.noalias() = dyn.R * hdd;
  sdd += dyn.Rd_hd;
  Vec12<Scalar> r = dyn.C_sd + dyn.g;
  r.noalias() += dyn.M * sdd;
  Mat3<Scalar> E;
  Vec3<Scalar> rhs = r.template tail<3>();
  std::array<Vec3<Scalar>, 3> lambda_perp;
  for (int i = 0; i < 3; ++i) {
    const LegDirection<Scalar>& d = state.vel.leg_direction[i];
    const Scalar cg = cos(state.config.gamma_rad[i]);
    lambda_perp[i] = (-r[3 * i + 1] / (l * cg * cg)) * d.e_theta - (r[3 * i + 2] / l) * d.e_gamma;
    E.col(i) = d.e;
    rhs -= lambda_perp[i];
  }
  mu_N = E.inverse() * rhs;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar> li = mu_N[i] * state.vel.leg_direction[i].e + lambda_perp[i];
    lambda.template segment<3>(3 * i) = li;
    F_N[i] = r[3 * i] + li[2];
  }
}

/// ½ ṡᵀ M ṡ [J].
template <class Scalar>
Scalar model1_kinetic_energy(const Model1Dynamics<Scalar>& dyn) {
  return Scalar(0.5) * dyn.sd.dot(dyn.M * dyn.sd);
}

/// −Σ [m₁ g·Bᵢ + m₂ g·(Bᵢ + ½ nᵢ)] − m_P g·p [J].
template <class Scalar>
Scalar model1_potential_energy(const Model<Scalar>& model, const Model1Dynamics<Scalar>& dyn,
                               const MotionState<Scalar>& state) {
  const Parameters<Scalar>& par = model.parameters();
  const Vec3<Scalar>& gravity = par.gravity_W;
  Scalar V = -dyn.platform_mass_kg * gravity.dot(state.config.p_WP);
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& B = state.config.p_WB[i];
    V -= par.slider_mass_kg * gravity.dot(B);
    V -= par.leg_mass_kg * gravity.dot(B + Scalar(0.5) * state.config.n_BD_W[i]);
  }
  return V;
}

}  // namespace pkm::delta
