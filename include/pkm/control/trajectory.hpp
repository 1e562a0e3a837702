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
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "pkm/core/types.hpp"

namespace pkm::control {

/// Position, velocity and acceleration of the three task coordinates
/// ((z, α, β) for the 3-PRS, (x, y, z) for the delta). `TrajectorySample` is
/// the double one; the analytic trajectories below sample in any scalar
/// (`sample<float>(t)` on a single-precision MCU), their parameters stay double
/// setup data.
template <class Scalar>
struct TrajectorySampleTpl {
  Vec3<Scalar> q{Vec3<Scalar>::Zero()}, qd{Vec3<Scalar>::Zero()}, qdd{Vec3<Scalar>::Zero()};

  template <class NewScalar>
  TrajectorySampleTpl<NewScalar> cast() const {
    return {q.template cast<NewScalar>(), qd.template cast<NewScalar>(), qdd.template cast<NewScalar>()};
  }
};
using TrajectorySample = TrajectorySampleTpl<double>;

/// Huang 2025 eq. (52) as docs/paper-readings.md §1 reads it: z = 0.05 t², α = atan(sin(πt/18)),
/// β = atan(cos(πt/18)) (the printed constants atan(sin(π/18)) would start α off
/// target, contradicting the text; this reading starts α on target, z and β not).
struct Huang2025SlidingMode {
  double z_gain_m_s2{0.05};
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar t) const {
    using std::atan;
    using std::cos;
    using std::sin;
    const Scalar w = std::numbers::pi_v<Scalar> / Scalar(18);
    const Scalar s = sin(w * t), c = cos(w * t);
    const Scalar k = Scalar(z_gain_m_s2), one(1), two(2);
    TrajectorySampleTpl<Scalar> out;
    out.q << k * t * t, atan(s), atan(c);
    out.qd << two * k * t, w * c / (one + s * s), -w * s / (one + c * c);
    // d/dt [w c / (1 + s²)] = −w² s (1 + s² + 2c²) / (1 + s²)²
    out.qdd << two * k, -w * w * s * (one + s * s + two * c * c) / ((one + s * s) * (one + s * s)),
        -w * w * c * (one + c * c + two * s * s) / ((one + c * c) * (one + c * c));
    return out;
  }
};

/// Huang 2025 eq. (54): α = ½ (6π/180) t², z = β = 0.
struct Huang2025Experiment54 {
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar t) const {
    const Scalar a = Scalar(6) * std::numbers::pi_v<Scalar> / Scalar(180);
    const Scalar zero(0);
    TrajectorySampleTpl<Scalar> out;
    out.q << zero, Scalar(0.5) * a * t * t, zero;
    out.qd << zero, a * t, zero;
    out.qdd << zero, a, zero;
    return out;
  }
};

/// Huang 2025 eq. (55): z = 6 t² mm, α = β = 0.
struct Huang2025Experiment55 {
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar t) const {
    const Scalar zero(0);
    TrajectorySampleTpl<Scalar> out;
    out.q << Scalar(6e-3) * t * t, zero, zero;
    out.qd << Scalar(12e-3) * t, zero, zero;
    out.qdd << Scalar(12e-3), zero, zero;
    return out;
  }
};

/// Chen 2021 eq. (1): α = A sin(ωt), β = A cos(ωt), z = z0 (A = 0.3 rad, ω = 0.4π).
struct Chen2021Cone {
  double amplitude_rad{0.3};
  double omega_rad_s{0.4 * std::numbers::pi};
  double z_m{0};
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar t) const {
    using std::cos;
    using std::sin;
    const Scalar a = Scalar(amplitude_rad), w = Scalar(omega_rad_s), zero(0);
    const Scalar s = sin(w * t), c = cos(w * t);
    TrajectorySampleTpl<Scalar> out;
    out.q << Scalar(z_m), a * s, a * c;
    out.qd << zero, a * w * c, -a * w * s;
    out.qdd << zero, -a * w * w * s, -a * w * w * c;
    return out;
  }
};

/// Minh 2020 §5: x = −ρ cos(2πft), y = ρ sin(2πft), z = z0 (ρ = 0.05 m, f = 1 Hz).
struct Minh2020Circle {
  double radius_m{0.05};
  double frequency_hz{1.0};
  double z_m{-0.2};
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar t) const {
    using std::cos;
    using std::sin;
    const Scalar w = Scalar(2) * std::numbers::pi_v<Scalar> * Scalar(frequency_hz);
    const Scalar s = sin(w * t), c = cos(w * t);
    const Scalar rho = Scalar(radius_m), zero(0);
    TrajectorySampleTpl<Scalar> out;
    out.q << -rho * c, rho * s, Scalar(z_m);
    out.qd << rho * w * s, rho * w * c, zero;
    out.qdd << rho * w * w * c, -rho * w * w * s, zero;
    return out;
  }
};

/// Rest-to-rest quintic from `start` to `goal` over `duration_s` beginning at
/// `t0_s` (zero velocity and acceleration at both ends), held outside.
struct QuinticMove {
  Vec3<double> start{Vec3<double>::Zero()}, goal{Vec3<double>::Zero()};
  double t0_s{0}, duration_s{1};
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar t) const {
    const Scalar t0 = Scalar(t0_s), T = Scalar(duration_s), zero(0), one(1);
    const Scalar tau = std::clamp((t - t0) / T, zero, one);
    const Scalar inside = (t > t0 && t < t0 + T) ? one : zero;
    const Scalar s = tau * tau * tau * (Scalar(10) - Scalar(15) * tau + Scalar(6) * tau * tau);
    const Scalar sd = Scalar(30) * tau * tau * (one - tau) * (one - tau) / T;
    const Scalar sdd = Scalar(60) * tau * (one - tau) * (one - Scalar(2) * tau) / (T * T);
    const Vec3<Scalar> q0 = start.cast<Scalar>();
    const Vec3<Scalar> d = goal.cast<Scalar>() - q0;
    return {q0 + s * d, inside * sd * d, inside * sdd * d};
  }
};

/// A constant pose (hold).
struct HoldPose {
  Vec3<double> q{Vec3<double>::Zero()};
  template <class Scalar = double>
  TrajectorySampleTpl<Scalar> sample(Scalar) const {
    return {q.cast<Scalar>(), Vec3<Scalar>::Zero(), Vec3<Scalar>::Zero()};
  }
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

  /// The same sampled in `Scalar` (float on a single-precision MCU): the
  /// analytic kinds evaluate in Scalar, a table interpolates in double and
  /// rounds. sample_as<double> is sample().
  template <class Scalar>
  TrajectorySampleTpl<Scalar> sample_as(Scalar t) const {
    if constexpr (std::is_same_v<Scalar, double>) {
      return sample(t);
    } else {
      TrajectorySampleTpl<Scalar> s = std::visit(
          [t](const auto& k) -> TrajectorySampleTpl<Scalar> {
            if constexpr (std::is_same_v<std::decay_t<decltype(k)>, TableTrajectory>) {
              return k.sample(static_cast<double>(t)).template cast<Scalar>();
            } else {
              return k.template sample<Scalar>(t);
            }
          },
          kind);
      s.q += offset.cast<Scalar>();
      return s;
    }
  }
};

}  // namespace pkm::control
