#pragma once
/// \file redundant_dynamics.hpp
/// Equations of motion of the 3-PRS in the redundant coordinates
/// s = (z, α, β, h₁, h₂, h₃) with the three rod-length loop closures
///
///   Φᵢ(s) = (|B_i(z,α,β) − A_i(hᵢ)|² − l²) / (2l) = 0            (docs/forward-dynamics.md eq. (F1))
///
/// and the generalised force balance by virtual power (Kane's form), built
/// from every body's velocity as a function of (s, v), v = ṡ:
///
///   r(s, v, v̇) = M(s) v̇ + c(s, v) − Q(s, v, F, w) = Σ_b J_bᵀ (inertial − applied)   (eq. (F3)–(F6))
///
/// — an independent path from prs3::compute_dynamics_terms (which works on
/// the minimal q and eliminates h through the rod lengths): here ḣ is a free
/// velocity, the rods' velocities are written from (q̇, ḣ) directly and the
/// mass matrix is never formed. Scalar-templated (double, ceres::Jet: the
/// IDA Jacobian differentiates through it). Allocation-free.

#include <array>
#include <cmath>

#include "pkm/core/friction.hpp"
#include "pkm/core/rotation.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/parasitic_motion.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"
#include "pkm/sim/loads.hpp"

namespace pkm::sim {

/// Which friction terms enter Q. The DAE carries the load-independent part
/// of the prismatic law (coulomb_N, viscous, Stribeck level with f_n = 0,
/// smooth sign) on each slider; the load-dependent μ|f_n| parts need the joint
/// reactions and are not in the forward model (docs/forward-dynamics.md §6).
struct FrictionSwitch {
  bool slider{false};
};

/// Workspace of one evaluation at (s, v): the configuration built from s
/// (h taken from s, not from inverse kinematics) and the platform Jacobians.
template <class Scalar>
struct RedundantData {
  prs3::Configuration<Scalar> config{};
  Mat36<Scalar> J_c{Mat36<Scalar>::Zero()};
  Mat36<Scalar> J_a{Mat36<Scalar>::Zero()};
  Mat3<Scalar> E{Mat3<Scalar>::Identity()};
  Mat3<Scalar> plane_dependent_inverse{Mat3<Scalar>::Identity()};
  Mat63<Scalar> J_xi_q{Mat63<Scalar>::Zero()};
  Mat63<Scalar> J_V_q{Mat63<Scalar>::Zero()};  ///< platform twist V = J_V_q q̇ (plane solve only)
  Vec6<Scalar> V{Vec6<Scalar>::Zero()};        ///< platform twist [v_P; ω]
  Vec6<Scalar> Vd_bias{Vec6<Scalar>::Zero()};  ///< V̇ − J_V_q q̈
  std::array<Vec3<Scalar>, 3> B_d{};           ///< Ḃᵢ
  std::array<Vec3<Scalar>, 3> d_d{};           ///< ḋᵢ = Ḃᵢ − ḣᵢ e_z
  Vec3<Scalar> phi{Vec3<Scalar>::Zero()};      ///< Φ(s), m
  Vec3<Scalar> phi_v{Vec3<Scalar>::Zero()};    ///< Φ_s v, m/s
  Eigen::Matrix<Scalar, 3, 6> Phi_s{Eigen::Matrix<Scalar, 3, 6>::Zero()};  ///< ∂Φ/∂s
};

/// Position level: pose from (z, α, β) with the closed-form (or numerical)
/// parasitic motion, joints B_i, slider points A_i(hᵢ), rod vectors dᵢ, Φ(s).
template <class Scalar>
KinematicsStatus compute_redundant_configuration(const prs3::Model<Scalar>& model,
                                                 const Vec6<Scalar>& s, RedundantData<Scalar>& data) {
  for (int k = 0; k < 6; ++k) {
    if (!is_finite(s[k])) return KinematicsStatus::kNonFiniteInput;
  }
  const prs3::Parameters<Scalar>& p = model.parameters();
  prs3::ParasiticMotion<Scalar> parasitic;
  const KinematicsStatus st = prs3::compute_parasitic_motion(model, s[1], s[2], parasitic);
  if (st != KinematicsStatus::kOk) return st;
  prs3::Configuration<Scalar>& c = data.config;
  c.q = s.template head<3>();
  c.x_m = parasitic.x_m;
  c.y_m = parasitic.y_m;
  c.gamma_rad = parasitic.gamma_rad;
  c.trig = parasitic.trig;
  c.R_WP = rotation_from_trig(p.rotation_chart, parasitic.trig);
  c.p_WP << parasitic.x_m, parasitic.y_m, s[0];
  const Scalar l = p.rod_length_m;
  const Scalar inv_2l = Scalar(1) / (Scalar(2) * l);
  for (int i = 0; i < 3; ++i) {
    c.r_PB_W[i] = c.R_WP * model.platform_joint(i);
    c.p_WB[i] = c.p_WP + c.r_PB_W[i];
    c.h_m[i] = s[3 + i];
    c.p_WA[i] = model.column_foot(i);
    c.p_WA[i][2] = s[3 + i];
    c.d_AB_W[i] = c.p_WB[i] - c.p_WA[i];
    // docs/forward-dynamics.md eq. (F1): Φᵢ = (|dᵢ|² − l²)/(2l) ≈ |dᵢ| − l
    data.phi[i] = (c.d_AB_W[i].squaredNorm() - l * l) * inv_2l;
  }
  return KinematicsStatus::kOk;
}

/// Velocity level at (s, v): platform twist from the plane solve of
/// velocity_kinematics (Wang 2016 eq. (7)), its velocity-product acceleration
/// (the plane constraints differentiated twice, docs/kinematics.md §5), Ḃᵢ,
/// ḋᵢ, Φ_s and Φ_s v. Call after compute_redundant_configuration.
template <class Scalar>
KinematicsStatus compute_redundant_velocity(const prs3::Model<Scalar>& model, const Vec6<Scalar>& v,
                                            RedundantData<Scalar>& data) {
  const prs3::Parameters<Scalar>& p = model.parameters();
  const prs3::Configuration<Scalar>& c = data.config;
  const KinematicsStatus st = prs3::detail::solve_platform_twist(
      model, c, data.J_c, data.J_a, data.E, data.plane_dependent_inverse, data.J_xi_q, data.J_V_q);
  if (st != KinematicsStatus::kOk) return st;
  const Vec3<Scalar> qd = v.template head<3>();
  data.V = data.J_V_q * qd;
  const Vec6<Scalar> xi_d = data.J_xi_q * qd;
  const Vec3<Scalar> w = data.V.template tail<3>();
  const Vec3<Scalar> v_P = data.V.template head<3>();
  const Vec3<Scalar> euler_d = xi_d.template tail<3>();
  const Vec3<Scalar> Ed_euler_d =
      angular_velocity_map_derivative_from_trig(p.rotation_chart, c.trig, euler_d[0], euler_d[1], euler_d[2]) *
      euler_d;
  // tᵢ·(a_P + ω̇ × rᵢ + ω × (ω × rᵢ)) = 0 with ω̇ = E Θ̈ + Ė Θ̇ (docs/kinematics.md §5):
  // the dependent accelerations (ẍ, ÿ, γ̈) at q̈ = 0.
  Vec3<Scalar> rhs;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& t = model.hinge_axis(i);
    const Vec3<Scalar>& r = c.r_PB_W[i];
    rhs[i] = t.dot(w.cross(w.cross(r))) + r.cross(t).dot(Ed_euler_d);
  }
  const Vec3<Scalar> dependent = -(data.plane_dependent_inverse * rhs);
  Vec3<Scalar> euler_dd_bias(Scalar(0), Scalar(0), dependent[2]);
  data.Vd_bias << dependent[0], dependent[1], Scalar(0), data.E * euler_dd_bias + Ed_euler_d;

