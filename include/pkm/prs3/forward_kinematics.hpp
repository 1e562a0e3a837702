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

#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"

namespace pkm::prs3 {

struct ForwardKinematicsOptions {
  int max_iterations{25};
  double tolerance_m{1e-14};  ///< on max |h(q) − h_measured|
  double max_step_rad{0.2};   ///< step limit on α, β per iteration (z step scaled by l)
};

struct [[nodiscard]] ForwardKinematicsReport {
  KinematicsStatus status{KinematicsStatus::kNotConverged};
  int iterations{0};
  double residual_m{0};        ///< max |h(q) − h_measured| at the returned pose
  bool platform_upright{true};  ///< the assembly mode found: platform normal has +Z component
};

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
/// `config` holds the last iterate.
template <class Scalar>
ForwardKinematicsReport compute_forward_kinematics(const Model<Scalar>& model,
                                                   const Vec3<Scalar>& h_measured,
                                                   const Vec3<Scalar>& q_guess,
                                                   Configuration<Scalar>& config,
                                                   Mat3<Scalar>& J_h_q,
                                                   const ForwardKinematicsOptions& options = {}) {
  using std::abs;
  ForwardKinematicsReport report;
  if (!is_finite(h_measured[0]) || !is_finite(h_measured[1]) || !is_finite(h_measured[2]) ||
      !is_finite(q_guess[0]) || !is_finite(q_guess[1]) || !is_finite(q_guess[2])) {
    report.status = KinematicsStatus::kNonFiniteInput;
    return report;
  }
  const double l = value_of(model.parameters().rod_length_m);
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
  for (int iteration = 0; iteration <= options.max_iterations; ++iteration) {
    const Vec3<Scalar> residual = config.h_m - h_measured;
    double max_residual = 0;
    for (int i = 0; i < 3; ++i) max_residual = std::max(max_residual, std::abs(value_of(residual[i])));
    report.iterations = iteration;
    report.residual_m = max_residual;
    const KinematicsStatus vel_status = compute_slider_jacobian(model, config, J_h_q);
    if (max_residual <= options.tolerance_m) {
      report.status = vel_status;
      report.platform_upright = value_of(config.R_WP(2, 2)) > 0.0;
      return report;
    }
    if (vel_status != KinematicsStatus::kOk) {
      report.status = vel_status;
      return report;
    }
    if (iteration == options.max_iterations) break;
    const Vec3<Scalar> step = J_h_q.inverse() * residual;
    // Limit the step so a far guess cannot jump to another assembly mode.
    double scale = 1.0;
    const double step_z = std::abs(value_of(step[0])) / l;
    const double step_tilt = std::max(std::abs(value_of(step[1])), std::abs(value_of(step[2])));
    const double largest = std::max(step_z, step_tilt);
    if (largest > options.max_step_rad) scale = options.max_step_rad / largest;
    // Backtrack into the reachable set if the full step leaves it.
    for (int halving = 0; halving < 30; ++halving) {
      const Vec3<Scalar> trial = q - Scalar(scale) * step;
      status = compute_inverse_kinematics(model, trial, config);
      if (status == KinematicsStatus::kOk) {
        q = trial;
        break;
      }
      scale *= 0.5;
    }
    if (status != KinematicsStatus::kOk) {
      report.status = status;
      return report;
    }
  }
  report.status = KinematicsStatus::kNotConverged;
  report.platform_upright = value_of(config.R_WP(2, 2)) > 0.0;
  return report;
}

}  // namespace pkm::prs3
