#pragma once
/// \file acceleration_kinematics.hpp
/// Rates and velocity-product ("bias", J̇ẋ) accelerations of the linear delta:
/// every acceleration is  a = J ẍ + a_bias(x, ẋ). Two directions:
///   task space  ḧ = J_h_p p̈ + ḧ_bias,           ḧ_bias,i = |ṅᵢ|² / n_iz;
///   joint space p̈ = J_p_h ḧ + p̈_bias,  p̈_bias = −J_p_h ḧ_bias;
/// and for the redundant coordinates of Minh 2020 Model 2 / Model 1
///   s̈ = R(s) ḧ + Ṙ ḣ  (Minh 2020 eq. (19) differentiated, used in (20)–(21)).
/// Derivation: docs/delta-kinematics.md §6.

#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "pkm/core/types.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/velocity_kinematics.hpp"

namespace pkm::delta {

template <class Scalar> using Vec12 = Eigen::Matrix<Scalar, 12, 1>;

template <class Scalar>
struct MotionRates {
  Vec3<Scalar> pd{Vec3<Scalar>::Zero()};   ///< ṗ [m/s]
  Vec3<Scalar> hd{Vec3<Scalar>::Zero()};   ///< ḣ = J_h_p ṗ
  std::array<Vec3<Scalar>, 3> nd{};        ///< ṅᵢ = ṗ − ḣᵢ e_z
  std::array<Vec3<Scalar>, 3> w_leg{};     ///< leg angular velocity ⊥ nᵢ (nᵢ × ṅᵢ / l²)
  std::array<Vec3<Scalar>, 3> v_leg{};     ///< leg COM velocity ½(ṗ + ḣᵢ e_z)
  std::array<Vec3<Scalar>, 3> w_cardan{};  ///< Model-1 bar angular velocity θ̇ axis_θ + γ̇ axis_γ
  Vec3<Scalar> theta_d{Vec3<Scalar>::Zero()};  ///< θ̇ᵢ
  Vec3<Scalar> gamma_d{Vec3<Scalar>::Zero()};  ///< γ̇ᵢ

  // Task-space bias terms (the accelerations when p̈ = 0):
  Vec3<Scalar> hdd_bias{Vec3<Scalar>::Zero()};         ///< ḧ − J_h_p p̈ ("J̇ ṗ")
  Vec3<Scalar> theta_dd_bias_p{Vec3<Scalar>::Zero()};  ///< θ̈ − J_theta_p p̈
  Vec3<Scalar> gamma_dd_bias_p{Vec3<Scalar>::Zero()};  ///< γ̈ − J_gamma_p p̈
  std::array<Vec3<Scalar>, 3> wd_leg_bias{};           ///< ω̇_Lᵢ − J_wleg_p p̈
  std::array<Vec3<Scalar>, 3> vd_leg_bias{};           ///< v̇_Lᵢ − J_vleg_p p̈

