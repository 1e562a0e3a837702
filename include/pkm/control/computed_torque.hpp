#pragma once
/// \file computed_torque.hpp
/// Computed-torque PD and PID in joint (slider) space on the projected model
/// (Minh 2020 eq. (20)–(37)):
///
///   F = M̄ v + C̄ ḣ + ḡ,   v = ḧ_d − K_D ė − K_P e − K_I ∫e,   e = h − h_d,
///
/// which leaves ë + K_D ė + K_P e + K_I ∫e = 0 per axis; the characteristic
/// polynomial λ³ + k_D λ² + k_P λ + k_I is Hurwitz iff k_D, k_P, k_I > 0 and
/// k_D k_P > k_I (eq. (37); with K_I = 0, k_D, k_P > 0). Note: Minh 2020 prints the
/// differentiated error equation (34)–(35) without the derivative orders; (36)
/// and (37) are right.
///
/// For the 3-PRS the projected model follows from the task-space terms:
/// ḧ = J q̈ + ḣ_bias, so F = J⁻ᵀ [M J⁻¹ (v − ḣ_bias) + C q̇ + G].
/// Scalar-templated; `ComputedTorqueGains`, `JointSpaceOuterLoop` are the double instantiations.

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "pkm/core/types.hpp"
#include "pkm/prs3/dynamics.hpp"

namespace pkm::control {

template <class Scalar>
struct ComputedTorqueGainsTpl {
  Vec3<Scalar> kp{Vec3<Scalar>::Constant(Scalar(2500))};  ///< 1/s²  (Minh 2020 §5: 2500)
  Vec3<Scalar> kd{Vec3<Scalar>::Constant(Scalar(150))};   ///< 1/s   (Minh 2020 §5: 150)
  Vec3<Scalar> ki{Vec3<Scalar>::Zero()};                  ///< 1/s³  (Minh 2020 §5 PID: 250)
  Scalar integral_limit_m_s{std::numeric_limits<Scalar>::infinity()};  ///< bound on |K_I ∫e|, m/s² units of v

  template <class NewScalar>
  ComputedTorqueGainsTpl<NewScalar> cast() const {
    return {kp.template cast<NewScalar>(), kd.template cast<NewScalar>(), ki.template cast<NewScalar>(),
            NewScalar(integral_limit_m_s)};
  }
};
using ComputedTorqueGains = ComputedTorqueGainsTpl<double>;

/// Minh 2020 eq. (37): the reason the gains are not Hurwitz, or nothing.
/// Setup code (allocates the message).
inline std::optional<std::string> check_hurwitz(const ComputedTorqueGains& g) {
  for (int i = 0; i < 3; ++i) {
    const std::string axis = "axis " + std::to_string(i + 1);
    if (!(g.kp[i] > 0)) return axis + ": kp must be > 0";
    if (!(g.kd[i] > 0)) return axis + ": kd must be > 0";
    if (g.ki[i] < 0) return axis + ": ki must be ≥ 0";
    if (g.ki[i] > 0 && !(g.kd[i] * g.kp[i] > g.ki[i])) {
      return axis + ": kd·kp = " + std::to_string(g.kd[i] * g.kp[i]) + " must exceed ki = " +
             std::to_string(g.ki[i]) + " (Minh 2020 eq. (37))";
    }
  }
  return std::nullopt;
}

/// The joint-space outer law v = ḧ_d − K_D ė − K_P e − K_I ∫e with a bounded integral.
template <class Scalar>
class JointSpaceOuterLoopTpl {
 public:
  JointSpaceOuterLoopTpl() = default;
  explicit JointSpaceOuterLoopTpl(const ComputedTorqueGainsTpl<Scalar>& gains) : gains_(gains) {}
  void reset() { integral_.setZero(); }
  Vec3<Scalar> update(const Vec3<Scalar>& h, const Vec3<Scalar>& hd, const Vec3<Scalar>& h_ref,
                      const Vec3<Scalar>& hd_ref, const Vec3<Scalar>& hdd_ref, Scalar dt) {
    using std::abs;
    using std::copysign;
    const Vec3<Scalar> e = h - h_ref;
    const Vec3<Scalar> ed = hd - hd_ref;
    integral_ += e * dt;
    Vec3<Scalar> ki_int = gains_.ki.cwiseProduct(integral_);
    for (int i = 0; i < 3; ++i) {
      if (abs(ki_int[i]) > gains_.integral_limit_m_s && gains_.ki[i] > Scalar(0)) {
        ki_int[i] = copysign(gains_.integral_limit_m_s, ki_int[i]);
        integral_[i] = ki_int[i] / gains_.ki[i];
      }
    }
    return hdd_ref - gains_.kd.cwiseProduct(ed) - gains_.kp.cwiseProduct(e) - ki_int;
  }

 private:
  ComputedTorqueGainsTpl<Scalar> gains_{};
  Vec3<Scalar> integral_{Vec3<Scalar>::Zero()};
};
using JointSpaceOuterLoop = JointSpaceOuterLoopTpl<double>;

/// Slider forces for the joint-space acceleration `v` on the 3-PRS model at
/// the state whose dynamics terms are in `data` (compute_dynamics_terms).
template <class Scalar>
Vec3<Scalar> prs3_joint_space_forces(const prs3::DynamicsData<Scalar>& data, const Vec3<Scalar>& v) {
  const Mat3<Scalar>& J = data.vel.J_h_q;
  const Vec3<Scalar> qdd = J.inverse() * (v - data.rates.hdd_bias);
  return J.transpose().inverse() * (data.M * qdd + data.C_qd + data.G);
}

}  // namespace pkm::control
