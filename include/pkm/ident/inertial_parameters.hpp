#pragma once
/// \file inertial_parameters.hpp
/// The standard inertial parameters of the 3-PRS bodies, in which the drive
/// forces and every joint reaction are linear (docs/identification.md §1), and
/// the log-Cholesky parameterisation of a body's pseudo-inertia that keeps an
/// identified body physically consistent (Rucker & Wensing 2022, RA-L 7(2)).
///
/// Layout of π (kStandardCount = 20), units SI:
///   0      platform m                                 kg
///   1–3    platform h = m c (frame P)                 kg·m
///   4–9    platform I about P: Ixx Iyy Izz Ixy Ixz Iyz kg·m²
///   10     rod m                                      kg
///   11     rod h_x = m · com_from_slider (frame L)    kg·m
///   12–17  rod I about the slider point A (frame L)   kg·m²
///   18     slider mass m_s                            kg
///   19     reflected rotor mass J_m (2π/P)²           kg
/// The payload of the robot file is not in π: it is known and held fixed.
/// Scalar-templated (double, ceres::Jet).

#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

#include "pkm/core/types.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

inline constexpr int kStandardCount = 20;
inline constexpr int kPlatformOffset = 0;
inline constexpr int kRodOffset = 10;
inline constexpr int kSliderIndex = 18;
inline constexpr int kRotorIndex = 19;

/// Short names of π's entries, for reports.
inline constexpr std::array<std::string_view, kStandardCount> kStandardNames{
    "platform.m",   "platform.hx",  "platform.hy",  "platform.hz",  "platform.Ixx", "platform.Iyy",
    "platform.Izz", "platform.Ixy", "platform.Ixz", "platform.Iyz", "rod.m",        "rod.hx",
    "rod.Ixx",      "rod.Iyy",      "rod.Izz",      "rod.Ixy",      "rod.Ixz",      "rod.Iyz",
    "slider.m",     "rotor.m_reflected"};

/// (m, h, I_O) → (m, c, I_C): c = h/m, I_C = I_O − m(|c|²1 − c cᵀ) (parallel axes).
template <class Scalar>
void body_from_standard(const Scalar* pi, Scalar& mass, Vec3<Scalar>& com, Mat3<Scalar>& inertia_com) {
  mass = pi[0];
  const Vec3<Scalar> h(pi[1], pi[2], pi[3]);
  com = h / mass;
  Mat3<Scalar> I_O;
  I_O << pi[4], pi[7], pi[8], pi[7], pi[5], pi[9], pi[8], pi[9], pi[6];
  inertia_com = I_O - mass * (com.squaredNorm() * Mat3<Scalar>::Identity() - com * com.transpose());
}

/// (m, c, I_C) → (m, h, I_O), the inverse of body_from_standard.
template <class Scalar>
void standard_from_body(const Scalar& mass, const Vec3<Scalar>& com, const Mat3<Scalar>& inertia_com,
                        Scalar* pi) {
  const Mat3<Scalar> I_O =
      inertia_com + mass * (com.squaredNorm() * Mat3<Scalar>::Identity() - com * com.transpose());
  pi[0] = mass;
  for (int k = 0; k < 3; ++k) pi[1 + k] = mass * com[k];
  pi[4] = I_O(0, 0);
  pi[5] = I_O(1, 1);
  pi[6] = I_O(2, 2);
  pi[7] = I_O(0, 1);
  pi[8] = I_O(0, 2);
  pi[9] = I_O(1, 2);
}

/// Writes π into `p` (platform, rod, slider, rotor); other fields untouched.
/// The rod COM lies on the rod axis in the model, so only h_x is taken.
template <class Scalar>
void apply_standard_parameters(const Scalar* pi, prs3::Parameters<Scalar>& p) {
  body_from_standard(pi + kPlatformOffset, p.platform.mass_kg, p.platform.com_B_m, p.platform.inertia_com_B);
  Scalar rod_pi[10] = {pi[10], pi[11], Scalar(0), Scalar(0), pi[12], pi[13], pi[14], pi[15], pi[16], pi[17]};
  Vec3<Scalar> rod_com;
  body_from_standard(rod_pi, p.rod.mass_kg, rod_com, p.rod.inertia_com_L);
  p.rod.com_from_slider_m = rod_com[0];
  p.slider_mass_kg = pi[kSliderIndex];
  const Scalar ratio = Scalar(2 * std::numbers::pi) / p.actuator.screw_lead_m;
  p.actuator.rotor_inertia_kgm2 = pi[kRotorIndex] / (ratio * ratio);
}

