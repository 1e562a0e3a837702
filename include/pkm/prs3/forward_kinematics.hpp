#pragma once
/// \file forward_kinematics.hpp
/// Forward kinematics of the 3-PRS: slider heights → (z, α, β, x, y, γ).
/// Newton on the loop-closure equations reduced to the independent
/// coordinates, Φ(q) = h(q) − h_measured = 0, with the analytic Jacobian
/// ∂h/∂q (velocity_kinematics.hpp). The plane constraints are satisfied
/// exactly at every iterate by the parasitic-motion solution, so one 3×3
/// solve per iteration suffices. Warm-started from the caller's last pose.

#include <algorithm>
#include <cmath>
#include <limits>

#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"

namespace pkm::prs3 {

/// The default residual tolerance in rounding units of the length scale
/// l + r + max|h| (see BasicForwardKinematicsOptions::tolerance_m). A height
/// sums terms of that size, each rounded to about an ulp; Newton's residual
/// settles a few ulps from zero, and 8 lies above that floor.
inline constexpr int kForwardKinematicsToleranceUlps = 8;

/// Forward-kinematics settings in the precision of the solve (Real<Scalar>:
/// float for the firmware build, double otherwise).
template <class Real>
struct BasicForwardKinematicsOptions {
  int max_iterations{25};
  /// On max |h(q) − h_measured|; 0 (the default) means kForwardKinematicsToleranceUlps · ε ·
  /// (l + r + max|h_measured|), a few rounding units of the heights (huang2025 with
  /// h = 0.3 m: double 1.3e-15 m, float 7e-7 m; float 1.3e-6 m at h = 0.95 m).
  Real tolerance_m{0};
  /// The default tolerance's rounding units (used when tolerance_m is 0): 8
  /// for the library; 1 asks Newton to run to the scalar's rounding floor,
  /// where the floor rule stops it (the float state estimator does).
  int tolerance_ulps{kForwardKinematicsToleranceUlps};
  Real max_step_rad{Real(0.2)};  ///< step limit on α, β per iteration (z step scaled by l)
};
using ForwardKinematicsOptions = BasicForwardKinematicsOptions<double>;

template <class Real>
struct [[nodiscard]] BasicForwardKinematicsReport {
  KinematicsStatus status{KinematicsStatus::kNotConverged};
  int iterations{0};
  Real residual_m{0};           ///< max |h(q) − h_measured| at the returned pose
  bool platform_upright{true};  ///< the assembly mode found: platform normal has +Z component

