#pragma once
/// \file forward_kinematics.hpp
/// Forward kinematics of the linear delta: slider heights h → platform
/// position p, in closed form. p is a common point of the three spheres of
/// radius l centred at aᵢ = cᵢ + hᵢ e_z (Minh 2020 eq. (4)). Derivation:
/// docs/delta-kinematics.md §4.
///
/// With b = a₂ − a₁, c = a₃ − a₁ and w = b × c, the points equidistant from the
/// three centres form the line through the circumcentre
///   m = a₁ + ((|b|² c − |c|² b) × w) / (2 |w|²)
/// along the triangle normal N = w/|w|; on that line |p − aᵢ|² = ρ² + t² with
/// ρ = |m − a₁| the circumradius, so the quadratic has no linear term:
///   p = m ± t N,  t = √((l − ρ)(l + ρ)).
/// No cancellation-prone quadratic formula is needed, and the case of equal
/// heights (horizontal triangle, N = e_z) is not special. The xy projection of
/// the centres is the fixed triangle cᵢ, so N_z = area_xy / area > 0 whenever
/// the azimuths are distinct and R ≠ r: the triangle is never vertical.
/// Sliders above (kAbove) take the lower root (platform below the sliders),
/// kBelow the upper one.

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/model.hpp"

namespace pkm::delta {

/// The two roots count as coincident (forward singularity: the platform in the
/// plane of the sphere centres, J_p_h unbounded) when t ≤ this × l, in the
/// precision of Real: 8 √ε. t = √((l − ρ)(l + ρ)) is resolved to about √(2ε) l
/// near zero, so below this a root separation is rounding. double 1.2e-7, float 2.8e-3.
template <class Real>
constexpr Real forward_singular_tolerance() {
  return Real(8) * sqrt_epsilon_of<Real>();
}
/// The double value of forward_singular_tolerance (1.2e-7).
inline constexpr double kForwardSingularTolerance = forward_singular_tolerance<double>();
/// The sphere centres count as collinear when |w|² ≤ this × ε² |b|² |c|²
/// (w = b × c: its components are rounded to ε |b| |c|, so |w|² has a floor of
/// about ε² |b|² |c|²). Only R = r makes them collinear (the docs above).
inline constexpr int kCollinearUlps2 = 64;

/// What forward kinematics found, in the precision of the solve (Real<Scalar>).
template <class Real>
struct [[nodiscard]] BasicForwardKinematicsReport {
  /// kOk; kNonFiniteInput (config untouched); kRodTooShort (circumradius ρ > l:
  /// the spheres do not meet, config untouched); kConstraintSingular (the
  /// centres are collinear, config untouched; or the two roots coincide,
  /// t ≤ forward_singular_tolerance l — a forward singularity — config holds
  /// the double root); kActuationSingular (the root is not on the configured
  /// branch: some leg points the wrong way, so reaching it needs a leg to pass
  /// through horizontal; config holds it).
  KinematicsStatus status{KinematicsStatus::kNotConverged};
  SliderBranch branch_found{SliderBranch::kAbove};  ///< side of the returned root (leg 1 if mixed)
  bool branch_consistent{false};      ///< all three legs on the same side of their sliders
  bool on_configured_branch{false};   ///< consistent and equal to the model's branch
  bool other_root_on_branch{false};   ///< the mirror root also lies on the configured branch
  Real residual_m{0};                 ///< max_i | |p − aᵢ| − l | at the returned root
  Real root_separation_m{0};          ///< distance 2t between the two roots