  // Joint-space bias terms (the accelerations when ḧ = 0):
  Vec3<Scalar> pdd_bias{Vec3<Scalar>::Zero()};    ///< p̈ − J_p_h ḧ ("J̇_p_h ḣ")
  Vec6<Scalar> sdd_bias{Vec6<Scalar>::Zero()};    ///< Model 2: s̈ − R ḧ = Ṙ ḣ = [0; p̈_bias]
  Vec12<Scalar> s12dd_bias{Vec12<Scalar>::Zero()};  ///< Model 1: s̈ − R₁₂ ḧ = Ṙ₁₂ ḣ
};

namespace detail {
/// θ̈, γ̈ of one leg for a given n̈ (Minh 2020 eq. (12) differentiated twice):
/// n̈/l = e_θ θ̈ + e_γ γ̈ + e_θθ θ̇² + 2 e_θγ θ̇ γ̇ + e_γγ γ̇².
template <class Scalar>
void leg_angle_accelerations(const LegDirection<Scalar>& d, const Scalar& inv_l, const Scalar& cos_gamma,
                             const Vec3<Scalar>& ndd, const Scalar& theta_d, const Scalar& gamma_d,
                             Scalar& theta_dd, Scalar& gamma_dd) {
  const Vec3<Scalar> rest = inv_l * ndd - (theta_d * theta_d) * d.e_theta_theta -
                            (Scalar(2) * theta_d * gamma_d) * d.e_theta_gamma -
                            (gamma_d * gamma_d) * d.e_gamma_gamma;
  theta_dd = d.e_theta.dot(rest) / (cos_gamma * cos_gamma);
  gamma_dd = d.e_gamma.dot(rest);
}
}  // namespace detail

/// Fills `rates` for the platform velocity ṗ at the configuration whose
/// Jacobians are `vel` (compute_velocity_kinematics returned kOk). For a
/// joint-space input ḣ pass ṗ = vel.J_p_h ḣ.
template <class Scalar>
void compute_motion_rates(const Model<Scalar>& model, const Configuration<Scalar>& config,
                          const VelocityKinematics<Scalar>& vel, const Vec3<Scalar>& pd,
                          MotionRates<Scalar>& rates) {
  using std::cos;
  const Scalar l = model.parameters().rod_length_m;
  const Scalar inv_l = Scalar(1) / l;
  const Scalar inv_l2 = inv_l * inv_l;
  const Vec3<Scalar> e_z(Scalar(0), Scalar(0), Scalar(1));
  rates.pd = pd;
  rates.hd = vel.J_h_p * pd;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& n = config.n_BD_W[i];
    rates.nd[i] = pd - rates.hd[i] * e_z;
    rates.w_leg[i] = inv_l2 * n.cross(rates.nd[i]);
    rates.v_leg[i] = vel.J_vleg_p[i] * pd;
    rates.theta_d[i] = vel.J_theta_p.row(i).dot(pd);
    rates.gamma_d[i] = vel.J_gamma_p.row(i).dot(pd);
    rates.w_cardan[i] = vel.J_wcardan_p[i] * pd;
    // nᵢ·n̈ᵢ + |ṅᵢ|² = 0 with n̈ᵢ = p̈ − ḧᵢ e_z  ⇒  ḧᵢ = (nᵢ·p̈ + |ṅᵢ|²) / n_iz.
    rates.hdd_bias[i] = rates.nd[i].squaredNorm() / n[2];
  }
  rates.pdd_bias = -(vel.J_p_h * rates.hdd_bias);
  rates.sdd_bias.template head<3>().setZero();
  rates.sdd_bias.template tail<3>() = rates.pdd_bias;
  rates.s12dd_bias.setZero();
  rates.s12dd_bias.template tail<3>() = rates.pdd_bias;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& n = config.n_BD_W[i];
    const LegDirection<Scalar>& d = vel.leg_direction[i];
    const Scalar cg = cos(config.gamma_rad[i]);
    // p̈ = 0: n̈ = −ḧ_bias e_z.
    const Vec3<Scalar> ndd_task = -rates.hdd_bias[i] * e_z;
    detail::leg_angle_accelerations(d, inv_l, cg, ndd_task, rates.theta_d[i], rates.gamma_d[i],
                                    rates.theta_dd_bias_p[i], rates.gamma_dd_bias_p[i]);
    // ω̇ = (n × n̈ + ṅ × ṅ) / l² = n × n̈ / l²;  v̇ = ½(p̈ + ḧ e_z).
    rates.wd_leg_bias[i] = inv_l2 * n.cross(ndd_task);
    rates.vd_leg_bias[i] = Scalar(0.5) * rates.hdd_bias[i] * e_z;
    // ḧ = 0: n̈ = p̈_bias.
    detail::leg_angle_accelerations(d, inv_l, cg, rates.pdd_bias, rates.theta_d[i], rates.gamma_d[i],
                                    rates.s12dd_bias[3 * i + 1], rates.s12dd_bias[3 * i + 2]);
  }
}

}  // namespace pkm::delta
