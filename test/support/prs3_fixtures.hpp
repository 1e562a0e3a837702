#pragma once
/// \file prs3_fixtures.hpp
/// 3-PRS models for property tests: the reference robot (huang2025, as in
/// test/data/*.json) and seeded random geometries covering both charts, both
/// branches and arbitrary column phases — robots nobody tuned anything to.

#include <cmath>
#include <numbers>
#include <random>

#include "pkm/prs3/model.hpp"

namespace pkm::test {

/// huang2025 exactly as the reference data defines it (test/data/K1.json).
inline prs3::Parameters<double> huang2025_reference_parameters() {
  prs3::Parameters<double> p;
  p.rotation_chart = RotationChart::kZyx;
  p.slider_branch = prs3::SliderBranch::kAbove;
  p.base_radius_m = 0.31;
  p.platform_radius_m = 0.15;
  p.rod_length_m = 0.30;
  p.platform.mass_kg = 4.15;
  p.platform.inertia_com_B = Vec3<double>(0.0324, 0.0324, 0.0645).asDiagonal();
  p.rod.mass_kg = 0.578;
  p.rod.com_from_slider_m = 0.15;
  p.rod.inertia_com_L = Vec3<double>(1e-6, 0.0173 - 0.578 * 0.15 * 0.15,
                                     0.0173 - 0.578 * 0.15 * 0.15).asDiagonal();
  p.slider_mass_kg = 0.646;
  return p;
}

/// A random but buildable 3-PRS: R, r, l, phase φ₀, chart and branch drawn
/// from `rng`; columns 120° apart unless `irregular`, then each azimuth is
/// perturbed by up to ±15° (exercises the numerical parasitic-motion route).
inline prs3::Parameters<double> random_parameters(std::mt19937_64& rng, bool irregular = false) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  prs3::Parameters<double> p;
  p.rotation_chart = unit(rng) < 0.5 ? RotationChart::kZyx : RotationChart::kXyz;
  p.slider_branch = unit(rng) < 0.5 ? prs3::SliderBranch::kAbove : prs3::SliderBranch::kBelow;
  p.base_radius_m = 0.15 + 0.35 * unit(rng);
  p.platform_radius_m = (0.3 + 0.65 * unit(rng)) * p.base_radius_m;
  const double gap = p.base_radius_m - p.platform_radius_m;
  p.rod_length_m = gap + (0.5 + 2.0 * unit(rng)) * p.platform_radius_m;
  const double phase = 2 * std::numbers::pi * unit(rng);
  for (int i = 0; i < 3; ++i) {
    double az = phase + i * 2 * std::numbers::pi / 3;
    if (irregular) az += (unit(rng) - 0.5) * (30.0 * std::numbers::pi / 180.0);
    p.column_azimuth_rad[i] = az;
    p.platform_joint_azimuth_rad[i] = az;
  }
  p.platform.mass_kg = 1 + 10 * unit(rng);
  p.platform.inertia_com_B = Vec3<double>(0.03, 0.04, 0.06).asDiagonal();
  p.rod.mass_kg = 0.2 + unit(rng);
  p.rod.com_from_slider_m = unit(rng) * p.rod_length_m;
  p.rod.inertia_com_L = Vec3<double>(1e-4, 0.01, 0.011).asDiagonal();
  p.slider_mass_kg = 0.5 + unit(rng);
  return p;
}

/// A random pose with |α|, |β| ≤ max_tilt and z in ±0.1 m.
inline Vec3<double> random_pose(std::mt19937_64& rng, double max_tilt_rad = 0.35) {
  std::uniform_real_distribution<double> tilt(-max_tilt_rad, max_tilt_rad);
  std::uniform_real_distribution<double> height(-0.1, 0.1);
  return {height(rng), tilt(rng), tilt(rng)};
}

}  // namespace pkm::test