  BasicForwardKinematicsReport() = default;
  /// A report of another precision (a float solve kept in a double report).
  template <class Other>
  BasicForwardKinematicsReport(const BasicForwardKinematicsReport<Other>& other)  // NOLINT: implicit
      : status(other.status),
        iterations(other.iterations),
        residual_m(static_cast<Real>(other.residual_m)),
        platform_upright(other.platform_upright) {}
};
using ForwardKinematicsReport = BasicForwardKinematicsReport<double>;

/// Newton stops too when the residual no longer decreases and is within this
/// many rounding units of the length scale: it has reached the floor of the
/// scalar's precision, and another step only moves it around in the noise.
inline constexpr int kForwardKinematicsFloorUlps = 64;

/// A pose guess from the slider heights alone: level platform at the mean height.
template <class Scalar>
Vec3<Scalar> forward_kinematics_cold_start(const Model<Scalar>& model, const Vec3<Scalar>& h) {
  using std::sqrt;
  const Parameters<Scalar>& p = model.parameters();
  const Scalar dr = p.base_radius_m - p.platform_radius_m;
  const Scalar vertical = sqrt(p.rod_length_m * p.rod_length_m - dr * dr);
  return Vec3<Scalar>((h[0] + h[1] + h[2]) / Scalar(3) - model.branch_sign() * vertical, Scalar(0),
                      Scalar(0));
}

/// Solves h(q) = h_measured for q, starting from `q_guess`. On success `config`
/// holds the solution and `J_h_q` the slider Jacobian there (so a state
/// estimator gets q̇ = J_h_q⁻¹ ḣ without another evaluation). On failure
/// `config` holds the last iterate. Converged: max |residual| ≤ the tolerance,
/// or a residual that stopped decreasing within kForwardKinematicsFloorUlps · ε ·
/// (l + r + max|h|) (the rounding floor: a guard; every float solve on the
/// shipped robots' grids met the tolerance itself, docs/firmware.md).
template <class Scalar>
BasicForwardKinematicsReport<Real<Scalar>> compute_forward_kinematics(
    const Model<Scalar>& model, const Vec3<Scalar>& h_measured, const Vec3<Scalar>& q_guess,
    Configuration<Scalar>& config, Mat3<Scalar>& J_h_q,
    const BasicForwardKinematicsOptions<Real<Scalar>>& options = {}) {
  using std::abs;
  using R_t = Real<Scalar>;
  BasicForwardKinematicsReport<R_t> report;
  if (!is_finite(h_measured[0]) || !is_finite(h_measured[1]) || !is_finite(h_measured[2]) ||
      !is_finite(q_guess[0]) || !is_finite(q_guess[1]) || !is_finite(q_guess[2])) {
    report.status = KinematicsStatus::kNonFiniteInput;
    return report;
  }
  const Parameters<Scalar>& p = model.parameters();
  const R_t l = real_value(p.rod_length_m);
  R_t length_scale = l + real_value(p.platform_radius_m);
  R_t h_largest(0);
  for (int i = 0; i < 3; ++i) h_largest = std::max(h_largest, abs(real_value(h_measured[i])));
  length_scale += h_largest;
  const R_t tolerance = options.tolerance_m > R_t(0)
                            ? options.tolerance_m
                            : R_t(options.tolerance_ulps) * epsilon_of<Scalar>() * length_scale;
  const R_t floor = R_t(kForwardKinematicsFloorUlps) * epsilon_of<Scalar>() * length_scale;
  Vec3<Scalar> q = q_guess;
  KinematicsStatus status = compute_inverse_kinematics(model, q, config);
  for (int halving = 0; status == KinematicsStatus::kRodTooShort && halving < 8; ++halving) {
    q[1] *= Scalar(0.5);  // an unreachable guess: pull the tilt toward level
    q[2] *= Scalar(0.5);
    status = compute_inverse_kinematics(model, q, config);
  }
  if (status != KinematicsStatus::kOk) {
    report.status = status;
    return report;
  }
  R_t previous_residual = std::numeric_limits<R_t>::infinity();
  for (int iteration = 0; iteration <= options.max_iterations; ++iteration) {
    const Vec3<Scalar> residual = config.h_m - h_measured;
    R_t max_residual(0);
    for (int i = 0; i < 3; ++i) max_residual = std::max(max_residual, abs(real_value(residual[i])));
    report.iterations = iteration;
    report.residual_m = max_residual;
    const KinematicsStatus vel_status = compute_slider_jacobian(model, config, J_h_q);
    if (max_residual <= tolerance || (max_residual >= previous_residual && max_residual <= floor)) {
      report.status = vel_status;
      report.platform_upright = real_value(config.R_WP(2, 2)) > R_t(0);
      return report;
    }
    previous_residual = max_residual;
    if (vel_status != KinematicsStatus::kOk) {
      report.status = vel_status;
      return report;
    }
    if (iteration == options.max_iterations) break;
    const Vec3<Scalar> step = J_h_q.inverse() * residual;
    // Limit the step so a far guess cannot jump to another assembly mode.
    R_t scale(1);
    const R_t step_z = abs(real_value(step[0])) / l;
    const R_t step_tilt = std::max(abs(real_value(step[1])), abs(real_value(step[2])));
    const R_t largest = std::max(step_z, step_tilt);
    if (largest > options.max_step_rad) scale = options.max_step_rad / largest;
    // Backtrack into the reachable set if the full step leaves it.
    for (int halving = 0; halving < 30; ++halving) {
      const Vec3<Scalar> trial = q - Scalar(scale) * step;
      status = compute_inverse_kinematics(model, trial, config);
      if (status == KinematicsStatus::kOk) {
        q = trial;
        break;
      }
      scale *= R_t(0.5);
    }
    if (status != KinematicsStatus::kOk) {
      report.status = status;
      return report;
    }
  }
  report.status = KinematicsStatus::kNotConverged;
  report.platform_upright = real_value(config.R_WP(2, 2)) > R_t(0);
  return report;
}

}  // namespace pkm::prs3
