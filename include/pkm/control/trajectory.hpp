#pragma once
/// \file trajectory.hpp
/// Reference trajectories with exact derivatives: the papers' (Huang 2025
/// eq. (52), (54), (55); Chen 2021 eq. (1); Minh 2020's circle), quintic
/// point-to-point moves, constant poses, and tables read from CSV. A
/// Trajectory is a value (std::variant, no virtual calls, no allocation when
/// sampled); a table allocates once at construction.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <variant>
#include <vector>

#include "pkm/core/types.hpp"

namespace pkm::control {

/// Position, velocity and acceleration of the three task coordinates
/// ((z, α, β) for the 3-PRS, (x, y, z) for the delta).
struct TrajectorySample {
  Vec3<double> q{Vec3<double>::Zero()}, qd{Vec3<double>::Zero()}, qdd{Vec3<double>::Zero()};
};

/// Huang 2025 eq. (52) as docs/paper-readings.md §1 reads it: z = 0.05 t², α = atan(sin(πt/18)),
/// β = atan(cos(πt/18)) (the printed constants atan(sin(π/18)) would start α off
/// target, contradicting the text; this reading starts α on target, z and β not).
struct Huang2025SlidingMode {
  double z_gain_m_s2{0.05};
  TrajectorySample sample(double t) const {
    const double w = std::numbers::pi / 18;
    const double s = std::sin(w * t), c = std::cos(w * t);
    TrajectorySample out;
    out.q << z_gain_m_s2 * t * t, std::atan(s), std::atan(c);
    out.qd << 2 * z_gain_m_s2 * t, w * c / (1 + s * s), -w * s / (1 + c * c);
    // d/dt [w c / (1 + s²)] = −w² s (1 + s² + 2c²) / (1 + s²)²
    out.qdd << 2 * z_gain_m_s2, -w * w * s * (1 + s * s + 2 * c * c) / ((1 + s * s) * (1 + s * s)),
        -w * w * c * (1 + c * c + 2 * s * s) / ((1 + c * c) * (1 + c * c));
    return out;
  }
};

/// Huang 2025 eq. (54): α = ½ (6π/180) t², z = β = 0.
struct Huang2025Experiment54 {
  TrajectorySample sample(double t) const {
    const double a = 6 * std::numbers::pi / 180;
    TrajectorySample out;
    out.q << 0, 0.5 * a * t * t, 0;
    out.qd << 0, a * t, 0;
    out.qdd << 0, a, 0;
    return out;
  }
};

/// Huang 2025 eq. (55): z = 6 t² mm, α = β = 0.
struct Huang2025Experiment55 {
  TrajectorySample sample(double t) const {
    TrajectorySample out;
    out.q << 6e-3 * t * t, 0, 0;
    out.qd << 12e-3 * t, 0, 0;
    out.qdd << 12e-3, 0, 0;
    return out;
  }
};

/// Chen 2021 eq. (1): α = A sin(ωt), β = A cos(ωt), z = z0 (A = 0.3 rad, ω = 0.4π).
struct Chen2021Cone {
  double amplitude_rad{0.3};
  double omega_rad_s{0.4 * std::numbers::pi};
  double z_m{0};
  TrajectorySample sample(double t) const {
    const double s = std::sin(omega_rad_s * t), c = std::cos(omega_rad_s * t);
    const double a = amplitude_rad, w = omega_rad_s;
    TrajectorySample out;
    out.q << z_m, a * s, a * c;
    out.qd << 0, a * w * c, -a * w * s;
    out.qdd << 0, -a * w * w * s, -a * w * w * c;
    return out;
  }
};

/// Minh 2020 §5: x = −ρ cos(2πft), y = ρ sin(2πft), z = z0 (ρ = 0.05 m, f = 1 Hz).
struct Minh2020Circle {
  double radius_m{0.05};
  double frequency_hz{1.0};
  double z_m{-0.2};
  TrajectorySample sample(double t) const {
    const double w = 2 * std::numbers::pi * frequency_hz;
    const double s = std::sin(w * t), c = std::cos(w * t);
    TrajectorySample out;
    out.q << -radius_m * c, radius_m * s, z_m;
    out.qd << radius_m * w * s, radius_m * w * c, 0;
    out.qdd << radius_m * w * w * c, -radius_m * w * w * s, 0;
    return out;
  }
};

/// Rest-to-rest quintic from `start` to `goal` over `duration_s` beginning at
/// `t0_s` (zero velocity and acceleration at both ends), held outside.
struct QuinticMove {
  Vec3<double> start{Vec3<double>::Zero()}, goal{Vec3<double>::Zero()};
  double t0_s{0}, duration_s{1};
  TrajectorySample sample(double t) const {
    const double tau = std::clamp((t - t0_s) / duration_s, 0.0, 1.0);
    const double inside = (t > t0_s && t < t0_s + duration_s) ? 1.0 : 0.0;
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double sd = 30 * tau * tau * (1 - tau) * (1 - tau) / duration_s;
    const double sdd = 60 * tau * (1 - tau) * (1 - 2 * tau) / (duration_s * duration_s);
    const Vec3<double> d = goal - start;
    return {start + s * d, inside * sd * d, inside * sdd * d};
  }
};

/// A constant pose (hold).
struct HoldPose {
  Vec3<double> q{Vec3<double>::Zero()};
  TrajectorySample sample(double) const { return {q, Vec3<double>::Zero(), Vec3<double>::Zero()}; }
};

/// Samples at increasing times, linearly interpolated (q, q̇, q̈ each), held at the ends.
/// Rates missing from the source are differentiated once at construction
/// (central differences), never on the hot path.
class TableTrajectory {
 public:
  TableTrajectory() = default;
  TableTrajectory(std::vector<double> t, std::vector<TrajectorySample> samples)
      : t_(std::move(t)), samples_(std::move(samples)) {}

