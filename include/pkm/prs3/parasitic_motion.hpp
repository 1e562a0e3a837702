#pragma once
/// \file parasitic_motion.hpp
/// The parasitic coordinates (x, y, γ) of a 3-PRS platform as functions of
/// (α, β): the three plane constraints tᵢ·B_i = 0 (Huang 2025 eq. (6),
/// Wang 2016 eq. (3)). Closed form for columns 120° apart (any phase φ₀, either
/// chart), Newton on the plane equations otherwise. Derivation:
/// docs/kinematics.md §3. Neither depends on z.

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "pkm/core/rotation.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::prs3 {

template <class Scalar>
struct ParasiticMotion {
  Scalar x_m{0}, y_m{0}, gamma_rad{0};
  EulerTrig<Scalar> trig{};  ///< sin/cos of (α, β, γ), reused by the caller
};

namespace detail {
/// The closed form written straight into the caller's storage (inverse
/// kinematics fills its Configuration without copies): the sines and cosines
/// of (α, β, γ), R_WP, and x, y, γ. See compute_parasitic_motion_closed_form.
template <class Scalar>
void set_parasitic_motion_closed_form(const Model<Scalar>& model, const Scalar& alpha,
                                      const Scalar& beta, EulerTrig<Scalar>& t, Mat3<Scalar>& R,
                                      Scalar& x_m, Scalar& y_m, Scalar& gamma_rad) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Parameters<Scalar>& p = model.parameters();
  // Into locals first: the compiler pairs sin and cos of one angle into one
  // sincos call only when neither result goes to memory in between.
  const Scalar sa = sin(alpha), ca = cos(alpha);
  const Scalar sb = sin(beta), cb = cos(beta);
  const Scalar num = p.rotation_chart == RotationChart::kZyx ? sa * sb : -(sa * sb);
  const Scalar den = ca + cb;
  gamma_rad = atan2(num, den);
  // cos γ, sin γ without further transcendental calls (den > 0 for |α|, |β| < π/2).
  const Scalar norm = sqrt(num * num + den * den);
  Scalar cg, sg;
  if constexpr (std::is_same_v<Real<Scalar>, float>) {
    // One division: two, next to the stores above, are vectorised behind a
    // store-forwarding stall in float (81 → 109 ns per IK on x86-64).
    const Scalar inv_norm = Scalar(1) / norm;
    cg = den * inv_norm;
    sg = num * inv_norm;
  } else {
    // Two divisions: the double and Jet results stay bit-identical with the
    // earlier formulation (the IDA energy-balance test is that sensitive).
    cg = den / norm;
    sg = num / norm;
  }
  t.sa = sa;
  t.ca = ca;
  t.sb = sb;
  t.cb = cb;
  t.cg = cg;
  t.sg = sg;
  set_rotation_from_trig(p.rotation_chart, t, R);
  const Scalar r12 = R(0, 1);
  const Scalar delta = (R(1, 1) - R(0, 0)) / Scalar(2);
  const Scalar r = p.platform_radius_m;
  x_m = r * (r12 * model.sin_3phi0() - delta * model.cos_3phi0());
  y_m = -r * (r12 * model.cos_3phi0() + delta * model.sin_3phi0());
}
}  // namespace detail

/// Closed form, valid when model.equally_spaced(). docs/kinematics.md eq. (K7)–(K9).
/// Summing the three plane equations gives R₂₁ = R₁₂, hence γ:
///   zyx: tan γ = sin α sin β / (cos α + cos β)   (Huang 2025 eq. (8))
///   xyz: tan γ = −sin α sin β / (cos α + cos β)  (Wang 2016 eq. (4))
/// and the two remaining equations give, with δ = (R₂₂ − R₁₁)/2,
///   x = r (R₁₂ sin 3φ₀ − δ cos 3φ₀),  y = −r (R₁₂ cos 3φ₀ + δ sin 3φ₀).
template <class Scalar>
ParasiticMotion<Scalar> compute_parasitic_motion_closed_form(const Model<Scalar>& model,
                                                             const Scalar& alpha,
                                                             const Scalar& beta) {
  ParasiticMotion<Scalar> out;
  Mat3<Scalar> R;
  detail::set_parasitic_motion_closed_form(model, alpha, beta, out.trig, R, out.x_m, out.y_m,
                                           out.gamma_rad);
  return out;
}

