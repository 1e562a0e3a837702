#pragma once
/// \file joint_reactions.hpp
/// Newton–Euler inverse dynamics of the 3-PRS with the reaction force and
/// couple in every P, R and S joint and load-dependent friction
/// (Chen 2021 eq. (36)–(52)); an independent second formulation of the drive
/// forces of dynamics.hpp. Derivation: docs/dynamics.md §4.
///
/// Unknowns per leg: f_Sᵢ (force on the platform from rod i at B_i), f_Rᵢ and
/// m_Rᵢ (force and couple on rod i from slider i at A_i), f_Pᵢ and m_Pᵢ (force
/// normal to the guide and couple on slider i from its column) and Fᵢ. The
/// platform's six equations and each rod's moment about its hinge axis form a
/// 9×9 linear system in the f_Sᵢ (constant matrix, so friction iterations
/// only re-solve the right-hand side); everything else follows leg by leg.

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include "pkm/core/friction.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/prs3/dynamics.hpp"

namespace pkm::prs3 {

struct ReactionOptions {
  bool friction{true};        ///< apply model.parameters().friction (false: frictionless)
  int max_iterations{30};     ///< friction ⇄ reaction fixed point
  double tolerance_N{1e-10};  ///< on the change of every force between iterations
};

template <class Scalar>
struct JointReactions {
  Vec3<Scalar> F_N{Vec3<Scalar>::Zero()};             ///< drive force on slider i along +Z (incl. rotor inertia)
  std::array<Vec3<Scalar>, 3> f_P_W{};  ///< on slider i from its column, normal to the guide
  std::array<Vec3<Scalar>, 3> m_P_W{};  ///< couple on slider i from its column
  std::array<Vec3<Scalar>, 3> f_R_W{};  ///< on rod i from slider i at A_i
  std::array<Vec3<Scalar>, 3> m_R_W{};  ///< couple on rod i from slider i (its hinge component is friction)
  std::array<Vec3<Scalar>, 3> f_S_W{};  ///< on the platform from rod i at B_i
  Vec3<Scalar> friction_P_N{Vec3<Scalar>::Zero()};    ///< guide friction force on slider i along +Z
  Vec3<Scalar> friction_R_Nm{Vec3<Scalar>::Zero()};   ///< hinge friction torque on rod i about tᵢ
  std::array<Vec3<Scalar>, 3> friction_S_W{};         ///< ball friction couple on the platform from rod i
  int iterations{0};        ///< friction fixed-point iterations used (1 without friction)
  bool converged{true};
};

namespace detail {
/// A positive floor under a squared norm, so that the norm of a zero vector is
/// tiny but not zero (its direction then multiplies a zero): 1e-300 in double
/// (and Jets), the smallest normal number in float (1e-300 would be 0 there).
template <class Scalar>
Scalar squared_norm_floor() {
  if constexpr (std::is_same_v<Scalar, float>) {
    return std::numeric_limits<float>::min();
  } else {
    return Scalar(1e-300);
  }
}
template <class Scalar>
Scalar safe_norm(const Vec3<Scalar>& v) {
  using std::sqrt;
  return sqrt(v.squaredNorm() + squared_norm_floor<Scalar>());
}
}  // namespace detail

/// Reactions and drive forces for the motion (q, q̇, q̈) under `wrench`.
/// `data` is filled with the kinematics (and M, C q̇, G) at (q, q̇).
template <class Scalar>
KinematicsStatus compute_joint_reactions(const Model<Scalar>& model, const Vec3<Scalar>& q,
                                         const Vec3<Scalar>& qd, const Vec3<Scalar>& qdd,
                                         const PlatformWrench<Scalar>& wrench,
                                         const ReactionOptions& options, DynamicsData<Scalar>& data,
                                         JointReactions<Scalar>& out) {
  using Vec9 = Eigen::Matrix<Scalar, 9, 1>;
  using Mat9 = Eigen::Matrix<Scalar, 9, 9>;
  const KinematicsStatus status = compute_dynamics_terms(model, q, qd, data);
  if (status != KinematicsStatus::kOk) return status;
  const Parameters<Scalar>& p = model.parameters();
  const Configuration<Scalar>& c = data.config;
  const VelocityKinematics<Scalar>& v = data.vel;
  const MotionRates<Scalar>& r = data.rates;
  const Vec3<Scalar>& g = p.gravity_W;

  // Body accelerations a = J q̈ + bias.
  const Vec6<Scalar> Vd = v.J_V_q * qdd + r.Vd_bias;
  const Vec3<Scalar> w = r.V.template tail<3>();
  const Vec3<Scalar> wd = Vd.template tail<3>();
  const Vec3<Scalar> a_C = Vd.template head<3>() + wd.cross(data.r_PC_W) + w.cross(w.cross(data.r_PC_W));
  const Vec3<Scalar> hdd = v.J_h_q * qdd + r.hdd_bias;
  const RigidBodyInertia<Scalar>& body = model.platform_body();

  // Platform, Chen 2021 eq. (36)–(37): Σ f_S = m (a_C − g) − f_ext;
  // Σ (B − C) × f_S + Σ m_S = I ω̇ + ω × I ω − n_ext − (P − C) × f_ext.
  const Vec3<Scalar> platform_force = body.mass_kg * (a_C - g) - wrench.force_W_N;
  const Mat3<Scalar> I_platform_W = c.R_WP * body.inertia_com_B * c.R_WP.transpose();
  const Vec3<Scalar> platform_moment = I_platform_W * wd + w.cross(I_platform_W * w) -
                                       wrench.couple_W_Nm + data.r_PC_W.cross(wrench.force_W_N);
  Mat9 A = Mat9::Zero();
  // Per rod: H_L − (A − C_L) × m_L (a_L − g), the part of the rod's moment
  // balance that does not involve f_S (Chen 2021 eq. (39), (44)–(45)).
  std::array<Vec3<Scalar>, 3> rod_moment, rod_force;
  const Scalar k = p.rod.com_from_slider_m / p.rod_length_m;
  for (int i = 0; i < 3; ++i) {
    A.template block<3, 3>(0, 3 * i).setIdentity();
    const Vec3<Scalar> r_CB = c.p_WB[i] - (c.p_WP + data.r_PC_W);
    A.template block<3, 3>(3, 3 * i) = skew(r_CB);
    const Vec3<Scalar> t_x_d = model.hinge_axis(i).cross(c.d_AB_W[i]);
    A.template block<1, 3>(6 + i, 3 * i) = -t_x_d.transpose();
    const Vec3<Scalar> a_L = v.J_vrod_q[i] * qdd + r.vd_rod_bias[i];
    const Vec3<Scalar> wd_L = v.J_wrod_q[i] * qdd + r.wd_rod_bias[i];
    const Vec3<Scalar>& w_L = r.w_rod[i];
    rod_force[i] = p.rod.mass_kg * (a_L - g);
    const Vec3<Scalar> r_LA = -k * c.d_AB_W[i];  // A − C_L
    const Mat3<Scalar> R_WL = rod_orientation(model, c, i);
    const Mat3<Scalar> I_rod_W = R_WL * p.rod.inertia_com_L * R_WL.transpose();
    rod_moment[i] = I_rod_W * wd_L + w_L.cross(I_rod_W * w_L) - r_LA.cross(rod_force[i]);
  }
  const Eigen::PartialPivLU<Mat9> lu(A);

  const FrictionParameters<Scalar>& fp = p.friction;
  const bool with_friction = options.friction && fp.any();
  for (int i = 0; i < 3; ++i) out.friction_S_W[i].setZero();
  out.friction_R_Nm.setZero();
  out.friction_P_N.setZero();
  Vec9 f_S = Vec9::Zero();
  out.converged = !with_friction;
  out.iterations = 0;
  const int max_iterations = with_friction ? options.max_iterations : 1;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Vec9 b;
    b.template head<3>() = platform_force;
    Vec3<Scalar> moment = platform_moment;
    for (int i = 0; i < 3; ++i) moment -= out.friction_S_W[i];
    b.template segment<3>(3) = moment;
    for (int i = 0; i < 3; ++i) {
      const Vec3<Scalar>& t = model.hinge_axis(i);
      // −(t × d)·f_S = t·(rod_moment + m_S) − τ_R
      b[6 + i] = t.dot(rod_moment[i] + out.friction_S_W[i]) - out.friction_R_Nm[i];
    }
    const Vec9 f_S_new = lu.solve(b);
    const auto change = real_value(Scalar((f_S_new - f_S).cwiseAbs().maxCoeff()));
    // The fixed point's tolerance: options.tolerance_N, or a few rounding
    // units of the largest reaction where the scalar cannot resolve that
    // (float: 4 ε · 100 N ≈ 5e-5 N; in double the option always rules).
    using R = Real<Scalar>;
    const R scale = real_value(Scalar(f_S_new.cwiseAbs().maxCoeff()));
    const R tolerance = std::max(static_cast<R>(options.tolerance_N), R(4) * epsilon_of<Scalar>() * scale);
    f_S = f_S_new;
    out.iterations = iteration + 1;
    if (!with_friction) break;
    // Friction from the reactions just found (Chen 2021 eq. (51)–(52)).
    for (int i = 0; i < 3; ++i) {
      const Vec3<Scalar> fS = f_S.template segment<3>(3 * i);
      const Vec3<Scalar> fR = rod_force[i] + fS;
      // R joint: the rod turns about tᵢ relative to the (non-rotating) slider.
      const Scalar w_t = model.hinge_axis(i).dot(r.w_rod[i]);
      const JointFriction<Scalar>& fr = fp.revolute;
      out.friction_R_Nm[i] = -fr.radius_m * friction_force(fr, fr.radius_m * w_t, detail::safe_norm(fR));
      // S joint: the platform turns relative to the rod with ω − ω_L.
      const Vec3<Scalar> w_rel = w - r.w_rod[i];
      const JointFriction<Scalar>& fs = fp.spherical;
      const Scalar w_rel_norm = detail::safe_norm(w_rel);
      const Scalar torque = fs.radius_m * friction_force(fs, fs.radius_m * w_rel_norm, detail::safe_norm(fS));
      out.friction_S_W[i] = -(torque / w_rel_norm) * w_rel;
    }
    if (iteration > 0 && change <= tolerance) {
      out.converged = true;
      break;
    }
  }

