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

#include <algorithm>
#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm::control {

struct SlidingModeGains {
  Vec3<double> c{Vec3<double>::Constant(10)};     ///< surface slope, 1/s (paper: 10)
  Vec3<double> epsilon{Vec3<double>::Constant(1)};  ///< switching gain (paper: 1)
  Vec3<double> kappa{Vec3<double>::Constant(1)};    ///< exponential reaching gain, 1/s (paper: 1)
  Vec3<double> c_integral{Vec3<double>::Zero()};  ///< integral term of the surface, 1/s² (0: paper)
  Vec3<double> boundary_layer{Vec3<double>::Zero()};  ///< φ; 0 = sign function (paper)
};

class SlidingModeOuterLoop {
 public:
  SlidingModeOuterLoop() = default;
  explicit SlidingModeOuterLoop(const SlidingModeGains& gains) : gains_(gains) {}
  void reset() {
    integral_.setZero();
    surface_.setZero();
  }

  /// v for q̈ = v, given the state (q, q̇) and the reference (q_d, q̇_d, q̈_d).
  Vec3<double> update(const Vec3<double>& q, const Vec3<double>& qd, const Vec3<double>& q_ref,
                      const Vec3<double>& qd_ref, const Vec3<double>& qdd_ref, double dt) {
    const Vec3<double> e = q - q_ref;
    const Vec3<double> ed = qd - qd_ref;
    integral_ += e * dt;
    Vec3<double> v;
    for (int i = 0; i < 3; ++i) {
      const double s = ed[i] + gains_.c[i] * e[i] + gains_.c_integral[i] * integral_[i];
      surface_[i] = s;
      const double phi = gains_.boundary_layer[i];
      const double sigma = phi > 0 ? std::clamp(s / phi, -1.0, 1.0) : (s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0));
      v[i] = qdd_ref[i] - gains_.c[i] * ed[i] - gains_.c_integral[i] * e[i] - gains_.epsilon[i] * sigma -
             gains_.kappa[i] * s;
    }
    return v;
  }

  /// The sliding variable s of the last update.
  const Vec3<double>& surface() const { return surface_; }

 private:
  SlidingModeGains gains_{};
  Vec3<double> integral_{Vec3<double>::Zero()};
  Vec3<double> surface_{Vec3<double>::Zero()};
};

}  // namespace pkm::control
