#pragma once
/// \file workspace.hpp
/// Is a platform position reachable by the linear delta, and if not, why: leg
/// length, slider stroke, leg angle limit, actuation singularity (leg
/// horizontal, n_iz → 0); and how well conditioned J_h_p is.

#include <Eigen/SVD>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>

#include "pkm/core/message_format.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/configuration.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/velocity_kinematics.hpp"

namespace pkm::delta {

enum class Reachability : std::uint8_t {
  kReachable = 0,
  kNonFinite,
  kRodTooShort,         ///< l ≤ horizontal distance |(p − cᵢ)_xy|
  kSliderBelowStroke,   ///< hᵢ < limits.slider_min_m
  kSliderAboveStroke,   ///< hᵢ > limits.slider_max_m
  kLegAngleLimit,       ///< leg angle from the column > limits.rod_angle_max_rad
  kActuationSingular,   ///< a leg (nearly) horizontal: |n_iz| ≤ kLegHorizontalTolerance l
  kIllConditioned,      ///< rcond(J_h_p) below limits.min_jacobian_rcond
};

constexpr std::string_view to_string(Reachability r) {
  switch (r) {
    case Reachability::kReachable: return "reachable";
    case Reachability::kNonFinite: return "non-finite position";
    case Reachability::kRodTooShort: return "leg too short";
    case Reachability::kSliderBelowStroke: return "slider below stroke";
    case Reachability::kSliderAboveStroke: return "slider above stroke";
    case Reachability::kLegAngleLimit: return "leg angle limit";
    case Reachability::kActuationSingular: return "actuation singularity (leg horizontal)";
    case Reachability::kIllConditioned: return "ill-conditioned Jacobian";
  }
  return "unknown";
}

struct [[nodiscard]] WorkspaceCheck {
  Reachability reason{Reachability::kReachable};
  int leg{-1};               ///< the leg that failed (0-based), −1 if none / not leg-specific
  double value{0};           ///< the offending value (m, rad or rcond)
  double limit{0};           ///< the limit it broke
  double jacobian_rcond{0};  ///< σ_min/σ_max of J_h_p (dimensionless, m/m); 0 when not computed
  bool reachable() const { return reason == Reachability::kReachable; }
};

/// Reciprocal condition number σ_min/σ_max of J_h_p (already m/m, no
/// scaling). Fixed-size SVD: no heap.
inline double jacobian_rcond(const Mat3<double>& J_h_p) {
  const Eigen::JacobiSVD<Mat3<double>> svd(J_h_p);
  const Vec3<double> sv = svd.singularValues();
  return sv[0] > 0 ? sv[2] / sv[0] : 0.0;
}

/// Checks the platform position p_WP against geometry and limits; writes the
/// configuration and Jacobians it computed. Checks run in the order of the
/// Reachability values; the first failure is reported.
inline WorkspaceCheck check_position(const Model<double>& model, const Vec3<double>& p_WP,
                                     Configuration<double>& config, VelocityKinematics<double>& vel) {
  WorkspaceCheck check;
  const Limits<double>& lim = model.parameters().limits;
  const double l = model.parameters().rod_length_m;
  const KinematicsStatus ik = compute_inverse_kinematics(model, p_WP, config);
  if (ik == KinematicsStatus::kNonFiniteInput) {
    check.reason = Reachability::kNonFinite;
    return check;
  }
  if (ik == KinematicsStatus::kRodTooShort) {
    for (int i = 0; i < 3; ++i) {
      const Vec3<double>& c = model.leg_offset(i);
      const double rho = std::hypot(p_WP[0] - c[0], p_WP[1] - c[1]);
      if (!(rho < l)) return {Reachability::kRodTooShort, i, rho, l, 0};
    }
    check.reason = Reachability::kRodTooShort;
    return check;
  }
  for (int i = 0; i < 3; ++i) {
    if (config.h_m[i] < lim.slider_min_m) {
      return {Reachability::kSliderBelowStroke, i, config.h_m[i], lim.slider_min_m, 0};
    }
    if (config.h_m[i] > lim.slider_max_m) {
      return {Reachability::kSliderAboveStroke, i, config.h_m[i], lim.slider_max_m, 0};
    }
    if (config.leg_angle_rad[i] > lim.rod_angle_max_rad) {
      return {Reachability::kLegAngleLimit, i, config.leg_angle_rad[i], lim.rod_angle_max_rad, 0};
    }
  }
  const KinematicsStatus v = compute_velocity_kinematics(model, config, vel);
  if (v != KinematicsStatus::kOk) {
    int leg = -1;
    for (int i = 0; i < 3 && leg < 0; ++i) {
      if (!(std::abs(config.n_BD_W[i][2]) > kLegHorizontalTolerance * l)) leg = i;
    }
    return {Reachability::kActuationSingular, leg, leg >= 0 ? config.n_BD_W[leg][2] : 0.0,
            kLegHorizontalTolerance * l, 0};
  }
  check.jacobian_rcond = jacobian_rcond(vel.J_h_p);
  if (check.jacobian_rcond < lim.min_jacobian_rcond) {
    check.reason = Reachability::kIllConditioned;
    check.value = check.jacobian_rcond;
    check.limit = lim.min_jacobian_rcond;
  }
  return check;
}

/// The failure of a check as a sentence, e.g. "slider below stroke (leg 2:
/// h = -0.21 m < -0.2 m)": the one workspace-failure message of the delta, used
/// by the loop's pre-run check and the kinematics tables. Setup-time (builds a string).
inline std::string describe(const WorkspaceCheck& check) {
  pkm::detail::CheckValues values = pkm::detail::CheckValues::kNone;
  switch (check.reason) {
    case Reachability::kSliderBelowStroke: values = pkm::detail::CheckValues::kSliderBelow; break;
    case Reachability::kSliderAboveStroke: values = pkm::detail::CheckValues::kSliderAbove; break;
    case Reachability::kLegAngleLimit: values = pkm::detail::CheckValues::kAngle; break;
    case Reachability::kIllConditioned: values = pkm::detail::CheckValues::kRcond; break;
    default: break;
  }
  return pkm::detail::describe_check(to_string(check.reason), check.leg, values, check.value, check.limit);
}

}  // namespace pkm::delta
