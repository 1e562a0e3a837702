#pragma once
/// \file dynamics.hpp
/// Rigid-body dynamics of the 3-PRS in the task coordinates q = (z, α, β):
///
///   M(q) q̈ + C(q, q̇) q̇ + G(q) = J_hᵀ F + J_Vᵀ w_ext          (Huang 2025 eq. (28)–(29))
///
/// assembled by virtual power (Kane's form) from the exact kinetics of every
/// body — platform (+ payload) with its full inertia tensor, rods with a 3-D
/// tensor about a COM anywhere along the rod, sliders (+ the reflected rotor
/// inertia J_m (2π/P)², Wang 2016 eq. (21)–(23)):
///
///   M     = Σ_b  m_b J_vbᵀ J_vb + J_ωbᵀ I_b J_ωb
///   C q̇   = Σ_b  m_b J_vbᵀ a_b,bias + J_ωbᵀ (I_b ω̇_b,bias + ω_b × I_b ω_b)
///   G     = −Σ_b m_b J_vbᵀ g
///
/// Derivation and where each paper's form differs: docs/dynamics.md.

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/acceleration_kinematics.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"

namespace pkm::prs3 {

/// An external wrench on the platform: force applied at the platform centre P
/// and a couple, both in world axes.
template <class Scalar>
struct PlatformWrench {
  Vec3<Scalar> force_W_N{Vec3<Scalar>::Zero()};
  Vec3<Scalar> couple_W_Nm{Vec3<Scalar>::Zero()};
};

/// Workspace for dynamics: kinematics at (q, q̇) plus the task-space terms.
/// Preallocated; one per thread.
template <class Scalar>
struct DynamicsData {
  Configuration<Scalar> config{};
  VelocityKinematics<Scalar> vel{};
  MotionRates<Scalar> rates{};
  Mat3<Scalar> M{Mat3<Scalar>::Zero()};   ///< task-space inertia, kg / kg·m / kg·m²
  Vec3<Scalar> C_qd{Vec3<Scalar>::Zero()};  ///< Coriolis/centrifugal generalised force C(q, q̇) q̇
  Vec3<Scalar> G{Vec3<Scalar>::Zero()};   ///< gravity generalised force
  Vec3<Scalar> r_PC_W{Vec3<Scalar>::Zero()};  ///< platform COM − P, world
};

/// Rod frame in world axes: x along the rod (A→B), y the hinge axis, z = x × y.
template <class Scalar>
Mat3<Scalar> rod_orientation(const Model<Scalar>& model, const Configuration<Scalar>& config, int i) {
  Mat3<Scalar> R;
  const Vec3<Scalar> e = config.d_AB_W[i] / model.parameters().rod_length_m;
  const Vec3<Scalar>& t = model.hinge_axis(i);
  R.col(0) = e;
  R.col(1) = t;
  R.col(2) = e.cross(t);
  return R;
}

/// Kinematics at (q, q̇) and M, C q̇, G into `data`. Allocation-free.
template <class Scalar>
KinematicsStatus compute_dynamics_terms(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                        const Vec3<Scalar>& qd, DynamicsData<Scalar>& data) {
  KinematicsStatus status = compute_inverse_kinematics(model, q, data.config);
  if (status != KinematicsStatus::kOk) return status;
  status = compute_velocity_kinematics(model, data.config, data.vel);
  if (status != KinematicsStatus::kOk) return status;
  compute_motion_rates(model, data.config, data.vel, qd, data.rates);

  const Parameters<Scalar>& p = model.parameters();
  const Configuration<Scalar>& c = data.config;
  const VelocityKinematics<Scalar>& v = data.vel;
  const MotionRates<Scalar>& r = data.rates;
  const Vec3<Scalar>& g = p.gravity_W;
  Mat3<Scalar>& M = data.M;
  Vec3<Scalar>& Cqd = data.C_qd;
  Vec3<Scalar>& G = data.G;

  // Platform (+ payload): v_C = v_P + ω × r_PC.
  const RigidBodyInertia<Scalar>& body = model.platform_body();
  data.r_PC_W = c.R_WP * body.com_B_m;
  const Vec3<Scalar> w = r.V.template tail<3>();
  const Vec3<Scalar> wd_bias = r.Vd_bias.template tail<3>();
  Mat3<Scalar> J_vC;
  for (int k = 0; k < 3; ++k) {
    J_vC.col(k) = v.J_V_q.template topRows<3>().col(k) + v.J_V_q.template bottomRows<3>().col(k).cross(data.r_PC_W);
  }
  const Vec3<Scalar> aC_bias =
      r.Vd_bias.template head<3>() + wd_bias.cross(data.r_PC_W) + w.cross(w.cross(data.r_PC_W));
  // Rotational terms in platform axes (I_B constant there): with ω_B = R_WPᵀ ω,
  // J_ωᵀ(I_W ω̇ + ω × I_W ω) = J_ωBᵀ(I_B ω̇_B + ω_B × I_B ω_B), J_ωB = R_WPᵀ J_ω.
  const Mat3<Scalar> J_wB = c.R_WP.transpose() * v.J_V_q.template bottomRows<3>();
  const Vec3<Scalar> w_B = c.R_WP.transpose() * w;
  const Vec3<Scalar> wd_bias_B = c.R_WP.transpose() * wd_bias;
  const Mat3<Scalar>& I_B = body.inertia_com_B;
  M.noalias() = body.mass_kg * (J_vC.transpose() * J_vC);
  M.noalias() += J_wB.transpose() * (I_B * J_wB);
  Cqd.noalias() = body.mass_kg * (J_vC.transpose() * aC_bias);
  Cqd.noalias() += J_wB.transpose() * (I_B * wd_bias_B + w_B.cross(I_B * w_B));
  G.noalias() = -body.mass_kg * (J_vC.transpose() * g);

  // Rods: rotation about their hinges, COM anywhere along the rod.
  const Scalar m_rod = p.rod.mass_kg;
  const Scalar m_slider = p.slider_mass_kg + model.reflected_rotor_mass_kg();
  // A rod turns about its hinge axis t only (t fixed in the world, the rod in
  // the plane ⊥ t): ω_L = θ̇ t, ω̇_L = θ̈ t. Its rotational terms projected on q,
  // J_ωᵀ(I ω̇ + ω × I ω), reduce to I_tt J_θᵀ θ̈ — tᵀ(ω × Iω) = 0 and
  // tᵀ I t = I_yy of the rod frame (y = t), whatever its products of inertia
  // (docs/dynamics.md §2).
  const Scalar I_hinge = p.rod.inertia_com_L(1, 1);
  for (int i = 0; i < 3; ++i) {
    const Mat3<Scalar>& J_v = v.J_vrod_q[i];
    const Eigen::Matrix<Scalar, 1, 3> J_theta = v.J_theta_q.row(i);
    M.noalias() += m_rod * (J_v.transpose() * J_v);
    M.noalias() += I_hinge * (J_theta.transpose() * J_theta);
    Cqd.noalias() += m_rod * (J_v.transpose() * r.vd_rod_bias[i]);
    Cqd.noalias() += (I_hinge * r.theta_dd_bias[i]) * J_theta.transpose();
    G.noalias() -= m_rod * (J_v.transpose() * g);
    // Slider i moves along +Z with ḣᵢ = J_h.row(i) q̇; the rotor adds inertia, not weight.
    const Eigen::Matrix<Scalar, 1, 3> J_hi = v.J_h_q.row(i);
    M.noalias() += m_slider * (J_hi.transpose() * J_hi);
    Cqd.noalias() += (m_slider * r.hdd_bias[i]) * J_hi.transpose();
    G.noalias() -= (p.slider_mass_kg * g[2]) * J_hi.transpose();
  }
  return KinematicsStatus::kOk;
}

/// Generalised force of an external platform wrench: J_Vᵀ [f; n].
template <class Scalar>
Vec3<Scalar> generalized_wrench(const DynamicsData<Scalar>& data, const PlatformWrench<Scalar>& wrench) {
  return data.vel.J_V_q.template topRows<3>().transpose() * wrench.force_W_N +
         data.vel.J_V_q.template bottomRows<3>().transpose() * wrench.couple_W_Nm;
}

/// Inverse dynamics (frictionless, virtual power): the slider forces F (N, along
/// +Z, including the reflected rotor inertia) that produce q̈ at (q, q̇):
///   J_hᵀ F = M q̈ + C q̇ + G − J_Vᵀ w_ext.
template <class Scalar>
KinematicsStatus compute_inverse_dynamics(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                          const Vec3<Scalar>& qd, const Vec3<Scalar>& qdd,
                                          const PlatformWrench<Scalar>& wrench,
                                          DynamicsData<Scalar>& data, Vec3<Scalar>& F_N) {
  const KinematicsStatus status = compute_dynamics_terms(model, q, qd, data);
  if (status != KinematicsStatus::kOk) return status;
  const Vec3<Scalar> tau_q = data.M * qdd + data.C_qd + data.G - generalized_wrench(data, wrench);
  F_N = data.vel.J_h_q.transpose().inverse() * tau_q;
  return KinematicsStatus::kOk;
}

/// Forward dynamics in minimal coordinates at (q, q̇) for slider forces F:
///   q̈ = M⁻¹ (J_hᵀ F + J_Vᵀ w_ext − C q̇ − G).
template <class Scalar>
KinematicsStatus compute_forward_dynamics(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                          const Vec3<Scalar>& qd, const Vec3<Scalar>& F_N,
                                          const PlatformWrench<Scalar>& wrench,
                                          DynamicsData<Scalar>& data, Vec3<Scalar>& qdd) {
  const KinematicsStatus status = compute_dynamics_terms(model, q, qd, data);
  if (status != KinematicsStatus::kOk) return status;
  const Vec3<Scalar> rhs =
      data.vel.J_h_q.transpose() * F_N + generalized_wrench(data, wrench) - data.C_qd - data.G;
  qdd = data.M.llt().solve(rhs);
  return KinematicsStatus::kOk;
}

/// The slider accelerations ḧ (m/s²) the model gives for slider forces F (N)
/// at the state whose terms are in `data` (compute_dynamics_terms), without
/// external wrench: q̈ = M⁻¹ (J_hᵀ F − C q̇ − G) (Huang 2025 eq. (28)–(29)),
/// ḧ = J_h q̈ + ḣ_bias. The model observer's input (control/model_observer.hpp).
/// Allocation-free.
template <class Scalar>
Vec3<Scalar> joint_space_accelerations(const DynamicsData<Scalar>& data, const Vec3<Scalar>& F_N) {
  const Vec3<Scalar> qdd = data.M.llt().solve(data.vel.J_h_q.transpose() * F_N - data.C_qd - data.G);
  return data.vel.J_h_q * qdd + data.rates.hdd_bias;
}

/// Kinetic energy ½ q̇ᵀ M q̇ and potential energy −Σ m g·c (platform, rods,
/// sliders; the rotor has no weight) at the state in `data`.
template <class Scalar>
Scalar kinetic_energy(const DynamicsData<Scalar>& data) {
  return Scalar(0.5) * data.rates.qd.dot(data.M * data.rates.qd);
}

template <class Scalar>
Scalar potential_energy(const Model<Scalar>& model, const DynamicsData<Scalar>& data) {
  const Parameters<Scalar>& p = model.parameters();
  const Configuration<Scalar>& c = data.config;
  const Vec3<Scalar>& g = p.gravity_W;
  Scalar V = -model.platform_body().mass_kg * g.dot(c.p_WP + data.r_PC_W);
  const Scalar k = p.rod.com_from_slider_m / p.rod_length_m;
  for (int i = 0; i < 3; ++i) {
    V -= p.rod.mass_kg * g.dot(c.p_WA[i] + k * c.d_AB_W[i]);
    V -= p.slider_mass_kg * g.dot(c.p_WA[i]);
  }
  return V;
}

}  // namespace pkm::prs3
