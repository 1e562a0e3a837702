#pragma once
/// \file friction_model.hpp
/// Drive forces with load-dependent joint friction from a SampleRegressor:
/// the same fixed point as pkm::prs3::compute_joint_reactions (Chen 2021
/// eq. (51)–(52): friction from the reactions, reactions from the friction),
/// but on the precomputed affine reaction maps, so Ceres can differentiate it
/// cheaply w.r.t. π and the friction coefficients. Scalar-templated.

#include <cmath>

#include "pkm/core/friction.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/joint_reactions.hpp"

namespace pkm::ident {

/// Friction fixed-point iterations; the contraction factor is ~ μ r / l
/// (≈ 10⁻³), so 4 reach round-off.
inline constexpr int kFrictionIterations = 4;

template <class Scalar>
using RegressorRows = Eigen::Matrix<Scalar, kRegressorRows, 1>;
template <class Scalar>
using CoupleChange = Eigen::Matrix<Scalar, 9, 1>;  ///< change of f_S (and f_R) per leg, 3 each

/// y = [F; f_P; f_R; f_S] = rows · [π; 1], the frictionless forces and
/// reactions (regressor.hpp).
template <class Scalar>
RegressorRows<Scalar> compute_frictionless_rows(const SampleRegressor& s, const Scalar* pi) {
  RegressorRows<Scalar> y;
  for (int r = 0; r < kRegressorRows; ++r) {
    Scalar acc(s.rows(r, kStandardCount));
    for (int k = 0; k < kStandardCount; ++k) {
      if (s.rows(r, k) != 0.0) acc += s.rows(r, k) * pi[k];
    }
    y[r] = acc;
  }
  return y;
}

/// σ(v) of the friction law at a velocity known from the data: tanh(v/v_ε)
/// for a smooth law, sign v for the exact one (core/friction.hpp).
template <class Scalar>
Scalar friction_sign_at_velocity(const JointFriction<Scalar>& f, double v) {
  using std::tanh;
  return f.smooth ? Scalar(tanh(v / f.smoothing_velocity_m_s)) : Scalar(v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
}

/// friction_force_at_velocity with its σ(v) = friction_sign_at_velocity(f, v)
/// given (core's friction_force_with_sign with v from the data): a joint whose
/// σ does not change over a computation — the R and S joints, whose rates are
/// data and whose v_ε is not identified — computes it once instead of in
/// every fixed-point iteration (tanh was ≈ 10 % of an identification).
template <class Scalar>
Scalar friction_force_at_velocity_with_sign(const JointFriction<Scalar>& f, double v, const Scalar& f_n,
                                            const Scalar& sigma) {
  if (f.law == FrictionLaw::kNone) return Scalar(0);
  const Scalar f_c = f.coulomb_N + f.mu * f_n;
  Scalar level = f_c;
  if (f.law == FrictionLaw::kCoulombViscousStatic) {
    const Scalar f_s = f.coulomb_N + f.mu_static * f_n;
    const double x = v / value_of(f.stribeck_velocity_m_s);
    level = f_c + (f_s - f_c) * std::exp(-(x * x));
  }
  Scalar out = level * sigma;
  if (f.law == FrictionLaw::kCoulombViscous || f.law == FrictionLaw::kCoulombViscousStatic) {
    out += f.viscous_Ns_per_m * v;
  }
  return out;
}

/// friction_force(f, v, f_n) (core/friction.hpp) at a velocity known from the
/// data: v is a double, the Stribeck factor is evaluated in double (the
/// Stribeck velocity is a chosen constant, docs/identification.md §3); the
/// coefficients, f_n and the smoothing velocity v_ε of σ(v) = tanh(v/v_ε)
/// (identified for the slider) stay Scalar. Same value as friction_force.
template <class Scalar>
Scalar friction_force_at_velocity(const JointFriction<Scalar>& f, double v, const Scalar& f_n) {
  if (f.law == FrictionLaw::kNone) return Scalar(0);
  return friction_force_at_velocity_with_sign(f, v, f_n, friction_sign_at_velocity(f, v));
}

/// True when the R or S joint has friction (the fixed point is needed).
template <class Scalar>
bool has_passive_friction(const prs3::FrictionParameters<Scalar>& friction) {
  return friction.revolute.law != FrictionLaw::kNone || friction.spherical.law != FrictionLaw::kNone;
}

/// σ of each leg's R and S friction at one sample's joint rates (the R joint
/// at r ω_t, the S joint at r |ω_rel|): data, fixed over the fixed point.
template <class Scalar>
struct PassiveFrictionSigns {
  Vec3<Scalar> revolute;
  Vec3<Scalar> spherical;
};

template <class Scalar>
PassiveFrictionSigns<Scalar> compute_passive_friction_signs(const SampleRegressor& s,
                                                            const prs3::FrictionParameters<Scalar>& friction) {
  const JointFriction<Scalar>& fr = friction.revolute;
  const JointFriction<Scalar>& fs = friction.spherical;
  PassiveFrictionSigns<Scalar> out{Vec3<Scalar>::Zero(), Vec3<Scalar>::Zero()};
  for (int i = 0; i < 3; ++i) {
    if (fr.law != FrictionLaw::kNone) {
      out.revolute[i] = friction_sign_at_velocity(fr, value_of(fr.radius_m) * s.hinge_rate[i]);
    }
    if (fs.law != FrictionLaw::kNone) {
      out.spherical[i] = friction_sign_at_velocity(fs, value_of(fs.radius_m) * prs3::detail::safe_norm(s.w_rel_W[i]));
    }
  }
  return out;
}

/// One step df ← A⁻¹ couples(y + df) of the fixed point: the R and S friction
/// couples from the current reactions (Chen 2021 eq. (51)–(52)), and the change
/// of f_S they cause through the reaction system (couple_response). `signs`:
/// compute_passive_friction_signs(s, friction).
template <class Scalar>
CoupleChange<Scalar> compute_friction_couple_step(const SampleRegressor& s, const RegressorRows<Scalar>& y,
                                                  const CoupleChange<Scalar>& df,
                                                  const prs3::FrictionParameters<Scalar>& friction,
                                                  const PassiveFrictionSigns<Scalar>& signs) {
  const JointFriction<Scalar>& fr = friction.revolute;
  const JointFriction<Scalar>& fs = friction.spherical;
  Eigen::Matrix<Scalar, 6, 1> couples = Eigen::Matrix<Scalar, 6, 1>::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3<Scalar> f_S = y.template segment<3>(kRowS + 3 * i) + df.template segment<3>(3 * i);
    const Vec3<Scalar> f_R = y.template segment<3>(kRowR + 3 * i) + df.template segment<3>(3 * i);
    // R joint (Chen 2021 eq. (52)): τ_R = −r f(r ω_t, |f_R|) about tᵢ. The
    // rates and the radii (chosen, not identified) are double.
    Scalar tau_R(0);
    if (fr.law != FrictionLaw::kNone) {
      const double r_R = value_of(fr.radius_m);
      tau_R = -r_R * friction_force_at_velocity_with_sign(fr, r_R * s.hinge_rate[i], prs3::detail::safe_norm(f_R),
                                                     signs.revolute[i]);
    }
    // S joint (eq. (51)): couple −r f(r|ω_rel|, |f_S|) ω_rel/|ω_rel| on the platform.
    Vec3<Scalar> m_S = Vec3<Scalar>::Zero();
    if (fs.law != FrictionLaw::kNone) {
      const Vec3<double>& w_rel = s.w_rel_W[i];
      const double w_norm = prs3::detail::safe_norm(w_rel);
      const double r_S = value_of(fs.radius_m);
      const Scalar torque = r_S * friction_force_at_velocity_with_sign(fs, r_S * w_norm, prs3::detail::safe_norm(f_S),
                                                                   signs.spherical[i]);
      const Scalar scale = -torque / w_norm;
      for (int k = 0; k < 3; ++k) m_S[k] = scale * w_rel[k];
    }
    // Right-hand side of the reaction system (joint_reactions.hpp): the
    // platform moment row gets −m_S, the hinge row tᵢ·m_S − τ_R.
    couples.template head<3>() -= m_S;
    couples[3 + i] = s.hinge_axis_W[i].template cast<Scalar>().dot(m_S) - tau_R;
  }
  return s.couple_response.template cast<Scalar>() * couples;
}

/// The converged couple change df of the fixed point (kFrictionIterations
/// steps from df = 0); `signs`: compute_passive_friction_signs(s, friction).
template <class Scalar>
CoupleChange<Scalar> compute_friction_fixed_point(const SampleRegressor& s, const RegressorRows<Scalar>& y,
                                                  const prs3::FrictionParameters<Scalar>& friction,
                                                  const PassiveFrictionSigns<Scalar>& signs) {
  CoupleChange<Scalar> df = CoupleChange<Scalar>::Zero();
  for (int iteration = 0; iteration < kFrictionIterations; ++iteration) {
    df = compute_friction_couple_step(s, y, df, friction, signs);
  }
  return df;
}

/// F from the frictionless rows y and the converged couple change df: the
/// rod's f_R,z plus the guide friction of the slider.
template <class Scalar>
Vec3<Scalar> compute_forces_from_reactions(const SampleRegressor& s, const RegressorRows<Scalar>& y,
                                           const CoupleChange<Scalar>& df,
                                           const prs3::FrictionParameters<Scalar>& friction) {
  Vec3<Scalar> F = y.template segment<3>(kRowF);
  for (int i = 0; i < 3; ++i) F[i] += df[3 * i + 2];  // F = … + f_R,z, f_R = rod force + f_S
  const JointFriction<Scalar>& fp = friction.prismatic;
  if (fp.law != FrictionLaw::kNone) {
    for (int i = 0; i < 3; ++i) {
      const Vec3<Scalar> f_P(y[kRowP + 2 * i] + df[3 * i], y[kRowP + 2 * i + 1] + df[3 * i + 1], Scalar(0));
      // Chen 2021 eq. (40): the drive also overcomes the guide friction.
      F[i] += friction_force_at_velocity(fp, s.hd[i], prs3::detail::safe_norm(f_P));
    }
  }
  return F;
}

/// F (N) for inertial parameters `pi` (kStandardCount) and `friction`.
template <class Scalar>
Vec3<Scalar> compute_model_forces(const SampleRegressor& s, const Scalar* pi,
                                  const prs3::FrictionParameters<Scalar>& friction) {
  const RegressorRows<Scalar> y = compute_frictionless_rows(s, pi);
  if (!friction.any()) return y.template segment<3>(kRowF);
  const CoupleChange<Scalar> df =
      has_passive_friction(friction)
          ? compute_friction_fixed_point(s, y, friction, compute_passive_friction_signs(s, friction))
          : CoupleChange<Scalar>::Zero();
  return compute_forces_from_reactions(s, y, df, friction);
}

}  // namespace pkm::ident
