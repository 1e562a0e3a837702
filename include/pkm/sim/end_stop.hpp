#pragma once
/// \file end_stop.hpp
/// The slider end stops of the simulated machines: a compliant contact at
/// limits.slider_min and limits.slider_max, so a simulated slider driven past
/// its stroke is stopped as a real one is by its bumper, instead of running
/// on for metres (issue #18, defect 16: `pkm sim` reached z = 4230 m).
///
/// Contact model (Hunt & Crossley 1975, linear spring, n = 1): with the
/// penetration δ > 0 past the stop and its rate δ̇,
///
///     f = k δ (1 + (3/2) α δ̇),  clipped at 0 (a stop pushes, never pulls),
///
/// along +Z at the lower stop and −Z at the upper one. The force is
/// continuous at contact (it starts from 0 at δ = 0), the damping is
/// proportional to δ, and the coefficient of restitution is about
/// e ≈ 1 − α v for an impact at speed v (Hunt & Crossley 1975; Gilardi &
/// Sharf 2002 §3). The defaults are a stiff bumper: k = 2·10⁵ N/m (5 mm at
/// 1 kN) and α = 0.5 s/m (e ≈ 0.75 at 0.5 m/s); the stiffness keeps the RK4
/// plant's contact mode (√(k/m) ≈ 450 rad/s for a 1 kg slider) well inside
/// RK4's stability limit at 1 ms. docs/robustness.md, "End stops".
/// Real-time: header-only, no allocation; templated for the DAE's Jets.

#include <cmath>

namespace pkm::sim {

struct EndStopParameters {
  bool enabled{true};
  double stiffness_N_per_m{2e5};  ///< k
  double damping_s_per_m{0.5};    ///< Hunt–Crossley α
};

/// The end-stop force on a slider along +Z, N: zero inside [h_min, h_max];
/// `h` and `hd` may be ceres::Jet (the IDA Jacobian differentiates it).
template <class Scalar>
Scalar end_stop_force(const Scalar& h, const Scalar& hd, double h_min_m, double h_max_m,
                      const EndStopParameters& stop) {
  using std::isfinite;
  if (!stop.enabled) return Scalar(0);
  const double k = stop.stiffness_N_per_m;
  const double lambda = 1.5 * stop.damping_s_per_m;
  if (isfinite(h_max_m) && h > Scalar(h_max_m)) {
    const Scalar delta = h - Scalar(h_max_m);  // δ̇ = ḣ
    const Scalar f = k * delta * (Scalar(1) + lambda * hd);
    return f > Scalar(0) ? Scalar(-f) : Scalar(0);
  }
  if (isfinite(h_min_m) && h < Scalar(h_min_m)) {
    const Scalar delta = Scalar(h_min_m) - h;  // δ̇ = −ḣ
    const Scalar f = k * delta * (Scalar(1) - lambda * hd);
    return f > Scalar(0) ? f : Scalar(0);
  }
  return Scalar(0);
}

}  // namespace pkm::sim
