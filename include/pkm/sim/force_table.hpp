#pragma once
/// \file force_table.hpp
/// Slider forces F(t) given as samples (t_k, F_k): linear interpolation
/// between them, held at the ends. What `pkm sim --force-csv` and the Python
/// `Robot.simulate(force=..., force_times=...)` drive the open loop with
/// (open_loop.hpp; docs/forward-dynamics.md). Setup-level data; evaluating
/// does not allocate.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"

namespace pkm::sim {

/// Samples of F(t): t_s strictly increasing and finite, one force per time
/// (N, along +Z, slider i in component i).
struct ForceTable {
  std::vector<double> t_s;
  std::vector<Vec3<double>> force_N;
};

/// What is wrong with `table` ("" when nothing): no samples, sizes that
/// differ, a non-finite time or force, or times not strictly increasing,
/// naming the 1-based sample.
inline std::string force_table_problem(const ForceTable& table) {
  if (table.t_s.empty()) return "no samples";
  if (table.t_s.size() != table.force_N.size()) {
    return std::to_string(table.t_s.size()) + " times for " + std::to_string(table.force_N.size()) + " forces";
  }
  for (std::size_t k = 0; k < table.t_s.size(); ++k) {
    const std::string sample = "sample " + std::to_string(k + 1) + ": ";
    if (!std::isfinite(table.t_s[k])) return sample + "time is not finite";
    if (k > 0 && !(table.t_s[k] > table.t_s[k - 1])) return sample + "times must increase strictly";
    if (!table.force_N[k].allFinite()) return sample + "non-finite force";
  }
  return "";
}

/// F(t): linear interpolation between the samples, the first force before
/// the first time and the last after the last. `table` must be valid
/// (force_table_problem(table) empty).
inline Vec3<double> interpolate_force(const ForceTable& table, double t_s) {
  if (t_s <= table.t_s.front()) return table.force_N.front();
  if (t_s >= table.t_s.back()) return table.force_N.back();
  const auto it = std::upper_bound(table.t_s.begin(), table.t_s.end(), t_s);
  const std::size_t k = static_cast<std::size_t>(it - table.t_s.begin());
  const double a = (t_s - table.t_s[k - 1]) / (table.t_s[k] - table.t_s[k - 1]);
  return (1 - a) * table.force_N[k - 1] + a * table.force_N[k];
}

}  // namespace pkm::sim
