#pragma once
/// \file friction.hpp
/// Joint friction laws of Chen 2021 §2: Coulomb (30)–(31), Coulomb–viscous
/// (33), Coulomb–viscous–static (35), each with an exact (sign function) and
/// a smooth (tanh) form for integration and identification. Load-dependent:
/// the Coulomb and static levels are μ·|f_n| with f_n the joint reaction.
/// Scalar-templated (double, ceres::Jet).

#include <cmath>
#include <cstdint>

#include "pkm/core/scalar.hpp"

namespace pkm {

enum class FrictionLaw : std::uint8_t {
  kNone,
  kCoulomb,               ///< Chen 2021 eq. (30): f = f_c sgn(v), f_c = μ|f_n| (31)
  kCoulombViscous,        ///< eq. (33): f = f_c sgn(v) + f_v v
  kCoulombViscousStatic,  ///< eq. (35) with a Stribeck transition from f_s = μ_s|f_n| to f_c
};

template <class Scalar>
struct JointFriction {
  FrictionLaw law{FrictionLaw::kNone};
  Scalar mu{0};                 ///< Coulomb coefficient μ (load-dependent part)
  Scalar coulomb_N{0};          ///< load-independent Coulomb level (e.g. seals, preload), N
  Scalar viscous_Ns_per_m{0};   ///< f_v, on the sliding speed at the joint surface
  Scalar mu_static{0};          ///< μ_s, breakaway level μ_s|f_n| (kCoulombViscousStatic)
  Scalar stribeck_velocity_m_s{Scalar(0.01)};  ///< v_s of exp(−(v/v_s)²)
  Scalar radius_m{0};           ///< joint radius r (R and S joints, Chen 2021 eq. (51)–(52))
  bool smooth{true};            ///< sgn(v) → tanh(v / smoothing_velocity)
  Scalar smoothing_velocity_m_s{Scalar(1e-4)};

  template <class NewScalar>
  JointFriction<NewScalar> cast() const {
    JointFriction<NewScalar> f;
    f.law = law;
    f.mu = NewScalar(mu);
    f.coulomb_N = NewScalar(coulomb_N);
    f.viscous_Ns_per_m = NewScalar(viscous_Ns_per_m);
    f.mu_static = NewScalar(mu_static);
    f.stribeck_velocity_m_s = NewScalar(stribeck_velocity_m_s);
    f.radius_m = NewScalar(radius_m);
    f.smooth = smooth;
    f.smoothing_velocity_m_s = NewScalar(smoothing_velocity_m_s);
    return f;
  }
};

/// The resisting friction force for sliding speed v (signed; the force on the
/// moving body is −f) and normal force magnitude f_n ≥ 0.
///   f(v) = [f_c + (f_s − f_c) e^{−(v/v_s)²}] σ(v) + f_v v,
///   f_c = coulomb_N + μ f_n, f_s = coulomb_N + μ_s f_n,
/// σ = sgn (exact; σ(0) = 0) or tanh(v/v_ε) (smooth). The Stribeck term is
/// present only for kCoulombViscousStatic, f_v only for the viscous laws.
/// The same law with the sign σ ∈ {−1, 0, +1} given: a sliding phase of an
/// event-driven (stick–slip) integration keeps σ fixed from its start
/// (docs/forward-dynamics.md §6), so the law stays smooth inside the phase.
template <class Scalar>
Scalar friction_force_with_sign(const JointFriction<Scalar>& f, const Scalar& v, const Scalar& f_n,
                                const Scalar& sigma) {
  using std::exp;
  if (f.law == FrictionLaw::kNone) return Scalar(0);
  const Scalar f_c = f.coulomb_N + f.mu * f_n;
  Scalar level = f_c;
  if (f.law == FrictionLaw::kCoulombViscousStatic) {
    const Scalar f_s = f.coulomb_N + f.mu_static * f_n;
    const Scalar x = v / f.stribeck_velocity_m_s;
    level = f_c + (f_s - f_c) * exp(-(x * x));
  }
  Scalar out = level * sigma;
  if (f.law == FrictionLaw::kCoulombViscous || f.law == FrictionLaw::kCoulombViscousStatic) {
    out += f.viscous_Ns_per_m * v;
  }
  return out;
}

template <class Scalar>
Scalar friction_force(const JointFriction<Scalar>& f, const Scalar& v, const Scalar& f_n) {
  using std::tanh;
  if (f.law == FrictionLaw::kNone) return Scalar(0);
  Scalar sigma;
  if (f.smooth) {
    sigma = tanh(v / f.smoothing_velocity_m_s);
  } else {
    // sgn(v) on the value (a Jet compares its real part).
    sigma = v > Scalar(0) ? Scalar(1) : (v < Scalar(0) ? Scalar(-1) : Scalar(0));
  }
  return friction_force_with_sign(f, v, f_n, sigma);
}

/// The largest friction force a joint at rest can hold (breakaway): f_s of
/// eq. (35) for kCoulombViscousStatic, f_c otherwise.
template <class Scalar>
Scalar breakaway_force(const JointFriction<Scalar>& f, const Scalar& f_n) {
  if (f.law == FrictionLaw::kNone) return Scalar(0);
  if (f.law == FrictionLaw::kCoulombViscousStatic) return f.coulomb_N + f.mu_static * f_n;
  return f.coulomb_N + f.mu * f_n;
}

}  // namespace pkm
