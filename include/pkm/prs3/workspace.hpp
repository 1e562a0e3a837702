#pragma once
/// \file workspace.hpp
/// Is a pose reachable, and if not, why: rod length, slider stroke, rod angle
/// limit, singularities; and how well conditioned the actuation Jacobian is.

#include <Eigen/SVD>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>

#include "pkm/core/message_format.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/prs3/configuration.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/prs3/velocity_kinematics.hpp"

namespace pkm::prs3 {

enum class Reachability : std::uint8_t {
  kReachable = 0,
  kNonFinite,
  kRodTooShort,          ///< l < horizontal distance from column to joint
  kSliderBelowStroke,    ///< hᵢ < limits.slider_min_m
  kSliderAboveStroke,    ///< hᵢ > limits.slider_max_m
  kRodAngleLimit,        ///< |θᵢ| > limits.rod_angle_max_rad
  kActuationSingular,
  kConstraintSingular,
  kIllConditioned,       ///< rcond of the scaled Jacobian below limits.min_jacobian_rcond
};

constexpr std::string_view to_string(Reachability r) {
  switch (r) {
    case Reachability::kReachable: return "reachable";
    case Reachability::kNonFinite: return "non-finite pose";
    case Reachability::kRodTooShort: return "rod too short";
    case Reachability::kSliderBelowStroke: return "slider below stroke";
    case Reachability::kSliderAboveStroke: return "slider above stroke";
    case Reachability::kRodAngleLimit: return "rod angle limit";
    case Reachability::kActuationSingular: return "actuation singularity";
    case Reachability::kConstraintSingular: return "constraint singularity";
    case Reachability::kIllConditioned: return "ill-conditioned Jacobian";
  }
  return "unknown";
}

struct [[nodiscard]] WorkspaceCheck {
  Reachability reason{Reachability::kReachable};
  int leg{-1};            ///< the leg that failed (0-based), −1 if none / not leg-specific
  double value{0};        ///< the offending value (m or rad)
  double limit{0};        ///< the limit it broke
  double jacobian_rcond{0};  ///< σ_min/σ_max of ∂h/∂q · diag(1, 1/r, 1/r) (0 when not computed)
  bool reachable() const { return reason == Reachability::kReachable; }
};

/// Reciprocal condition number of the dimensionless actuation Jacobian
/// ∂h/∂q · diag(1, 1/r, 1/r): the angle columns are divided by the platform
/// radius r so every entry is m/m. Uses a fixed-size SVD (no heap).
inline double jacobian_rcond(const Model<double>& model, const Mat3<double>& J_h_q) {
  Mat3<double> scaled = J_h_q;
  const double r = model.parameters().platform_radius_m;
  scaled.col(1) /= r;
  scaled.col(2) /= r;
  const Eigen::JacobiSVD<Mat3<double>> svd(scaled);
  const Vec3<double> sv = svd.singularValues();
  return sv[0] > 0 ? sv[2] / sv[0] : 0.0;
}

/// Checks the pose q = (z, α, β) against geometry and limits; writes the
/// configuration and Jacobians it computed.
inline WorkspaceCheck check_pose(const Model<double>& model, const Vec3<double>& q,
                                 Configuration<double>& config, VelocityKinematics<double>& vel) {
  WorkspaceCheck check;
  const Limits<double>& lim = model.parameters().limits;
  const KinematicsStatus ik = compute_inverse_kinematics(model, q, config);
  if (ik == KinematicsStatus::kNonFiniteInput) {
    check.reason = Reachability::kNonFinite;
    return check;
  }
  if (ik == KinematicsStatus::kRodTooShort) {
    check.reason = Reachability::kRodTooShort;
    return check;
  }
  if (ik == KinematicsStatus::kConstraintSingular || ik == KinematicsStatus::kNotConverged) {
    check.reason = Reachability::kConstraintSingular;
    return check;
  }
  const Vec3<double> rod_angle = compute_rod_angles(model, config);
  for (int i = 0; i < 3; ++i) {
    if (config.h_m[i] < lim.slider_min_m) {
      return {Reachability::kSliderBelowStroke, i, config.h_m[i], lim.slider_min_m, 0};
    }
    if (config.h_m[i] > lim.slider_max_m) {
      return {Reachability::kSliderAboveStroke, i, config.h_m[i], lim.slider_max_m, 0};
    }
    if (std::abs(rod_angle[i]) > lim.rod_angle_max_rad) {
      return {Reachability::kRodAngleLimit, i, rod_angle[i], lim.rod_angle_max_rad, 0};
    }
  }
  const KinematicsStatus v = compute_velocity_kinematics(model, config, vel);
  if (v == KinematicsStatus::kActuationSingular) {
    check.reason = Reachability::kActuationSingular;
    return check;
  }
  if (v == KinematicsStatus::kConstraintSingular) {
    check.reason = Reachability::kConstraintSingular;
    return check;
  }
  check.jacobian_rcond = jacobian_rcond(model, vel.J_h_q);
  if (check.jacobian_rcond < lim.min_jacobian_rcond) {
    check.reason = Reachability::kIllConditioned;
    check.value = check.jacobian_rcond;
    check.limit = lim.min_jacobian_rcond;
  }
  return check;
}

/// The failure of a check as a sentence, e.g. "slider below stroke (leg 2:
/// h = -0.21 m < -0.2 m)": the one workspace-failure message of the 3-PRS, used
/// by the loop's pre-run check and the kinematics tables. Setup-time (builds a string).
inline std::string describe(const WorkspaceCheck& check) {
  pkm::detail::CheckValues values = pkm::detail::CheckValues::kNone;
  switch (check.reason) {
    case Reachability::kSliderBelowStroke: values = pkm::detail::CheckValues::kSliderBelow; break;
    case Reachability::kSliderAboveStroke: values = pkm::detail::CheckValues::kSliderAbove; break;
    case Reachability::kRodAngleLimit: values = pkm::detail::CheckValues::kAngleMagnitude; break;
    case Reachability::kIllConditioned: values = pkm::detail::CheckValues::kRcond; break;
    default: break;
  }
  return pkm::detail::describe_check(to_string(check.reason), check.leg, values, check.value, check.limit);
}

}  // namespace pkm::prs3
