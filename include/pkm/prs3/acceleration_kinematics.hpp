#pragma once
/// \file acceleration_kinematics.hpp
/// Rates and the velocity-product ("bias", J̇q̇) accelerations of the 3-PRS:
/// every acceleration is  a = J q̈ + a_bias(q, q̇).  Derivation:
/// docs/kinematics.md §5 (Wang 2016 eq. (13)–(15), Chen 2021 eq. (21)–(29)).

#include <array>

#include "pkm/core/rotation.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"

namespace pkm::prs3 {

template <class Scalar>
struct MotionRates {
  Vec3<Scalar> qd{Vec3<Scalar>::Zero()};     ///< (ż, α̇, β̇)
  Vec6<Scalar> xi_d{Vec6<Scalar>::Zero()};   ///< (ẋ, ẏ, ż, α̇, β̇, γ̇)
  Vec6<Scalar> V{Vec6<Scalar>::Zero()};      ///< platform twist [v_P; ω]_W
  Vec3<Scalar> hd{Vec3<Scalar>::Zero()};     ///< slider rates
  std::array<Vec3<Scalar>, 3> w_rod{};       ///< rod angular velocities
  std::array<Vec3<Scalar>, 3> v_rod{};       ///< rod COM velocities

  // Velocity-product terms (the accelerations when q̈ = 0):
  Vec6<Scalar> xi_dd_bias{Vec6<Scalar>::Zero()};  ///< ξ̈ − J_xi_q q̈
  Vec6<Scalar> Vd_bias{Vec6<Scalar>::Zero()};     ///< V̇ − J_V_q q̈
  Vec3<Scalar> hdd_bias{Vec3<Scalar>::Zero()};    ///< ḧ − J_h_q q̈   ("J̇ q̇")
  std::array<Vec3<Scalar>, 3> Bdd_bias{};         ///< B̈_i − J_B_q q̈
  std::array<Vec3<Scalar>, 3> wd_rod_bias{};      ///< ω̇_Li − J_wrod_q q̈
  std::array<Vec3<Scalar>, 3> vd_rod_bias{};      ///< v̇_Li − J_vrod_q q̈
  Vec3<Scalar> theta_dd_bias{Vec3<Scalar>::Zero()};  ///< θ̈ − J_theta_q q̈
};

/// Fills `rates` for q̇ at the configuration whose Jacobians are `vel`.
template <class Scalar>
void compute_motion_rates(const Model<Scalar>& model, const Configuration<Scalar>& config,
                          const VelocityKinematics<Scalar>& vel, const Vec3<Scalar>& qd,
                          MotionRates<Scalar>& rates) {
  const Parameters<Scalar>& p = model.parameters();
  const Scalar l = p.rod_length_m;
  rates.qd = qd;
  rates.xi_d = vel.J_xi_q * qd;
  rates.V = vel.J_V_q * qd;
  rates.hd = vel.J_h_q * qd;
  const Vec3<Scalar> w = rates.V.template tail<3>();
  const Vec3<Scalar> euler_d = rates.xi_d.template tail<3>();
  // Ė from the configuration's sines and cosines (no trigonometry again).
  const Mat3<Scalar> E_dot =
      angular_velocity_map_derivative_from_trig(p.rotation_chart, config.trig, euler_d[0], euler_d[1], euler_d[2]);
  const Vec3<Scalar> E_dot_euler_d = E_dot * euler_d;

  // Plane constraints differentiated twice (tᵢ constant):
  //   tᵢ·(a_P + ω̇ × rᵢ) + tᵢ·(ω × (ω × rᵢ)) = 0,  ω̇ = E Θ̈ + Ė Θ̇.
  // Dependent accelerations with q̈ = 0: ξ̈_dep = −K_dep⁻¹ cᵢ.
  Vec3<Scalar> c;
  std::array<Vec3<Scalar>, 3> w_x_w_x_r;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& t = model.hinge_axis(i);
    const Vec3<Scalar>& r = config.r_PB_W[i];
    w_x_w_x_r[i] = w.cross(w.cross(r));
    c[i] = t.dot(w_x_w_x_r[i]) + r.cross(t).dot(E_dot_euler_d);
  }
  const Vec3<Scalar> dependent = -(vel.plane_dependent_inverse * c);
  rates.xi_dd_bias.setZero();
  rates.xi_dd_bias[0] = dependent[0];
  rates.xi_dd_bias[1] = dependent[1];
  rates.xi_dd_bias[5] = dependent[2];
  rates.Vd_bias.template head<3>() = rates.xi_dd_bias.template head<3>();
  rates.Vd_bias.template tail<3>() =
      vel.E * rates.xi_dd_bias.template tail<3>() + E_dot_euler_d;

  const Scalar inv_l2 = Scalar(1) / (l * l);
  const Scalar k_com = p.rod.com_from_slider_m / l;
  const Scalar s = model.branch_sign();
  const Vec3<Scalar> a_P_bias = rates.Vd_bias.template head<3>();
  const Vec3<Scalar> wd_bias = rates.Vd_bias.template tail<3>();
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& r = config.r_PB_W[i];
    const Vec3<Scalar>& d = config.d_AB_W[i];
    const Vec3<Scalar>& t = model.hinge_axis(i);
    const Vec3<Scalar> B_d = vel.J_B_q[i] * qd;
    Vec3<Scalar> d_d = B_d;
    d_d[2] -= rates.hd[i];
    const Scalar theta_d = vel.J_theta_q.row(i).dot(qd);
    rates.w_rod[i] = (s * theta_d) * t;  // ω_L ∥ t (velocity_kinematics.hpp)
    rates.v_rod[i] = vel.J_vrod_q[i] * qd;
    // B̈ = a_P + ω̇ × r + ω × (ω × r)
    rates.Bdd_bias[i] = a_P_bias + wd_bias.cross(r) + w_x_w_x_r[i];
    // |d|² = l²  ⇒  d·d̈ + |ḋ|² = 0  ⇒  ḧ = (d·B̈ + |ḋ|²) / d_z  (Wang 2016 eq. (13))
    rates.hdd_bias[i] = (d.dot(rates.Bdd_bias[i]) + d_d.squaredNorm()) / d[2];
    Vec3<Scalar> d_dd_bias = rates.Bdd_bias[i];
    d_dd_bias[2] -= rates.hdd_bias[i];
    // ω̇_L = d × d̈ / l²  (ω_L keeps the fixed direction tᵢ; Wang 2016 eq. (14)):
    // θ̈ = s t·(d × d̈)/l² = s (t × d)·d̈ / l², ω̇_L = s θ̈ t.
    rates.theta_dd_bias[i] = (s * inv_l2) * t.cross(d).dot(d_dd_bias);
    rates.wd_rod_bias[i] = (s * rates.theta_dd_bias[i]) * t;
    rates.vd_rod_bias[i] = k_com * rates.Bdd_bias[i];
    rates.vd_rod_bias[i][2] += (Scalar(1) - k_com) * rates.hdd_bias[i];
  }
}

}  // namespace pkm::prs3
