#pragma once
/// \file parameter_check.hpp
/// Consistency checks on linear-delta parameters (Minh & Quyen 2020), the
/// counterpart of pkm/prs3/parameter_check.hpp (shared parts: core/parameter_check.hpp), shared by every loader.
/// Setup-time only (builds strings); returns the first problem found, naming
/// the key in the robot-file spelling (docs/robot-format.md).

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "pkm/delta/model.hpp"
#include "pkm/core/parameter_check.hpp"

namespace pkm {

/// The first inconsistency in `p`, or nothing when the parameters describe a
/// buildable linear delta.
inline std::optional<ParameterProblem> check_parameters(const delta::Parameters<double>& p) {
  using detail::format_number;
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!positive(p.base_radius_m))
    return ParameterProblem{"base_radius", "must be > 0 m, got " + format_number(p.base_radius_m)};
  if (!(std::isfinite(p.platform_radius_m) && p.platform_radius_m >= 0))
    return ParameterProblem{"platform_radius",
                            "must be ≥ 0 m, got " + format_number(p.platform_radius_m)};
  if (!positive(p.rod_length_m))
    return ParameterProblem{"rod_length", "must be > 0 m, got " + format_number(p.rod_length_m)};
  // Minh 2020 eq. (4) at x_p = y_p = 0: l² = (R − r)² + (dᵢ + z_p)², so the
  // centred platform is reachable only when l > |R − r|.
  const double gap = std::abs(p.base_radius_m - p.platform_radius_m);
  if (p.rod_length_m <= gap)
    return ParameterProblem{"rod_length", "l = " + format_number(p.rod_length_m) +
                                              " m is not longer than |R − r| = " +
                                              format_number(gap) +
                                              " m: the legs cannot reach the centred platform"};
  if (auto problem = check_column_azimuths(p.column_azimuth_rad)) return problem;
  if (!p.gravity_W.allFinite()) return ParameterProblem{"gravity", "is not finite"};
  if (!positive(p.platform_mass_kg))
    return ParameterProblem{"platform.mass", "must be > 0 kg, got " + format_number(p.platform_mass_kg)};
  if (!non_negative(p.payload_mass_kg))
    return ParameterProblem{"payload.mass", "must be ≥ 0 kg, got " + format_number(p.payload_mass_kg)};
  if (!non_negative(p.slider_mass_kg))
    return ParameterProblem{"slider.mass", "must be ≥ 0 kg, got " + format_number(p.slider_mass_kg)};
  if (!non_negative(p.leg_mass_kg))
    return ParameterProblem{"rod.mass", "must be ≥ 0 kg, got " + format_number(p.leg_mass_kg)};
  // A slender bar has zero axial inertia (Minh 2020 §5: diag(0, m l²/12, m l²/12)),
  // so positive semi-definite is enough here.
  if (auto why = detail::check_inertia(p.leg_inertia_com_L, false))
    return ParameterProblem{"rod.inertia", *why};
  if (auto problem = check_actuator_and_limits(p.actuator, p.limits)) return problem;
  return std::nullopt;
}

}  // namespace pkm
