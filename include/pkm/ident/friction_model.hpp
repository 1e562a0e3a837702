#pragma once
/// \file friction_model.hpp
/// Drive forces with load-dependent joint friction from a SampleRegressor:
/// the same fixed point as pkm::prs3::compute_joint_reactions (Chen 2021
/// eq. (51)–(52): friction from the reactions, reactions from the friction),
/// but on the precomputed affine reaction maps, so Ceres can differentiate it
/// cheaply w.r.t. π and the friction coefficients. Scalar-templated.

#include <cmath>

#include "pkm/core/friction.hpp"
#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/joint_reactions.hpp"

namespace pkm::ident {

/// Friction fixed-point iterations; the contraction factor is ~ μ r / l
/// (≈ 10⁻³), so 4 reach round-off.
inline constexpr int kFrictionIterations = 4;

/// F (N) for inertial parameters `pi` (kStandardCount) and `friction`.
template <class Scalar>
Vec3<Scalar> compute_model_forces(const SampleRegressor& s, const Scalar* pi,
                                  const prs3::FrictionParameters<Scalar>& friction) {
  using Row = Eigen::Matrix<Scalar, kRegressorRows, 1>;
  Row y;
  for (int r = 0; r < kRegressorRows; ++r) {
    Scalar acc(s.rows(r, kStandardCount));
    for (int k = 0; k < kStandardCount; ++k) {
      if (s.rows(r, k) != 0.0) acc += s.rows(r, k) * pi[k];
    }
    y[r] = acc;
  }
  Vec3<Scalar> F = y.template segment<3>(kRowF);
  if (!friction.any()) return F;
  const JointFriction<Scalar>& fr = friction.revolute;
  const JointFriction<Scalar>& fs = friction.spherical;
  const bool passive = fr.law != FrictionLaw::kNone || fs.law != FrictionLaw::kNone;
  Eigen::Matrix<Scalar, 9, 1> df = Eigen::Matrix<Scalar, 9, 1>::Zero();  // change of f_S
  if (passive) {
    for (int iteration = 0; iteration < kFrictionIterations; ++iteration) {
      Eigen::Matrix<Scalar, 6, 1> couples = Eigen::Matrix<Scalar, 6, 1>::Zero();
      for (int i = 0; i < 3; ++i) {
        const Vec3<Scalar> f_S = y.template segment<3>(kRowS + 3 * i) + df.template segment<3>(3 * i);
        const Vec3<Scalar> f_R = y.template segment<3>(kRowR + 3 * i) + df.template segment<3>(3 * i);
        // R joint (Chen 2021 eq. (52)): τ_R = −r f(r ω_t, |f_R|) about tᵢ.
        Scalar tau_R(0);
        if (fr.law != FrictionLaw::kNone) {
          tau_R = -fr.radius_m * friction_force(fr, fr.radius_m * Scalar(s.hinge_rate[i]),
                                                prs3::detail::safe_norm(f_R));
        }
        // S joint (eq. (51)): couple −r f(r|ω_rel|, |f_S|) ω_rel/|ω_rel| on the platform.
        Vec3<Scalar> m_S = Vec3<Scalar>::Zero();
        if (fs.law != FrictionLaw::kNone) {
          const Vec3<Scalar> w_rel = s.w_rel_W[i].template cast<Scalar>();
          const Scalar w_norm = prs3::detail::safe_norm(w_rel);
          const Scalar torque =
              fs.radius_m * friction_force(fs, fs.radius_m * w_norm, prs3::detail::safe_norm(f_S));
          m_S = -(torque / w_norm) * w_rel;
        }
        // Right-hand side of the reaction system (joint_reactions.hpp): the
        // platform moment row gets −m_S, the hinge row tᵢ·m_S − τ_R.
        couples.template head<3>() -= m_S;
        couples[3 + i] = s.hinge_axis_W[i].template cast<Scalar>().dot(m_S) - tau_R;
      }
      df = s.couple_response.template cast<Scalar>() * couples;
    }
    for (int i = 0; i < 3; ++i) F[i] += df[3 * i + 2];  // F = … + f_R,z, f_R = rod force + f_S
  }
  const JointFriction<Scalar>& fp = friction.prismatic;
  if (fp.law != FrictionLaw::kNone) {
    for (int i = 0; i < 3; ++i) {
      const Vec3<Scalar> f_P(y[kRowP + 2 * i] + df[3 * i], y[kRowP + 2 * i + 1] + df[3 * i + 1], Scalar(0));
      // Chen 2021 eq. (40): the drive also overcomes the guide friction.
      F[i] += friction_force(fp, Scalar(s.hd[i]), prs3::detail::safe_norm(f_P));
    }
  }
  return F;
}

}  // namespace pkm::ident