  const Scalar inv_l = Scalar(1) / p.rod_length_m;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& r = c.r_PB_W[i];
    const Vec3<Scalar>& d = c.d_AB_W[i];
    // Ḃᵢ = v_P + ω × rᵢ; ḋᵢ = Ḃᵢ − ḣᵢ e_z
    data.B_d[i] = v_P + w.cross(r);
    data.d_d[i] = data.B_d[i];
    data.d_d[i][2] -= v[3 + i];
    // eq. (F2): Φ_s = [dᵢᵀ J_Bᵢ, −d_iz eᵢᵀ] / l with J_Bᵢ = J_v + [ω-columns] × rᵢ
    for (int k = 0; k < 3; ++k) {
      const Vec3<Scalar> J_B_col =
          data.J_V_q.template block<3, 1>(0, k) + data.J_V_q.template block<3, 1>(3, k).cross(r);
      data.Phi_s(i, k) = d.dot(J_B_col) * inv_l;
    }
    for (int k = 0; k < 3; ++k) data.Phi_s(i, 3 + k) = Scalar(0);
    data.Phi_s(i, 3 + i) = -d[2] * inv_l;
    data.phi_v[i] = d.dot(data.d_d[i]) * inv_l;
  }
  return KinematicsStatus::kOk;
}

