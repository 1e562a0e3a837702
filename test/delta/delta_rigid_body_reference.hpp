#pragma once
/// \file delta_rigid_body_reference.hpp
/// An independent exact model of the linear delta for the dynamics tests, in
/// the minimal coordinates p by virtual power. It shares no code with the
/// library's kinematics or dynamics: its own inverse kinematics, body
/// velocities written from the geometry, and accelerations as exact time
/// derivatives (the velocities evaluated on Jets x + ẋ ε).
///
/// Bodies: sliders (mass m₁ + J_m (2π/P)², weight m₁) moving ḣᵢ e_z; each leg
/// one rigid bar from Bᵢ to Dᵢ along nᵢ, COM at the midpoint, angular velocity
/// ω = n × ṅ / l² (no spin about the bar), inertia I_t (I − e eᵀ) about the COM
/// (I_t = transverse inertia; spin inertia is irrelevant as ω ⊥ e); platform
/// and payload translating with p.
///   J_h_pᵀ F = Σ_b m_b J_vbᵀ (a_b − g) + J_ωbᵀ (I_b ω̇_b + ω_b × I_b ω_b)

#include <ceres/jet.h>

#include <array>
#include <cmath>
#include <numbers>

#include "pkm/core/types.hpp"
#include "pkm/delta/model.hpp"

namespace pkm::delta::test {

template <class T>
struct ReferenceVelocities {
  Vec3<T> hd;
  std::array<Vec3<T>, 3> v_bar, w_bar, e_bar;
};

/// Body velocities at (p, ṗ) from the geometry only (own IK). Returns false if unreachable.
template <class T>
bool reference_velocities(const Parameters<double>& par, const Vec3<T>& p, const Vec3<T>& pd,
                          ReferenceVelocities<T>& out) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double s = par.slider_branch == SliderBranch::kAbove ? 1.0 : -1.0;
  const double l = par.rod_length_m;
  for (int i = 0; i < 3; ++i) {
    const double phi = par.column_azimuth_rad[i];
    const Vec3<T> A(T(par.base_radius_m * cos(phi)), T(par.base_radius_m * sin(phi)), T(0));
    const Vec3<T> D = p + Vec3<T>(T(par.platform_radius_m * cos(phi)), T(par.platform_radius_m * sin(phi)), T(0));
    const T dx = D[0] - A[0], dy = D[1] - A[1];
    const T disc = T(l * l) - dx * dx - dy * dy;
    if (!(disc > T(0))) return false;
    const T h = D[2] + T(s) * sqrt(disc);  // |D − A − h e_z| = l
    const Vec3<T> n(dx, dy, D[2] - h);
    // n·(ṗ − ḣ e_z) = 0
    const T hd = n.dot(pd) / n[2];
    Vec3<T> nd = pd;
    nd[2] -= hd;
    out.hd[i] = hd;
    out.e_bar[i] = n / T(l);
    out.w_bar[i] = n.cross(nd) / T(l * l);
    Vec3<T> v = T(0.5) * pd;
    v[2] += T(0.5) * hd;
    out.v_bar[i] = v;
  }
  return true;
}

/// Drive forces F (N, along +Z) for the platform motion (p, ṗ, p̈).
inline bool reference_drive_forces(const Parameters<double>& par, const Vec3<double>& p, const Vec3<double>& pd,
                                   const Vec3<double>& pdd, Vec3<double>& F) {
  using Jet = ceres::Jet<double, 1>;
  Vec3<Jet> pj, pdj;
  for (int k = 0; k < 3; ++k) {
    pj[k] = Jet(p[k]);
    pj[k].v[0] = pd[k];
    pdj[k] = Jet(pd[k]);
    pdj[k].v[0] = pdd[k];
  }
  ReferenceVelocities<Jet> vj;
  if (!reference_velocities(par, pj, pdj, vj)) return false;
  const double ratio = 2 * std::numbers::pi / par.actuator.screw_lead_m;
  const double m_slider = par.slider_mass_kg + par.actuator.rotor_inertia_kgm2 * ratio * ratio;
  const double m_platform = par.platform_mass_kg + par.payload_mass_kg;
  const double m_bar = par.leg_mass_kg;
  const double I_t = par.leg_inertia_com_L(1, 1);
  const Vec3<double>& g = par.gravity_W;
  Vec3<double> Q = Vec3<double>::Zero();
  Mat3<double> J_h_p;
  for (int k = 0; k < 3; ++k) {
    const Vec3<double> ek = Vec3<double>::Unit(k);
    ReferenceVelocities<double> vk;  // velocities are linear in ṗ: the virtual velocities for ṗ = e_k
    if (!reference_velocities(par, p, ek, vk)) return false;
    J_h_p.col(k) = vk.hd;
    Q[k] += m_platform * ek.dot(pdd - g);
    for (int i = 0; i < 3; ++i) {
      const double hdd = vj.hd[i].v[0];
      Q[k] += vk.hd[i] * (m_slider * hdd - par.slider_mass_kg * g[2]);
      Vec3<double> a, w, wd, e;
      for (int j = 0; j < 3; ++j) {
        a[j] = vj.v_bar[i][j].v[0];
        w[j] = vj.w_bar[i][j].a;
        wd[j] = vj.w_bar[i][j].v[0];
        e[j] = vj.e_bar[i][j].a;
      }
      const Mat3<double> I_W = I_t * (Mat3<double>::Identity() - e * e.transpose());
      Q[k] += m_bar * vk.v_bar[i].dot(a - g);
      Q[k] += vk.w_bar[i].dot(I_W * wd + w.cross(I_W * w));
    }
  }
  F = J_h_p.transpose().inverse() * Q;
  return true;
}

}  // namespace pkm::delta::test
