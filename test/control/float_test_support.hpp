#pragma once
/// \file float_test_support.hpp
/// What the float-against-double tests share: the shipped robots
/// (config/robots/*.yaml) and a workspace grid of each, and the "range" a
/// bound is relative to. The grid is 5 heights × 9 × 9 orientations (3-PRS:
/// z, α, β; delta: z, x, y), the reachable points of it by the double
/// workspace check (prs3::check_pose, delta::check_position), heights between
/// 10 % and 90 % of the reachable level-pose interval, angles within ±0.35 rad
/// (delta: x, y within ±0.6 of the platform-to-column offset).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/workspace.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/workspace.hpp"
#include "test_data.hpp"

namespace pkm::test {

inline std::vector<io::RobotDescription> shipped_robots() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("config/robots"))) {
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<io::RobotDescription> robots;
  for (const std::string& p : paths) robots.push_back(io::load_robot(p));
  return robots;
}

/// The reachable interval of the first coordinate along `line(s)` for s in
/// [lo, hi], scanned in 2000 steps; {NaN, NaN} when nothing is reachable.
template <class Reachable>
std::pair<double, double> reachable_interval(double lo, double hi, const Reachable& reachable) {
  double first = NAN, last = NAN;
  for (int k = 0; k <= 2000; ++k) {
    const double s = lo + (hi - lo) * k / 2000.0;
    if (reachable(s)) {
      if (std::isnan(first)) first = s;
      last = s;
    }
  }
  return {first, last};
}

/// The grid: 5 heights at 10, 30, 50, 70, 90 % of [z0, z1] × 9 × 9 points
/// `point(z, a, b)` (a, b = 0…8), those `reachable` accepts.
template <class Point, class Reachable>
std::vector<Vec3<double>> grid_of(double z0, double z1, const Point& point, const Reachable& reachable) {
  std::vector<Vec3<double>> grid;
  if (std::isnan(z0)) return grid;
  for (int i = 0; i < 5; ++i) {
    const double z = z0 + (z1 - z0) * (0.1 + 0.2 * i);
    for (int a = 0; a < 9; ++a) {
      for (int b = 0; b < 9; ++b) {
        const Vec3<double> x = point(z, a, b);
        if (reachable(x)) grid.push_back(x);
      }
    }
  }
  return grid;
}

inline std::vector<Vec3<double>> prs3_grid(const prs3::Model<double>& model) {
  prs3::Configuration<double> cfg;
  prs3::VelocityKinematics<double> vel;
  const double l = model.parameters().rod_length_m;
  const auto reachable = [&](const Vec3<double>& q) { return prs3::check_pose(model, q, cfg, vel).reachable(); };
  const auto [z0, z1] = reachable_interval(-3 * l, 3 * l, [&](double z) { return reachable(Vec3<double>(z, 0, 0)); });
  return grid_of(
      z0, z1, [](double z, int a, int b) { return Vec3<double>(z, -0.35 + 0.0875 * a, -0.35 + 0.0875 * b); },
      reachable);
}

inline std::vector<Vec3<double>> delta_grid(const delta::Model<double>& model) {
  delta::Configuration<double> cfg;
  delta::VelocityKinematics<double> vel;
  const delta::Parameters<double>& p = model.parameters();
  const double reach = std::abs(p.base_radius_m - p.platform_radius_m);
  const double l = p.rod_length_m;
  const auto reachable = [&](const Vec3<double>& x) {
    return delta::check_position(model, x, cfg, vel).reachable();
  };
  const auto [z0, z1] = reachable_interval(-3 * l, 3 * l, [&](double z) { return reachable(Vec3<double>(0, 0, z)); });
  return grid_of(
      z0, z1,
      [reach](double z, int a, int b) { return Vec3<double>(reach * (-0.6 + 0.15 * a), reach * (-0.6 + 0.15 * b), z); },
      reachable);
}

/// max − min over a set of values (the "range" a relative bound refers to).
struct Range {
  double lo{INFINITY}, hi{-INFINITY};
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double width() const { return hi - lo; }
};

/// The largest deviation of float results from double ones, and the range
/// of the double results it is relative to.
struct MaxError {
  double error{0};
  Range range;
  void add(const Vec3<double>& reference, const Vec3<double>& value) {
    for (int i = 0; i < 3; ++i) range.add(reference[i]);
    error = std::max(error, (value - reference).cwiseAbs().maxCoeff());
  }
  double relative() const { return error / range.width(); }
};

}  // namespace pkm::test