/// π of the parameters `p` (the payload is left out).
inline Eigen::Matrix<double, kStandardCount, 1> standard_parameters(const prs3::Parameters<double>& p) {
  Eigen::Matrix<double, kStandardCount, 1> pi;
  standard_from_body(p.platform.mass_kg, p.platform.com_B_m, p.platform.inertia_com_B, pi.data());
  double rod_pi[10];
  standard_from_body(p.rod.mass_kg, Vec3<double>(p.rod.com_from_slider_m, 0, 0), p.rod.inertia_com_L, rod_pi);
  pi[10] = rod_pi[0];
  pi[11] = rod_pi[1];
  for (int k = 0; k < 6; ++k) pi[12 + k] = rod_pi[4 + k];
  pi[kSliderIndex] = p.slider_mass_kg;
  const double ratio = 2 * std::numbers::pi / p.actuator.screw_lead_m;
  pi[kRotorIndex] = p.actuator.rotor_inertia_kgm2 * ratio * ratio;
  return pi;
}

/// Log-Cholesky θ = (α, d1, d2, d3, s12, s23, s13, t1, t2, t3) → π = (m, h, I_O)
/// (Rucker & Wensing 2022 eq. (9)–(12); the map of pinocchio's
/// LogCholeskyParametersTpl). The pseudo-inertia J = [[Σ, h], [hᵀ, m]],
/// Σ = ½ tr(I_O) 1 − I_O, is U Uᵀ with U = e^α [[e^d1, s12, s13, t1],
/// [0, e^d2, s23, t2], [0, 0, e^d3, t3], [0, 0, 0, 1]], so every θ ∈ ℝ¹⁰ is a
/// physically consistent body (m > 0, J ≻ 0: the triangle inequalities hold).
template <class Scalar>
void standard_from_log_cholesky(const Scalar* theta, Scalar* pi) {
  using std::exp;
  const Scalar& alpha = theta[0];
  const Scalar e1 = exp(theta[1]), e2 = exp(theta[2]), e3 = exp(theta[3]);
  const Scalar &s12 = theta[4], &s23 = theta[5], &s13 = theta[6];
  const Scalar &t1 = theta[7], &t2 = theta[8], &t3 = theta[9];
  const Scalar m = exp(Scalar(2) * alpha);
  pi[0] = m;
  pi[1] = m * t1;
  pi[2] = m * t2;
  pi[3] = m * t3;
  pi[4] = m * (s23 * s23 + t2 * t2 + t3 * t3 + e2 * e2 + e3 * e3);
  pi[5] = m * (s12 * s12 + s13 * s13 + t1 * t1 + t3 * t3 + e1 * e1 + e3 * e3);
  pi[6] = m * (s12 * s12 + s13 * s13 + s23 * s23 + t1 * t1 + t2 * t2 + e1 * e1 + e2 * e2);
  pi[7] = -m * (s12 * e2 + s13 * s23 + t1 * t2);
  pi[8] = -m * (s13 * e3 + t1 * t3);
  pi[9] = -m * (s23 * e3 + t2 * t3);
}

/// π = (m, h, I_O) → θ, the inverse of standard_from_log_cholesky. Returns
/// false (θ untouched) when the pseudo-inertia is not positive definite.
bool log_cholesky_from_standard(const double* pi, double* theta);

/// The pseudo-inertia J of π (4×4, kg·m²; J ≻ 0 ⇔ physically consistent).
Eigen::Matrix4d pseudo_inertia(const double* pi);

}  // namespace pkm::ident
