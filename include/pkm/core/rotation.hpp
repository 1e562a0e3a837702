#pragma once
/// \file rotation.hpp
/// The two Euler-angle charts the papers use, the angular-velocity map
/// ω_W = E(Θ) Θ̇ for Θ = (α, β, γ), and its time derivative Ė.
///
///   kZyx: R = Rz(γ) Ry(β) Rx(α)   (Huang 2025 eq. (3))
///   kXyz: R = Rx(α) Ry(β) Rz(γ)   (Wang 2016 eq. (2), Chen 2021)
///
/// Derivation of E and Ė: docs/kinematics.md §2.

#include <cmath>

#include "pkm/core/types.hpp"

namespace pkm {

enum class RotationChart { kZyx, kXyz };

template <class Scalar>
Mat3<Scalar> rotation_x(const Scalar& a) {
  using std::cos;
  using std::sin;
  Mat3<Scalar> r;
  const Scalar c = cos(a), s = sin(a);
  r << Scalar(1), Scalar(0), Scalar(0), Scalar(0), c, -s, Scalar(0), s, c;
  return r;
}

template <class Scalar>
Mat3<Scalar> rotation_y(const Scalar& a) {
  using std::cos;
  using std::sin;
  Mat3<Scalar> r;
  const Scalar c = cos(a), s = sin(a);
  r << c, Scalar(0), s, Scalar(0), Scalar(1), Scalar(0), -s, Scalar(0), c;
  return r;
}

template <class Scalar>
Mat3<Scalar> rotation_z(const Scalar& a) {
  using std::cos;
  using std::sin;
  Mat3<Scalar> r;
  const Scalar c = cos(a), s = sin(a);
  r << c, -s, Scalar(0), s, c, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
  return r;
}

/// Sines and cosines of (α, β, γ), computed once per configuration and shared
/// by the rotation matrix and the angular-velocity map.
template <class Scalar>
struct EulerTrig {
  Scalar ca{1}, sa{0}, cb{1}, sb{0}, cg{1}, sg{0};
};

template <class Scalar>
EulerTrig<Scalar> euler_trig(const Scalar& alpha, const Scalar& beta, const Scalar& gamma) {
  using std::cos;
  using std::sin;
  return {cos(alpha), sin(alpha), cos(beta), sin(beta), cos(gamma), sin(gamma)};
}

/// Writes R_WP from the sines and cosines of the chart's angles into `r`
/// (in place: inverse kinematics fills its configuration without a copy).
template <class Scalar>
void set_rotation_from_trig(RotationChart chart, const EulerTrig<Scalar>& t, Mat3<Scalar>& r) {
  const Scalar &ca = t.ca, &sa = t.sa, &cb = t.cb, &sb = t.sb, &cg = t.cg, &sg = t.sg;
  if (chart == RotationChart::kZyx) {
    // Huang 2025 eq. (3).
    r << cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa,  //
        sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa,   //
        -sb, cb * sa, cb * ca;
  } else {
    // Wang 2016 eq. (2): Rx(α) Ry(β) Rz(γ).
    r << cb * cg, -cb * sg, sb,                                  //
        ca * sg + sa * sb * cg, ca * cg - sa * sb * sg, -sa * cb,  //
        sa * sg - ca * sb * cg, sa * cg + ca * sb * sg, ca * cb;
  }
}

/// R_WP from the sines and cosines of the chart's angles.
template <class Scalar>
Mat3<Scalar> rotation_from_trig(RotationChart chart, const EulerTrig<Scalar>& t) {
  Mat3<Scalar> r;
  set_rotation_from_trig(chart, t, r);
  return r;
}

/// E(Θ) from the sines and cosines; see angular_velocity_map.
template <class Scalar>
Mat3<Scalar> angular_velocity_map_from_trig(RotationChart chart, const EulerTrig<Scalar>& t) {
  Mat3<Scalar> e;
  if (chart == RotationChart::kZyx) {
    // ω = γ̇ e_z + Rz(γ) β̇ e_y + Rz(γ) Ry(β) α̇ e_x
    e << t.cg * t.cb, -t.sg, Scalar(0),  //
        t.sg * t.cb, t.cg, Scalar(0),    //
        -t.sb, Scalar(0), Scalar(1);
  } else {
    // ω = α̇ e_x + Rx(α) β̇ e_y + Rx(α) Ry(β) γ̇ e_z
    e << Scalar(1), Scalar(0), t.sb,  //
        Scalar(0), t.ca, -t.sa * t.cb,  //
        Scalar(0), t.sa, t.ca * t.cb;
  }
  return e;
}

/// R_WP from the chart's angles (α about x, β about y, γ about z).
template <class Scalar>
Mat3<Scalar> rotation_from_angles(RotationChart chart, const Scalar& alpha, const Scalar& beta,
                                  const Scalar& gamma) {
  return rotation_from_trig(chart, euler_trig(alpha, beta, gamma));
}

/// E(Θ) with ω_W = E Θ̇, columns ordered (α, β, γ). docs/kinematics.md eq. (K2).
template <class Scalar>
Mat3<Scalar> angular_velocity_map(RotationChart chart, const Scalar& alpha, const Scalar& beta,
                                  const Scalar& gamma) {
  return angular_velocity_map_from_trig(chart, euler_trig(alpha, beta, gamma));
}

/// Ė(Θ, Θ̇), the time derivative of angular_velocity_map. docs/kinematics.md eq. (K3).
template <class Scalar>
Mat3<Scalar> angular_velocity_map_derivative_from_trig(RotationChart chart, const EulerTrig<Scalar>& t,
                                                       const Scalar& alpha_d, const Scalar& beta_d,
                                                       const Scalar& gamma_d) {
  const Scalar &ca = t.ca, &sa = t.sa, &cb = t.cb, &sb = t.sb, &cg = t.cg, &sg = t.sg;
  Mat3<Scalar> ed;
  if (chart == RotationChart::kZyx) {
    ed << -sg * cb * gamma_d - cg * sb * beta_d, -cg * gamma_d, Scalar(0),  //
        cg * cb * gamma_d - sg * sb * beta_d, -sg * gamma_d, Scalar(0),     //
        -cb * beta_d, Scalar(0), Scalar(0);
  } else {
    ed << Scalar(0), Scalar(0), cb * beta_d,                              //
        Scalar(0), -sa * alpha_d, -ca * cb * alpha_d + sa * sb * beta_d,  //
        Scalar(0), ca * alpha_d, -sa * cb * alpha_d - ca * sb * beta_d;
  }
  return ed;
}

template <class Scalar>
Mat3<Scalar> angular_velocity_map_derivative(RotationChart chart, const Scalar& alpha,
                                             const Scalar& beta, const Scalar& gamma,
                                             const Scalar& alpha_d, const Scalar& beta_d,
                                             const Scalar& gamma_d) {
  return angular_velocity_map_derivative_from_trig(chart, euler_trig(alpha, beta, gamma), alpha_d,
                                                   beta_d, gamma_d);
}

}  // namespace pkm
