#pragma once
/// \file projected_dynamics.hpp
/// Null-space projection of the delta's constrained equations to minimal
/// form (Minh & Quyen 2020 eq. (17)–(21)), for Model 1 and Model 2. With
/// ṡ = R ḣ (Φ R = 0) and s̈ = R ḧ + Ṙ ḣ, Rᵀ × eq. (15) removes λ (Rᵀ Φᵀ = 0)
/// and Rᵀ τ = F (R's slider rows are the identity):
///
///   M̄ ḧ + C̄ ḣ + ḡ = F                                         (Minh 2020 eq. (20))
///   M̄ = Rᵀ M R,   C̄ = Rᵀ (M Ṙ + C R),   ḡ = Rᵀ g               (Minh 2020 eq. (21))
///
/// in slider coordinates h (F along +Z, N). With C the Christoffel matrix of
/// M(s), Ṁ̄ − 2C̄ = ṘᵀMR − RᵀMṘ + Rᵀ(Ṁ − 2C)R is skew-symmetric (the property
/// Minh 2020 §4 uses). C̄ ḣ is also kept as a vector, Rᵀ(M Ṙ ḣ + C ṡ), from the
/// virtual-power C ṡ. Task-space form in p, with ḣ = J_h_p ṗ,
/// ḧ = J_h_p p̈ + ḧ_bias:
///   M_x p̈ + c_x + g_x = J_h_pᵀ F,  M_x = J_h_pᵀ M̄ J_h_p,
///   c_x = J_h_pᵀ (M̄ ḧ_bias + C̄ ḣ),  g_x = J_h_pᵀ ḡ.
/// Allocation-free, Scalar-templated. docs/delta-dynamics.md §4.

#include <Eigen/Cholesky>
#include <cstdint>

#include "pkm/core/actuator.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/dynamics_model1.hpp"
#include "pkm/delta/dynamics_model2.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/motion_state.hpp"