  BasicForwardKinematicsReport() = default;
  /// A report of another precision (a float solve kept in a double report).
  template <class Other>
  BasicForwardKinematicsReport(const BasicForwardKinematicsReport<Other>& o)  // NOLINT: implicit
      : status(o.status),
        branch_found(o.branch_found),
        branch_consistent(o.branch_consistent),
        on_configured_branch(o.on_configured_branch),
        other_root_on_branch(o.other_root_on_branch),
        residual_m(static_cast<Real>(o.residual_m)),
        root_separation_m(static_cast<Real>(o.root_separation_m)) {}
};
using ForwardKinematicsReport = BasicForwardKinematicsReport<double>;

/// Solves for p from the slider heights h_m and fills `config` (p_WP, h_m =
/// the input, leg vectors, leg angles). See BasicForwardKinematicsReport::status.
template <class Scalar>
BasicForwardKinematicsReport<Real<Scalar>> compute_forward_kinematics(const Model<Scalar>& model,
                                                                      const Vec3<Scalar>& h_m,
                                                                      Configuration<Scalar>& config) {
  using std::abs;
  using std::sqrt;
  using R_t = Real<Scalar>;
  BasicForwardKinematicsReport<R_t> report;
  if (!is_finite(h_m[0]) || !is_finite(h_m[1]) || !is_finite(h_m[2])) {
    report.status = KinematicsStatus::kNonFiniteInput;
    return report;
  }
  const Scalar l = model.parameters().rod_length_m;
  const R_t l_value = real_value(l);
  const Scalar s = model.branch_sign();

  // Sphere centres aᵢ = cᵢ + hᵢ e_z (Minh 2020 eq. (4), d = −h).
  Vec3<Scalar> a[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = model.leg_offset(i);
    a[i][2] = h_m[i];
  }
  const Vec3<Scalar> b = a[1] - a[0];
  const Vec3<Scalar> c = a[2] - a[0];
  Vec3<Scalar> w = b.cross(c);
  const Scalar w2 = w.squaredNorm();
  const R_t scale2 = real_value(b.squaredNorm()) * real_value(c.squaredNorm());
  const R_t eps = epsilon_of<Scalar>();
  if (!(real_value(w2) > R_t(kCollinearUlps2) * eps * eps * scale2) || !(scale2 > R_t(0))) {
    report.status = KinematicsStatus::kConstraintSingular;  // centres collinear (R = r)
    return report;
  }
  if (real_value(w[2]) < R_t(0)) w = -w;  // orient N upward (clockwise azimuth order)
  // Circumcentre offset from a₁.
  const Vec3<Scalar> m_off = (b.squaredNorm() * c - c.squaredNorm() * b).cross(w) / (Scalar(2) * w2);
  const Scalar rho = sqrt(m_off.squaredNorm());
  const Scalar t2 = (l - rho) * (l + rho);
  if (!(real_value(t2) >= R_t(0))) {
    report.status = KinematicsStatus::kRodTooShort;
    return report;
  }
  const Scalar t = sqrt(t2);
  const Vec3<Scalar> N = w / sqrt(w2);
  // Lower root for sliders above the platform, upper root below.
  const Vec3<Scalar> m = a[0] + m_off;
  const Vec3<Scalar> p = m - (s * t) * N;
  const Vec3<Scalar> p_other = m + (s * t) * N;

  config.p_WP = p;
  config.h_m = h_m;
  R_t residual(0);
  int above = 0;
  int other_on_branch = 0;
  const R_t s_value = real_value(s);
  for (int i = 0; i < 3; ++i) {
    update_leg_geometry(model, i, config);
    const Vec3<Scalar>& n = config.n_BD_W[i];
    residual = std::max(residual, abs(sqrt(real_value(n.squaredNorm())) - l_value));
    if (real_value(n[2]) < R_t(0)) ++above;
    if (s_value * real_value(p_other[2] - h_m[i]) < R_t(0)) ++other_on_branch;
  }
  report.residual_m = residual;
  report.root_separation_m = R_t(2) * real_value(t);
  report.branch_consistent = above == 3 || above == 0;
  report.branch_found = (report.branch_consistent ? above == 3 : real_value(config.n_BD_W[0][2]) < R_t(0))
                            ? SliderBranch::kAbove
                            : SliderBranch::kBelow;
  report.on_configured_branch =
      report.branch_consistent && report.branch_found == model.parameters().slider_branch;
  report.other_root_on_branch = other_on_branch == 3;
  if (!(real_value(t) > forward_singular_tolerance<R_t>() * l_value)) {
    report.status = KinematicsStatus::kConstraintSingular;
  } else if (!report.on_configured_branch) {
    report.status = KinematicsStatus::kActuationSingular;
  } else {
    report.status = KinematicsStatus::kOk;
  }
  return report;
}

}  // namespace pkm::delta