/// The force balance r = M v̇ + c − Q at (s, v, v̇) (eq. (F3)–(F6)), after
/// compute_redundant_velocity on the same (s, v). Bodies:
///  - platform (+ payload) COM C: a_C = a_P + ω̇ × r_PC + ω × (ω × r_PC);
///  - rod i, COM at A + k d (k = com_from_slider / l): v_L = (1−k) ḣ e_z + k Ḃ,
///    ω_L = d × ḋ / l², ω̇_L = d × d̈ / l² (Wang 2016 eq. (11)–(14));
///  - slider i: ḣᵢ, mass m_s + J_m (2π/P)² (weight m_s only).
/// Each rod's inertial-minus-applied force F_L and moment N_L map to the
/// platform point Bᵢ as f_B = k F_L + N_L × d / l² and to hᵢ as
/// (1−k) F_Lz − (N_L × d)_z / l², so the q-part is one J_V_qᵀ [f_P; n_P].
template <class Scalar>
Vec6<Scalar> compute_force_balance(const prs3::Model<Scalar>& model, const Vec6<Scalar>& v,
                                   const Vec6<Scalar>& vd, const AppliedLoads<Scalar>& loads,
                                   FrictionSwitch friction, const RedundantData<Scalar>& data) {
  const prs3::Parameters<Scalar>& p = model.parameters();
  const prs3::Configuration<Scalar>& c = data.config;
  const Vec3<Scalar>& g = p.gravity_W;
  const Vec3<Scalar> qdd = vd.template head<3>();
  const Vec6<Scalar> Vd = data.J_V_q * qdd + data.Vd_bias;
  const Vec3<Scalar> a_P = Vd.template head<3>();
  const Vec3<Scalar> w_d = Vd.template tail<3>();
  const Vec3<Scalar> w = data.V.template tail<3>();

  // Platform: Newton–Euler about its COM, reduced to P.
  const RigidBodyInertia<Scalar>& body = model.platform_body();
  const Vec3<Scalar> r_PC = c.R_WP * body.com_B_m;
  const Mat3<Scalar> I_W = c.R_WP * body.inertia_com_B * c.R_WP.transpose();
  const Vec3<Scalar> a_C = a_P + w_d.cross(r_PC) + w.cross(w.cross(r_PC));
  const Vec3<Scalar> f_C = body.mass_kg * (a_C - g);
  Vec3<Scalar> f_P = f_C - loads.wrench.force_W_N;
  Vec3<Scalar> n_P = I_W * w_d + w.cross(I_W * w) + r_PC.cross(f_C) - loads.wrench.couple_W_Nm;

  Vec6<Scalar> r;
  const Scalar l = p.rod_length_m;
  const Scalar inv_l = Scalar(1) / l;
  const Scalar inv_l2 = inv_l * inv_l;
  const Scalar k = p.rod.com_from_slider_m * inv_l;
  const Scalar m_rod = p.rod.mass_kg;
  const Scalar m_slider = p.slider_mass_kg + model.reflected_rotor_mass_kg();
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& r_i = c.r_PB_W[i];
    const Vec3<Scalar>& d = c.d_AB_W[i];
    const Scalar hd = v[3 + i];
    const Scalar hdd = vd[3 + i];
    // B̈ = a_P + ω̇ × r + ω × (ω × r); d̈ = B̈ − ḧ e_z
    const Vec3<Scalar> B_dd = a_P + w_d.cross(r_i) + w.cross(w.cross(r_i));
    Vec3<Scalar> d_dd = B_dd;
    d_dd[2] -= hdd;
    const Vec3<Scalar> w_L = inv_l2 * d.cross(data.d_d[i]);
    const Vec3<Scalar> w_L_d = inv_l2 * d.cross(d_dd);
    Vec3<Scalar> a_L = k * B_dd;
    a_L[2] += (Scalar(1) - k) * hdd;
    // Rod frame: x along d, y the hinge axis, z = x × y (model.hpp RodInertia).
    Mat3<Scalar> R_WL;
    R_WL.col(0) = d * inv_l;
    R_WL.col(1) = model.hinge_axis(i);
    R_WL.col(2) = R_WL.col(0).cross(R_WL.col(1));
    const Mat3<Scalar> I_L = R_WL * p.rod.inertia_com_L * R_WL.transpose();
    const Vec3<Scalar> F_L = m_rod * (a_L - g);
    const Vec3<Scalar> N_L = I_L * w_L_d + w_L.cross(I_L * w_L);
    const Vec3<Scalar> N_x_d = inv_l2 * N_L.cross(d);
    const Vec3<Scalar> f_B = k * F_L + N_x_d;
    f_P += f_B;
    n_P += r_i.cross(f_B);
    Scalar r_h = (Scalar(1) - k) * F_L[2] - N_x_d[2] + m_slider * hdd - p.slider_mass_kg * g[2] -
                 loads.slider_force_N[i];
    if (friction.slider) {
      // Chen 2021 eq. (33)/(35), load-independent level (f_n = 0); resists ḣ.
      r_h += friction_force(p.friction.prismatic, hd, Scalar(0));
    }
    r[3 + i] = r_h;
  }
  r.template head<3>() = data.J_V_q.template topRows<3>().transpose() * f_P +
                         data.J_V_q.template bottomRows<3>().transpose() * n_P;
  return r;
}

