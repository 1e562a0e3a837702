#pragma once
/// \file parameter_check.hpp
/// What every mechanism's parameter check shares: the problem type (the
/// robot-file key and what is wrong), the inertia and column-azimuth checks,
/// and the actuator and limits sections (core/actuator.hpp). Setup-time only
/// (builds strings); each mechanism's check_parameters (prs3/parameter_check.hpp,
/// delta/parameter_check.hpp) returns the first problem found, naming the key
/// in the robot-file spelling (docs/robot-format.md).

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "pkm/core/actuator.hpp"
#include "pkm/core/message_format.hpp"
#include "pkm/core/types.hpp"

namespace pkm {

struct ParameterProblem {
  std::string key;     ///< robot-file key, e.g. "platform.inertia"
  std::string reason;  ///< what is wrong, with the offending value
};

namespace detail {
/// A physically consistent rotational inertia about the COM: symmetric,
/// principal moments ≥ 0 (> 0 when `strict`), and each ≤ the sum of the other
/// two (triangle inequality).
inline std::optional<std::string> check_inertia(const Mat3<double>& inertia, bool strict) {
  if (!inertia.allFinite()) return "is not finite";
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1 + inertia.norm())) {
    return "is not symmetric";
  }
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(inertia);
  const Vec3<double> m = eig.eigenvalues();
  const double tol = 1e-12 * (1 + m.cwiseAbs().maxCoeff());
  if (m[0] < -tol) {
    return "is not positive semi-definite (smallest principal moment " + format_number(m[0]) + " kg·m² < 0)";
  }
  if (strict && m[0] <= tol) {
    // A moment that is positive but tiny (1e-300) is zero to this check's
    // tolerance: say so, with the tolerance, instead of "not positive".
    return "is singular: smallest principal moment " + format_number(m[0]) + " kg·m² is not above " +
           format_number(tol) + " kg·m² (1e-12 × (1 + largest)); a body needs a positive moment about every axis";
  }
  if (m[2] > m[0] + m[1] + tol) {
    return "violates the triangle inequality (principal moments " + format_number(m[0]) + ", " +
           format_number(m[1]) + ", " + format_number(m[2]) + ")";
  }
  return std::nullopt;
}
}  // namespace detail

/// Column azimuths (rad): finite and pairwise distinct; shared by every mechanism's check.
inline std::optional<ParameterProblem> check_column_azimuths(const std::array<double, 3>& azimuth_rad) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(azimuth_rad[i]))
      return ParameterProblem{"column_azimuths_deg", "entry " + std::to_string(i) + " is not finite"};
    for (int j = 0; j < i; ++j) {
      if (std::abs(std::remainder(azimuth_rad[i] - azimuth_rad[j], 2 * std::numbers::pi)) < 1e-6)
        return ParameterProblem{"column_azimuths_deg", "columns " + std::to_string(j + 1) + " and " +
                                                           std::to_string(i + 1) + " coincide"};
    }
  }
  return std::nullopt;
}

/// The actuator and limits sections, shared by every mechanism's check.
inline std::optional<ParameterProblem> check_actuator_and_limits(const ActuatorParameters<double>& actuator,
                                                                 const Limits<double>& limits) {
  using detail::format_number;
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  const auto& a = actuator;
  if (!positive(a.screw_lead_m))
    return ParameterProblem{"actuator.screw_lead", "must be > 0 m, got " + format_number(a.screw_lead_m)};
  if (!(a.efficiency > 0 && a.efficiency <= 1))
    return ParameterProblem{"actuator.efficiency", "must be in (0, 1], got " + format_number(a.efficiency)};
  if (!non_negative(a.rotor_inertia_kgm2))
    return ParameterProblem{"actuator.rotor_inertia",
                            "must be ≥ 0 kg·m², got " + format_number(a.rotor_inertia_kgm2)};
  if (!positive(a.rated_torque_Nm))
    return ParameterProblem{"actuator.rated_torque", "must be > 0 N·m, got " + format_number(a.rated_torque_Nm)};
  if (!positive(a.encoder_counts_per_rev) || a.encoder_counts_per_rev != std::floor(a.encoder_counts_per_rev))
    return ParameterProblem{"actuator.encoder_counts_per_rev",
                            "must be a whole number > 0, got " + format_number(a.encoder_counts_per_rev)};
  if (!non_negative(a.encoder_noise_counts))
    return ParameterProblem{"actuator.encoder_noise_counts",
                            "must be ≥ 0, got " + format_number(a.encoder_noise_counts)};
  const auto& lim = limits;
  if (!(lim.slider_min_m < lim.slider_max_m))
    return ParameterProblem{"limits.slider_min", "slider_min " + format_number(lim.slider_min_m) +
                                                     " m must be below slider_max " +
                                                     format_number(lim.slider_max_m) + " m"};
  if (!(lim.rod_angle_max_rad > 0 && lim.rod_angle_max_rad <= std::numbers::pi / 2 + 1e-12))
    return ParameterProblem{"limits.rod_angle_max_deg",
                            "must be in (0, 90] degrees, got " +
                                format_number(lim.rod_angle_max_rad * 180 / std::numbers::pi)};
  if (!(lim.force_max_N > 0))
    return ParameterProblem{"limits.force_max", "must be > 0 N, got " + format_number(lim.force_max_N)};
  if (!(lim.slider_speed_max_m_s > 0))
    return ParameterProblem{"limits.slider_speed_max",
                            "must be > 0 m/s (.inf for none), got " + format_number(lim.slider_speed_max_m_s)};
  // The velocity actual value 0x606C is an INT32 in counts/s too.
  if (std::isfinite(lim.slider_speed_max_m_s)) {
    const double counts_per_s = lim.slider_speed_max_m_s / a.screw_lead_m * a.encoder_counts_per_rev;
    if (!(counts_per_s < 2147483647.0))
      return ParameterProblem{"limits.slider_speed_max",
                              format_number(lim.slider_speed_max_m_s) + " m/s is " + format_number(counts_per_s) +
                                  " counts/s, beyond the 32-bit velocity object 0x606C (2^31 − 1)"};
  }
  // The CiA 402 position actual value 0x6064 is an INT32: the encoder counts of
  // every height of the stroke must fit (issue #18, defect 2: 2^27 counts/rev
  // on a 5 mm lead wrapped inside a 1.2 m stroke).
  const double stroke_end_m = std::max(std::abs(lim.slider_min_m), std::abs(lim.slider_max_m));
  if (std::isfinite(stroke_end_m)) {
    const double counts = stroke_end_m / a.screw_lead_m * a.encoder_counts_per_rev;
    if (!(counts < 2147483647.0))
      return ParameterProblem{"actuator.encoder_counts_per_rev",
                              format_number(a.encoder_counts_per_rev) + " counts/rev puts the stroke end |h| = " +
                                  format_number(stroke_end_m) + " m at " + format_number(counts) +
                                  " counts, beyond the 32-bit position object 0x6064 (2^31 − 1)"};
  }
  return std::nullopt;
}

}  // namespace pkm
