#pragma once
/// \file delta_dynamics_fixtures.hpp
/// Random dynamic parameters, smooth platform trajectories and Jet-in-time
/// helpers for the delta dynamics tests (seeded; volume via PKM_TEST_VOLUME).

#include <ceres/jet.h>

#include <cmath>
#include <numbers>
#include <random>

#include "delta_fixtures.hpp"
#include "pkm/delta/model.hpp"

namespace pkm::delta::test {

using Jet1 = ceres::Jet<double, 1>;

/// A random but reachable delta around the minh2020 geometry with random masses,
/// payload, rotor, tilted gravity. `bar_inertia`: kGeneral a random SPD tensor
/// (full, with products of inertia); kTransverse diag(0, I_t, I_t) (a bar with
/// no spin inertia, what the rigid-body reference models).
enum class BarInertia { kGeneral, kTransverse };

inline Parameters<double> random_dynamic_parameters(std::mt19937_64& rng, BarInertia bar_inertia,
                                                    SliderBranch branch = SliderBranch::kAbove) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Parameters<double> p = minh2020_parameters(branch);
  p.base_radius_m = 0.14 + 0.04 * u(rng);
  p.platform_radius_m = 0.025 + 0.015 * u(rng);
  p.rod_length_m = 0.22 + 0.06 * u(rng);
  p.slider_mass_kg = 0.05 + u(rng);
  p.leg_mass_kg = 0.05 + u(rng);
  p.platform_mass_kg = 0.05 + u(rng);
  p.payload_mass_kg = u(rng);
  p.actuator.screw_lead_m = 0.004 + 0.02 * u(rng);
  p.actuator.rotor_inertia_kgm2 = 1e-6 * u(rng);
  p.gravity_W << 2 * (u(rng) - 0.5), 2 * (u(rng) - 0.5), -9.81;
  const double scale = p.leg_mass_kg * p.rod_length_m * p.rod_length_m / 12;
  if (bar_inertia == BarInertia::kTransverse) {
    const double it = scale * (0.2 + 2 * u(rng));
    p.leg_inertia_com_L.setZero();
    p.leg_inertia_com_L.diagonal() << 0, it, it;
  } else {
    Mat3<double> A;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) A(i, j) = u(rng) - 0.5;
    p.leg_inertia_com_L = scale * (A * A.transpose() + 0.1 * Mat3<double>::Identity());
  }
  return p;
}

/// p(t) = p0 + a ⊙ sin(ω t + φ) per axis: smooth, within radius 0.05 m of the axis.
struct SmoothTrajectory {
  Vec3<double> p0, a, w, phi;
  Vec3<double> p(double t) const {
    return p0 + a.cwiseProduct((w * t + phi).array().sin().matrix());
  }
  Vec3<double> pd(double t) const {
    return a.cwiseProduct(w).cwiseProduct((w * t + phi).array().cos().matrix());
  }
  Vec3<double> pdd(double t) const {
    return -a.cwiseProduct(w).cwiseProduct(w).cwiseProduct((w * t + phi).array().sin().matrix());
  }
};

inline SmoothTrajectory random_trajectory(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SmoothTrajectory s;
  s.p0 = random_position(rng, -0.3 + 0.15 * u(rng), 0.02);
  s.a << 0.02 * u(rng), 0.02 * u(rng), 0.03 * u(rng);
  s.w << 2 + 8 * u(rng), 2 + 8 * u(rng), 2 + 8 * u(rng);
  s.phi << 6 * u(rng), 6 * u(rng), 6 * u(rng);
  return s;
}

/// x(t) + ẋ ε: a Jet whose derivative part is the time derivative.
inline Vec3<Jet1> in_time(const Vec3<double>& x, const Vec3<double>& xd) {
  Vec3<Jet1> out;
  for (int k = 0; k < 3; ++k) {
    out[k] = Jet1(x[k]);
    out[k].v[0] = xd[k];
  }
  return out;
}

template <int R, int C>
Eigen::Matrix<double, R, C> derivative_of(const Eigen::Matrix<Jet1, R, C>& m) {
  Eigen::Matrix<double, R, C> out;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) out(i, j) = m(i, j).v[0];
  return out;
}

template <int R, int C>
Eigen::Matrix<double, R, C> value_of_matrix(const Eigen::Matrix<Jet1, R, C>& m) {
  Eigen::Matrix<double, R, C> out;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) out(i, j) = m(i, j).a;
  return out;
}

}  // namespace pkm::delta::test