/// Kinetic and potential energy from the body velocities at (s, v) (after
/// compute_redundant_velocity); the rotor adds kinetic energy, no weight.
template <class Scalar>
void compute_redundant_energy(const prs3::Model<Scalar>& model, const Vec6<Scalar>& v,
                              const RedundantData<Scalar>& data, Scalar& kinetic_J, Scalar& potential_J) {
  const prs3::Parameters<Scalar>& p = model.parameters();
  const prs3::Configuration<Scalar>& c = data.config;
  const Vec3<Scalar>& g = p.gravity_W;
  const RigidBodyInertia<Scalar>& body = model.platform_body();
  const Vec3<Scalar> r_PC = c.R_WP * body.com_B_m;
  const Mat3<Scalar> I_W = c.R_WP * body.inertia_com_B * c.R_WP.transpose();
  const Vec3<Scalar> w = data.V.template tail<3>();
  const Vec3<Scalar> v_C = data.V.template head<3>() + w.cross(r_PC);
  kinetic_J = Scalar(0.5) * (body.mass_kg * v_C.squaredNorm() + w.dot(I_W * w));
  potential_J = -body.mass_kg * g.dot(c.p_WP + r_PC);
  const Scalar l = p.rod_length_m;
  const Scalar inv_l = Scalar(1) / l;
  const Scalar k = p.rod.com_from_slider_m * inv_l;
  const Scalar m_slider = p.slider_mass_kg + model.reflected_rotor_mass_kg();
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& d = c.d_AB_W[i];
    const Vec3<Scalar> w_L = inv_l * inv_l * d.cross(data.d_d[i]);
    Vec3<Scalar> v_L = k * data.B_d[i];
    v_L[2] += (Scalar(1) - k) * v[3 + i];
    Mat3<Scalar> R_WL;
    R_WL.col(0) = d * inv_l;
    R_WL.col(1) = model.hinge_axis(i);
    R_WL.col(2) = R_WL.col(0).cross(R_WL.col(1));
    const Mat3<Scalar> I_L = R_WL * p.rod.inertia_com_L * R_WL.transpose();
    kinetic_J += Scalar(0.5) * (p.rod.mass_kg * v_L.squaredNorm() + w_L.dot(I_L * w_L) +
                                m_slider * v[3 + i] * v[3 + i]);
    potential_J -= p.rod.mass_kg * g.dot(c.p_WA[i] + k * d) + p.slider_mass_kg * g.dot(c.p_WA[i]);
  }
}

}  // namespace pkm::sim
