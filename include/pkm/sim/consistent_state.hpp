#pragma once
/// \file consistent_state.hpp
/// Consistent initial conditions of the GGL DAE (docs/forward-dynamics.md §4),
/// computed by the library rather than IDACalcIC (index-1 only, allocates):
///   s₀ = (q₀, h(q₀)) by inverse kinematics, v₀ = (q̇₀, J_h q̇₀), and
///   [M Φ_sᵀ; Φ_s 0] [v̇₀; λ₀] = [Q − c; −Φ̇_s v₀],  μ₀ = 0, ṡ₀ = v₀.
/// Allocation-free (fixed-size 9×9 LU).

#include <array>

#include <Eigen/LU>

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"
#include "pkm/sim/redundant_dynamics.hpp"

namespace pkm::sim {

/// Φ̇_s v = d/dt(Φ_s v) at v̇ = 0: (|ḋᵢ|² + dᵢ·B̈ᵢ,bias)/l, with
/// B̈ᵢ,bias = a_P,bias + ω̇_bias × rᵢ + ω × (ω × rᵢ). After compute_redundant_velocity.
template <class Scalar>
Vec3<Scalar> constraint_acceleration_bias(const prs3::Model<Scalar>& model, const RedundantData<Scalar>& data) {
  const Vec3<Scalar> a_P = data.Vd_bias.template head<3>();
  const Vec3<Scalar> w_d = data.Vd_bias.template tail<3>();
  const Vec3<Scalar> w = data.V.template tail<3>();
  const Scalar inv_l = Scalar(1) / model.parameters().rod_length_m;
  Vec3<Scalar> out;
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar>& r = data.config.r_PB_W[i];
    const Vec3<Scalar> B_dd = a_P + w_d.cross(r) + w.cross(w.cross(r));
    out[i] = (data.d_d[i].squaredNorm() + data.config.d_AB_W[i].dot(B_dd)) * inv_l;
  }
  return out;
}

/// The mass matrix M(s) of the redundant coordinates, column by column from
/// the force balance (linear in v̇): M eₖ = r(eₖ) − r(0). For checks and the KKT.
inline Mat6<double> redundant_mass_matrix(const prs3::Model<double>& model, const Vec6<double>& v,
                                          const AppliedLoads<double>& loads, FrictionSwitch friction,
                                          const RedundantData<double>& data, Vec6<double>& r0) {
  r0 = compute_force_balance(model, v, Vec6<double>::Zero().eval(), loads, friction, data);
  Mat6<double> M;
  for (int k = 0; k < 6; ++k) {
    const Vec6<double> e = Vec6<double>::Unit(k);
    M.col(k) = compute_force_balance(model, v, e, loads, friction, data) - r0;
  }
  return M;
}

struct ConsistentState {
  Vec6<double> s{Vec6<double>::Zero()};
  Vec6<double> v{Vec6<double>::Zero()};
  Vec6<double> vd{Vec6<double>::Zero()};
  Vec3<double> lambda{Vec3<double>::Zero()};
};

/// The redundant coordinates of the pose q with task rates q̇: s = (q, h(q)),
/// v = (q̇, J_h q̇), and `data` at (s, v). A slider marked in `at_rest` gets
/// ḣᵢ = 0 instead, q̇ re-solved from the slider rates (q̇ = J_h⁻¹ ḣ, the other
/// sliders' rates kept). Returns the IK / velocity-kinematics status on failure.
inline KinematicsStatus compute_redundant_start(const prs3::Model<double>& model, const Vec3<double>& q,
                                                const Vec3<double>& qd, const std::array<bool, 3>& at_rest,
                                                RedundantData<double>& data, ConsistentState& out) {
  prs3::Configuration<double> config;
  KinematicsStatus st = prs3::compute_inverse_kinematics(model, q, config);
  if (st != KinematicsStatus::kOk) return st;
  Mat3<double> J_h_q;
  st = prs3::compute_slider_jacobian(model, config, J_h_q);
  if (st != KinematicsStatus::kOk) return st;
  Vec3<double> hd = J_h_q * qd;
  Vec3<double> qd_out = qd;
  if (at_rest[0] || at_rest[1] || at_rest[2]) {
    for (int i = 0; i < 3; ++i) {
      if (at_rest[i]) hd[i] = 0.0;
    }
    qd_out = J_h_q.partialPivLu().solve(hd);
  }
  out.s << q, config.h_m;
  out.v << qd_out, hd;
  st = compute_redundant_configuration(model, out.s, data);
  if (st != KinematicsStatus::kOk) return st;
  return compute_redundant_velocity(model, out.v, data);
}

/// Consistent (s, v, v̇, λ) for the start pose q₀ and rates q̇₀ (any admissible
/// start). Returns the IK / velocity-kinematics status on failure, and
/// kConstraintSingular when the KKT matrix is singular.
inline KinematicsStatus compute_consistent_state(const prs3::Model<double>& model, const Vec3<double>& q0,
                                                 const Vec3<double>& qd0, const AppliedLoads<double>& loads,
                                                 FrictionSwitch friction, RedundantData<double>& data,
                                                 ConsistentState& out) {
  const KinematicsStatus st = compute_redundant_start(model, q0, qd0, {false, false, false}, data, out);
  if (st != KinematicsStatus::kOk) return st;
  Vec6<double> r0;
  const Mat6<double> M = redundant_mass_matrix(model, out.v, loads, friction, data, r0);
  Eigen::Matrix<double, 9, 9> kkt = Eigen::Matrix<double, 9, 9>::Zero();
  kkt.topLeftCorner<6, 6>() = M;
  kkt.topRightCorner<6, 3>() = data.Phi_s.transpose();
  kkt.bottomLeftCorner<3, 6>() = data.Phi_s;
  Eigen::Matrix<double, 9, 1> rhs;
  rhs << -r0, -constraint_acceleration_bias(model, data);
  const Eigen::PartialPivLU<Eigen::Matrix<double, 9, 9>> lu(kkt);
  if (!(std::abs(lu.determinant()) > 0.0) || !std::isfinite(lu.determinant())) {
    return KinematicsStatus::kConstraintSingular;
  }
  const Eigen::Matrix<double, 9, 1> x = lu.solve(rhs);
  out.vd = x.head<6>();
  out.lambda = x.tail<3>();
  return KinematicsStatus::kOk;
}

}  // namespace pkm::sim
