#pragma once
/// \file delta_fixtures.hpp
/// The minh2020 linear delta (Minh & Quyen 2020 §5) and seeded random
/// platform positions for the delta tests. Test volume is a knob: set
/// PKM_TEST_VOLUME=<factor> for a longer soak (default 1).

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "pkm/delta/model.hpp"

namespace pkm::delta::test {

/// Minh 2020 §5: l 0.242, R 0.16, r 0.029 (m), αᵢ = 0, 2π/3, 4π/3; m₁ 0.12, m₂ 2 × 0.15,
/// m_p 0.2 (kg); bar inertia diag(0, m l²/12, m l²/12).
inline Parameters<double> minh2020_parameters(SliderBranch branch = SliderBranch::kAbove) {
  Parameters<double> p;
  p.slider_branch = branch;
  p.base_radius_m = 0.16;
  p.platform_radius_m = 0.029;
  p.rod_length_m = 0.242;
  p.slider_mass_kg = 0.12;
  p.leg_mass_kg = 2 * 0.15;
  p.platform_mass_kg = 0.2;
  const double bar = p.leg_mass_kg * p.rod_length_m * p.rod_length_m / 12;
  p.leg_inertia_com_L.diagonal() << 0, bar, bar;
  return p;
}

/// Number of random samples: base × PKM_TEST_VOLUME.
inline int test_volume(int base) {
  const char* factor = std::getenv("PKM_TEST_VOLUME");
  const int f = factor != nullptr ? std::atoi(factor) : 1;
  return base * (f > 0 ? f : 1);
}

/// Heights of the platform centre used by the round-trip tests. With no
/// stroke limit every height is reachable; these put the sliders (kAbove) at
/// hᵢ ∈ [z + 0.072, z + 0.205] m.
inline constexpr double kHeights_m[] = {-0.35, -0.25, -0.15, -0.05};

/// Uniform in the disc of radius `radius_m` around the Z axis, at height z_m.
inline Vec3<double> random_position(std::mt19937_64& rng, double z_m, double radius_m = 0.1) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double rho = radius_m * std::sqrt(unit(rng));
  const double phi = 2 * std::numbers::pi * unit(rng);
  return {rho * std::cos(phi), rho * std::sin(phi), z_m};
}

inline double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace pkm::delta::test