/// Residual tolerance of the numerical plane solve: kParasiticToleranceUlps · ε · r
/// on max |tᵢ·B_i| (ε of the scalar's real part). The residual sums terms of
/// size r, each rounded to about an ulp, so Newton's iterates settle a few
/// ulps · r from zero; 16 leaves room above that floor (double: 5e-16 m for
/// r = 0.15 m, float: 3e-7 m).
inline constexpr int kParasiticToleranceUlps = 16;

/// Newton on the three plane equations tᵢ·(p + R(α,β,γ) bᵢ) = 0 in (x, y, γ), with
/// the analytic Jacobian ∂/∂γ (R b) = E_γ × (R b). Works for any column layout.
/// Returns kNotConverged if max |residual| > kParasiticToleranceUlps · ε · r after
/// `max_iterations`, kConstraintSingular if the Jacobian's determinant (of size r)
/// falls to ε · r.
template <class Scalar>
KinematicsStatus solve_parasitic_motion_numerically(const Model<Scalar>& model,
                                                    const Scalar& alpha, const Scalar& beta,
                                                    ParasiticMotion<Scalar>& out,
                                                    int max_iterations = 30) {
  using std::abs;
  using R_t = Real<Scalar>;
  const Parameters<Scalar>& p = model.parameters();
  Vec3<Scalar> unknown(Scalar(0), Scalar(0), Scalar(0));
  const R_t r = real_value(p.platform_radius_m);
  const R_t tolerance = R_t(kParasiticToleranceUlps) * epsilon_of<Scalar>() * r;
  const R_t singular_det = epsilon_of<Scalar>() * r;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Mat3<Scalar> R = rotation_from_angles(p.rotation_chart, alpha, beta, unknown[2]);
    const Vec3<Scalar> e_gamma =
        angular_velocity_map(p.rotation_chart, alpha, beta, unknown[2]).col(2);
    Vec3<Scalar> residual;
    Mat3<Scalar> jacobian;
    for (int i = 0; i < 3; ++i) {
      const Vec3<Scalar>& t = model.hinge_axis(i);
      const Vec3<Scalar> r_PB = R * model.platform_joint(i);
      residual[i] = t[0] * unknown[0] + t[1] * unknown[1] + t.dot(r_PB);
      jacobian(i, 0) = t[0];
      jacobian(i, 1) = t[1];
      jacobian(i, 2) = t.dot(e_gamma.cross(r_PB));
    }
    R_t max_residual(0);
    for (int i = 0; i < 3; ++i) max_residual = std::max(max_residual, abs(real_value(residual[i])));
    if (max_residual <= tolerance && iteration > 0) {
      out.x_m = unknown[0];
      out.y_m = unknown[1];
      out.gamma_rad = unknown[2];
      out.trig = euler_trig(alpha, beta, unknown[2]);
      return KinematicsStatus::kOk;
    }
    const Scalar det = jacobian.determinant();
    if (!(abs(real_value(det)) > singular_det)) return KinematicsStatus::kConstraintSingular;
    unknown -= jacobian.inverse() * residual;
  }
  out.x_m = unknown[0];
  out.y_m = unknown[1];
  out.gamma_rad = unknown[2];
  out.trig = euler_trig(alpha, beta, unknown[2]);
  return KinematicsStatus::kNotConverged;
}

/// The parasitic motion by whichever route the model's layout allows.
template <class Scalar>
KinematicsStatus compute_parasitic_motion(const Model<Scalar>& model, const Scalar& alpha,
                                          const Scalar& beta, ParasiticMotion<Scalar>& out) {
  if (model.equally_spaced()) {
    out = compute_parasitic_motion_closed_form(model, alpha, beta);
    return KinematicsStatus::kOk;
  }
  return solve_parasitic_motion_numerically(model, alpha, beta, out);
}

}  // namespace pkm::prs3
