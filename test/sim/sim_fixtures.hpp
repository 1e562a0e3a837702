#pragma once
// Shared helpers for the simulation tests: the reference robot with a given
// gravity, the paper-000 force scenarios, and comparisons relative to range.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"
#include "pkm/prs3/model.hpp"
#include "prs3_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::test {

inline prs3::Parameters<double> huang2025_with_gravity(double g) {
  prs3::Parameters<double> p = huang2025_reference_parameters();
  p.gravity_W = Vec3<double>(0, 0, -g);
  return p;
}

/// g (m_p/3 + m_b + m_l): the static share per slider of Huang 2025 eq. (32)–(33).
inline double static_share_N(const prs3::Parameters<double>& p) {
  return -p.gravity_W[2] * (p.platform.mass_kg / 3 + p.slider_mass_kg + p.rod.mass_kg);
}

/// Huang 2025 eq. (31)–(33) slider forces.
inline Vec3<double> force_eq31(double) { return {0.003, 0.005, -0.002}; }
inline Vec3<double> force_eq32(const prs3::Parameters<double>& p) {
  const double fs = static_share_N(p);
  return {fs + 0.003, fs + 0.005, fs - 0.002};
}
inline Vec3<double> force_eq33(const prs3::Parameters<double>& p, double t) {
  const double fs = static_share_N(p);
  return {fs - 0.04 * t * t + 0.004, fs - 0.04 * t * t + 0.004, fs + 0.08 * t * t + 0.004};
}

/// max |a − b| / (max b − min b) over a column.
inline double error_over_range(const std::vector<double>& ours, const std::vector<double>& ref) {
  double lo = ref[0], hi = ref[0], err = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    lo = std::min(lo, ref[k]);
    hi = std::max(hi, ref[k]);
    err = std::max(err, std::abs(ours[k] - ref[k]));
  }
  return err / (hi - lo);
}

}  // namespace pkm::test