  // Leg by leg: rod force and couple, slider guide reaction, drive force.
  for (int i = 0; i < 3; ++i) {
    out.f_S_W[i] = f_S.template segment<3>(3 * i);
    out.f_R_W[i] = rod_force[i] + out.f_S_W[i];  // Chen 2021 eq. (38)
    // −d × f_S + m_R − m_S = rod_moment  ⇒  m_R (its tᵢ component is the hinge friction)
    out.m_R_W[i] = rod_moment[i] + c.d_AB_W[i].cross(out.f_S_W[i]) + out.friction_S_W[i];
    // Slider (point mass at A_i), Chen 2021 eq. (40)–(42):
    // F e_z + f_P + f_fric e_z − f_R + m_s g = m_s ḧ e_z, f_P ⊥ e_z; couples m_P = m_R.
    Vec3<Scalar> slider = p.slider_mass_kg * (Vec3<Scalar>(Scalar(0), Scalar(0), hdd[i]) - g) + out.f_R_W[i];
    out.f_P_W[i] = Vec3<Scalar>(slider[0], slider[1], Scalar(0));
    out.m_P_W[i] = out.m_R_W[i];
    if (with_friction) {
      const JointFriction<Scalar>& fpr = fp.prismatic;
      out.friction_P_N[i] = -friction_force(fpr, r.hd[i], detail::safe_norm(out.f_P_W[i]));
    }
    out.F_N[i] = slider[2] - out.friction_P_N[i] + model.reflected_rotor_mass_kg() * hdd[i];
  }
  return KinematicsStatus::kOk;
}

}  // namespace pkm::prs3