namespace pkm::delta {

/// Which of Minh 2020's mechanical models to project.
enum class DeltaDynamicsModel {
  kModel1RigidBars,    ///< rigid bars with inertia (Minh 2020 eq. (6)–(14))
  kModel2PointMasses,  ///< half the leg mass at each end (Minh 2020 eq. (2)–(5))
};

/// What a projection computes: everything, or only the minimal form's force
/// terms M̄, C̄ ḣ, ḡ that a joint-space controller and the simulated plant read
/// (no C̄ matrix, no task-space form: about a third less work for Model 1).
enum class ProjectedTerms : std::uint8_t {
  kAll,             ///< M̄, C̄, C̄ ḣ, ḡ and the task-space M_x, c_x, g_x
  kJointSpaceForces,  ///< M̄, C̄ ḣ, ḡ only (C̄ and the task-space terms are left as they were)
};

template <class Scalar>
struct ProjectedDynamics {
  Mat3<Scalar> M_bar{Mat3<Scalar>::Zero()};     ///< Rᵀ M R [kg], symmetric positive definite
  Mat3<Scalar> C_bar{Mat3<Scalar>::Zero()};     ///< Rᵀ (M Ṙ + C R) [kg/s]
  Vec3<Scalar> C_bar_hd{Vec3<Scalar>::Zero()};  ///< Rᵀ (M Ṙ ḣ + C ṡ) [N] (= C̄ ḣ)
  Vec3<Scalar> g_bar{Vec3<Scalar>::Zero()};     ///< Rᵀ g [N]
  Vec3<Scalar> hd{Vec3<Scalar>::Zero()};        ///< ḣ at which C̄ was formed
  // Task-space form (platform position p):
  Mat3<Scalar> M_x{Mat3<Scalar>::Zero()};  ///< J_h_pᵀ M̄ J_h_p [kg]
  Vec3<Scalar> c_x{Vec3<Scalar>::Zero()};  ///< J_h_pᵀ (M̄ ḧ_bias + C̄ ḣ) [N]
  Vec3<Scalar> g_x{Vec3<Scalar>::Zero()};  ///< J_h_pᵀ ḡ [N]
};

namespace detail {
template <class Scalar>
void fill_task_space(const MotionState<Scalar>& state, ProjectedDynamics<Scalar>& out) {
  const Mat3<Scalar>& J = state.vel.J_h_p;
  out.M_x.noalias() = J.transpose() * out.M_bar * J;
  const Vec3<Scalar> joint_bias = out.M_bar * state.rates.hdd_bias + out.C_bar_hd;
  out.c_x.noalias() = J.transpose() * joint_bias;
  out.g_x.noalias() = J.transpose() * out.g_bar;
}
}  // namespace detail

/// Model 1 projected (Minh 2020 eq. (21)), general products over the 12 coordinates.
template <class Scalar>
void project_model1_dynamics(const MotionState<Scalar>& state, const Model1Dynamics<Scalar>& dyn,
                             ProjectedDynamics<Scalar>& out, ProjectedTerms terms = ProjectedTerms::kAll) {
  const Mat123<Scalar> MR = dyn.M * dyn.R;
  out.M_bar.noalias() = dyn.R.transpose() * MR;
  Vec12<Scalar> v = dyn.C_sd;
  v.noalias() += dyn.M * dyn.Rd_hd;
  out.C_bar_hd.noalias() = dyn.R.transpose() * v;
  out.g_bar.noalias() = dyn.R.transpose() * dyn.g;
  out.hd = state.rates.hd;
  if (terms == ProjectedTerms::kJointSpaceForces) return;
  Mat123<Scalar> MRd_CR;
  MRd_CR.noalias() = dyn.M * dyn.Rd;
  MRd_CR.noalias() += dyn.C * dyn.R;
  out.C_bar.noalias() = dyn.R.transpose() * MRd_CR;
  detail::fill_task_space(state, out);
}

/// Model 2 projected, with M diagonal and C = 0 written out:
///   M̄ = m_h I + m_P J_p_hᵀ J_p_h,  C̄ = m_P J_p_hᵀ J̇_p_h,  C̄ ḣ = m_P J_p_hᵀ p̈_bias,
///   ḡ = g_h + J_p_hᵀ g_p.
template <class Scalar>
void project_model2_dynamics(const MotionState<Scalar>& state, const Model2Dynamics<Scalar>& dyn,
                             ProjectedDynamics<Scalar>& out, ProjectedTerms terms = ProjectedTerms::kAll) {
  const Mat3<Scalar>& J = state.vel.J_p_h;
  out.M_bar.noalias() = dyn.platform_mass_kg * (J.transpose() * J);
  out.M_bar.diagonal().array() += dyn.slider_mass_kg;
  out.C_bar_hd.noalias() = dyn.platform_mass_kg * (J.transpose() * state.rates.pdd_bias);
  out.g_bar = dyn.g.template head<3>();
  out.g_bar.noalias() += J.transpose() * dyn.g.template tail<3>();
  out.hd = state.rates.hd;
  if (terms == ProjectedTerms::kJointSpaceForces) return;
  out.C_bar.noalias() = dyn.platform_mass_kg * (J.transpose() * state.Jd_p_h);
  detail::fill_task_space(state, out);
}

/// Slider forces of the minimal form: F = M̄ ḧ + C̄ ḣ + ḡ (Minh 2020 eq. (20)) [N].
template <class Scalar>
Vec3<Scalar> joint_space_forces(const ProjectedDynamics<Scalar>& pd, const Vec3<Scalar>& hdd) {
  return pd.M_bar * hdd + pd.C_bar_hd + pd.g_bar;
}

/// Forward dynamics of the minimal form: ḧ = M̄⁻¹ (F − C̄ ḣ − ḡ) (Cholesky).
template <class Scalar>
Vec3<Scalar> joint_space_accelerations(const ProjectedDynamics<Scalar>& pd, const Vec3<Scalar>& F_N) {
  const Vec3<Scalar> rhs = F_N - pd.C_bar_hd - pd.g_bar;
  return pd.M_bar.llt().solve(rhs);
}

/// Everything the Minh 2020 controllers read, for one model: kinematic state, the
/// constrained model terms and the projection. Preallocated; one per thread.
/// A call for one model leaves the other model's terms as they were (stale).
template <class Scalar>
struct DeltaDynamicsData {
  MotionState<Scalar> state{};
  Model1Dynamics<Scalar> model1{};
  Model2Dynamics<Scalar> model2{};
  ProjectedDynamics<Scalar> projected{};
};

namespace detail {
template <class Scalar>
void project(const Model<Scalar>& model, DeltaDynamicsModel which, DeltaDynamicsData<Scalar>& data,
             ProjectedTerms terms) {
  if (which == DeltaDynamicsModel::kModel1RigidBars) {
    compute_model1_dynamics(model, data.state, data.model1);
    project_model1_dynamics(data.state, data.model1, data.projected, terms);
  } else {
    compute_model2_dynamics(model, data.state, data.model2);
    project_model2_dynamics(data.state, data.model2, data.projected, terms);
  }
}
}  // namespace detail

/// At measured slider heights and rates (h, ḣ): FK, kinematics, model terms,
/// M̄, C̄, ḡ into `data.projected` (with kJointSpaceForces only M̄, C̄ ḣ, ḡ).
/// Returns the kinematics status.
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_projected_dynamics_at_joints(const Model<Scalar>& model, DeltaDynamicsModel which,
                                                      const Vec3<Scalar>& h_m, const Vec3<Scalar>& hd,
                                                      DeltaDynamicsData<Scalar>& data,
                                                      ProjectedTerms terms = ProjectedTerms::kAll) {
  const KinematicsStatus status = compute_motion_state_at_joints(model, h_m, hd, data.state);
  if (status != KinematicsStatus::kOk) return status;
  detail::project(model, which, data, terms);
  return KinematicsStatus::kOk;
}

/// At a platform state (p, ṗ): IK, kinematics, model terms and projection.
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_projected_dynamics_at_position(const Model<Scalar>& model, DeltaDynamicsModel which,
                                                        const Vec3<Scalar>& p_WP, const Vec3<Scalar>& pd,
                                                        DeltaDynamicsData<Scalar>& data) {
  const KinematicsStatus status = compute_motion_state_at_position(model, p_WP, pd, data.state);
  if (status != KinematicsStatus::kOk) return status;
  detail::project(model, which, data, ProjectedTerms::kAll);
  return KinematicsStatus::kOk;
}

/// A generalised force d in the redundant coordinates s (e.g. the disturbance
/// of Minh 2020 §5, minh2020_disturbance.hpp) seen at the sliders: Rᵀ d [N]
/// (Model 1: all 12 entries; Model 2: the first 6), at the state of the last
/// compute_projected_dynamics_* call for the same model. It enters the minimal
/// form as M̄ ḧ + C̄ ḣ + ḡ = F + Rᵀ d (Minh 2020 eq. (20) with the disturbance).
template <class Scalar>
Vec3<Scalar> project_disturbance(DeltaDynamicsModel which, const DeltaDynamicsData<Scalar>& data,
                                 const Vec12<Scalar>& d) {
  if (which == DeltaDynamicsModel::kModel1RigidBars) return data.model1.R.transpose() * d;
  return data.model2.R.transpose() * d.template head<6>();
}

/// Slider forces F [N, along +Z] that hold the delta at rest at slider heights
/// h [m]: forward kinematics, then F = ḡ (ḣ = ḧ = 0 in eq. (20)).
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_holding_forces(const Model<Scalar>& model, DeltaDynamicsModel which,
                                                     const Vec3<Scalar>& h_m, DeltaDynamicsData<Scalar>& data,
                                                     Vec3<Scalar>& F_N) {
  const KinematicsStatus status = compute_projected_dynamics_at_joints(
      model, which, h_m, Vec3<Scalar>(Vec3<Scalar>::Zero()), data, ProjectedTerms::kJointSpaceForces);
  if (status != KinematicsStatus::kOk) return status;
  F_N = data.projected.g_bar;
  return KinematicsStatus::kOk;
}

/// The delta side of the mechanism-generic HoldingForceModel (core/actuator.hpp),
/// on Model 1 (the rigid-bar model the simulated plant integrates).
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_holding_forces(const Model<Scalar>& model, const Vec3<Scalar>& h_m,
                                                     Vec3<Scalar>& F_N) {
  DeltaDynamicsData<Scalar> data;
  return compute_holding_forces(model, DeltaDynamicsModel::kModel1RigidBars, h_m, data, F_N);
}

/// Inverse dynamics along a platform trajectory (p, ṗ, p̈): the slider forces
/// F = M̄ (J_h_p p̈ + ḧ_bias) + C̄ ḣ + ḡ [N, along +Z].
template <class Scalar>
[[nodiscard]] KinematicsStatus compute_inverse_dynamics(const Model<Scalar>& model, DeltaDynamicsModel which,
                                          const Vec3<Scalar>& p_WP, const Vec3<Scalar>& pd,
                                          const Vec3<Scalar>& pdd, DeltaDynamicsData<Scalar>& data,
                                          Vec3<Scalar>& F_N) {
  const KinematicsStatus status = compute_projected_dynamics_at_position(model, which, p_WP, pd, data);
  if (status != KinematicsStatus::kOk) return status;
  const Vec3<Scalar> hdd = data.state.vel.J_h_p * pdd + data.state.rates.hdd_bias;
  F_N = joint_space_forces(data.projected, hdd);
  return KinematicsStatus::kOk;
}

}  // namespace pkm::delta
