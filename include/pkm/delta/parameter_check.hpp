#pragma once
/// \file parameter_check.hpp
/// Consistency checks on linear-delta parameters (Minh & Quyen 2020), the
/// counterpart of pkm/prs3/parameter_check.hpp, shared by every loader.
/// Setup-time only (builds strings); returns the first problem found, naming
/// the key in the robot-file spelling (docs/robot-format.md).

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "pkm/delta/model.hpp"
#include "pkm/prs3/parameter_check.hpp"  // ParameterProblem, detail::check_inertia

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
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p.column_azimuth_rad[i]))
      return ParameterProblem{"column_azimuths_deg", "entry " + std::to_string(i) + " is not finite"};
    for (int j = 0; j < i; ++j) {
      if (std::abs(std::remainder(p.column_azimuth_rad[i] - p.column_azimuth_rad[j],
                                  2 * std::numbers::pi)) < 1e-6)
        return ParameterProblem{"column_azimuths_deg", "columns " + std::to_string(j + 1) + " and " +
                                                           std::to_string(i + 1) + " coincide"};
    }
  }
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
  const auto& a = p.actuator;
  if (!positive(a.screw_lead_m))
    return ParameterProblem{"actuator.screw_lead", "must be > 0 m, got " + format_number(a.screw_lead_m)};
  if (!(a.efficiency > 0 && a.efficiency <= 1))
    return ParameterProblem{"actuator.efficiency", "must be in (0, 1], got " + format_number(a.efficiency)};
  if (!non_negative(a.rotor_inertia_kgm2))
    return ParameterProblem{"actuator.rotor_inertia",
                            "must be ≥ 0 kg·m², got " + format_number(a.rotor_inertia_kgm2)};
  if (!positive(a.rated_torque_Nm))
    return ParameterProblem{"actuator.rated_torque", "must be > 0 N·m, got " + format_number(a.rated_torque_Nm)};
  if (!positive(a.encoder_counts_per_rev))
    return ParameterProblem{"actuator.encoder_counts_per_rev",
                            "must be > 0, got " + format_number(a.encoder_counts_per_rev)};
  if (!non_negative(a.encoder_noise_counts))
    return ParameterProblem{"actuator.encoder_noise_counts",
                            "must be ≥ 0, got " + format_number(a.encoder_noise_counts)};
  const auto& lim = p.limits;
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
  return std::nullopt;
}

}  // namespace pkm
