#pragma once
/// \file sliding_mode.hpp
/// The sliding-mode outer law of Huang 2025 §4.1 (eq. (46)–(51)) for the
/// feedback-linearised 3-PRS (q̈ = v):
///
///   e = q − q_d (46),   s = ė + c e + c_I ∫e (47; c_I = 0 is the paper),
///   ṡ = −ε sgn(s) − κ s (49)  ⇒  v = q̈_d − c ė − c_I e − ε σ(s) − κ s (50)–(51),
///
/// σ = sgn (paper; chatters) or sat(s/φ) with a boundary layer φ > 0 (option).
/// Huang prints (48) and (51) with "c e" / "−ė" where the derivative of
/// s = ė + c e needs c ė; we implement the derivation (docs/control.md).
/// Scalar-templated; `SlidingModeOuterLoop` is the double instantiation.

#include <algorithm>
#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm::control {

template <class Scalar>
struct SlidingModeGainsTpl {
  Vec3<Scalar> c{Vec3<Scalar>::Constant(Scalar(10))};       ///< surface slope, 1/s (paper: 10)
  Vec3<Scalar> epsilon{Vec3<Scalar>::Constant(Scalar(1))};  ///< switching gain (paper: 1)
  Vec3<Scalar> kappa{Vec3<Scalar>::Constant(Scalar(1))};    ///< exponential reaching gain, 1/s (paper: 1)
  Vec3<Scalar> c_integral{Vec3<Scalar>::Zero()};      ///< integral term of the surface, 1/s² (0: paper)
  Vec3<Scalar> boundary_layer{Vec3<Scalar>::Zero()};  ///< φ; 0 = sign function (paper)

  template <class NewScalar>
  SlidingModeGainsTpl<NewScalar> cast() const {
    return {c.template cast<NewScalar>(), epsilon.template cast<NewScalar>(), kappa.template cast<NewScalar>(),
            c_integral.template cast<NewScalar>(), boundary_layer.template cast<NewScalar>()};
  }
};
using SlidingModeGains = SlidingModeGainsTpl<double>;

template <class Scalar>
class SlidingModeOuterLoopTpl {
 public:
  SlidingModeOuterLoopTpl() = default;
  explicit SlidingModeOuterLoopTpl(const SlidingModeGainsTpl<Scalar>& gains) : gains_(gains) {}
  void reset() {
    integral_.setZero();
    surface_.setZero();
  }

  /// v for q̈ = v, given the state (q, q̇) and the reference (q_d, q̇_d, q̈_d).
  Vec3<Scalar> update(const Vec3<Scalar>& q, const Vec3<Scalar>& qd, const Vec3<Scalar>& q_ref,
                      const Vec3<Scalar>& qd_ref, const Vec3<Scalar>& qdd_ref, Scalar dt) {
    const Vec3<Scalar> e = q - q_ref;
    const Vec3<Scalar> ed = qd - qd_ref;
    integral_ += e * dt;
    Vec3<Scalar> v;
    for (int i = 0; i < 3; ++i) {
      const Scalar s = ed[i] + gains_.c[i] * e[i] + gains_.c_integral[i] * integral_[i];
      surface_[i] = s;
      const Scalar phi = gains_.boundary_layer[i];
      const Scalar one(1), zero(0);
      const Scalar sigma = phi > zero ? std::clamp(s / phi, -one, one) : (s > zero ? one : (s < zero ? -one : zero));
      v[i] = qdd_ref[i] - gains_.c[i] * ed[i] - gains_.c_integral[i] * e[i] - gains_.epsilon[i] * sigma -
             gains_.kappa[i] * s;
    }
    return v;
  }

  /// The sliding variable s of the last update.
  const Vec3<Scalar>& surface() const { return surface_; }

 private:
  SlidingModeGainsTpl<Scalar> gains_{};
  Vec3<Scalar> integral_{Vec3<Scalar>::Zero()};
  Vec3<Scalar> surface_{Vec3<Scalar>::Zero()};
};
using SlidingModeOuterLoop = SlidingModeOuterLoopTpl<double>;

}  // namespace pkm::control