  /// Fills in q̇ and q̈ by central differences of q (one-sided at the ends).
  static TableTrajectory from_positions(std::vector<double> t, const std::vector<Vec3<double>>& q) {
    const std::size_t n = t.size();
    std::vector<TrajectorySample> s(n);
    for (std::size_t k = 0; k < n; ++k) s[k].q = q[k];
    for (std::size_t k = 0; k < n && n > 1; ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
      s[k].qd = (q[b] - q[a]) / (t[b] - t[a]);
    }
    for (std::size_t k = 0; k < n && n > 1; ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
      s[k].qdd = (s[b].qd - s[a].qd) / (t[b] - t[a]);
    }
    return TableTrajectory(std::move(t), std::move(s));
  }

  TrajectorySample sample(double t) const {
    if (t_.empty()) return {};
    if (t <= t_.front()) return samples_.front();
    if (t >= t_.back()) return samples_.back();
    // Binary search: O(log n), no allocation.
    std::size_t lo = 0, hi = t_.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (t_[mid] <= t ? lo : hi) = mid;
    }
    const double w = (t - t_[lo]) / (t_[hi] - t_[lo]);
    const TrajectorySample &a = samples_[lo], &b = samples_[hi];
    return {a.q + w * (b.q - a.q), a.qd + w * (b.qd - a.qd), a.qdd + w * (b.qdd - a.qdd)};
  }
  double end_time() const { return t_.empty() ? 0.0 : t_.back(); }

 private:
  std::vector<double> t_;
  std::vector<TrajectorySample> samples_;
};

/// Any of the above, sampled without a virtual call, plus an offset added to q
/// (e.g. a trajectory defined about the home height).
struct Trajectory {
  std::variant<HoldPose, Huang2025SlidingMode, Huang2025Experiment54, Huang2025Experiment55, Chen2021Cone,
               Minh2020Circle, QuinticMove, TableTrajectory>
      kind{HoldPose{}};
  Vec3<double> offset{Vec3<double>::Zero()};

  TrajectorySample sample(double t) const {
    TrajectorySample s = std::visit([t](const auto& k) { return k.sample(t); }, kind);
    s.q += offset;
    return s;
  }
};

}  // namespace pkm::control
