#pragma once
/// \file parameter_check.hpp
/// Consistency checks on 3-PRS parameters, shared by every loader (the shared
/// parts are in core/parameter_check.hpp). Setup-time only (builds strings);
/// returns the first problem found, naming the key in the robot-file spelling
/// (docs/robot-format.md).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "pkm/core/parameter_check.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm {

/// The first inconsistency in `p`, or nothing when the parameters describe a
/// buildable machine.
inline std::optional<ParameterProblem> check_parameters(const prs3::Parameters<double>& p) {
  using detail::format_number;
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!positive(p.base_radius_m))
    return ParameterProblem{"base_radius", "must be > 0 m, got " + format_number(p.base_radius_m)};
  if (!positive(p.platform_radius_m))
    return ParameterProblem{"platform_radius",
                            "must be > 0 m, got " + format_number(p.platform_radius_m)};
  if (!positive(p.rod_length_m))
    return ParameterProblem{"rod_length", "must be > 0 m, got " + format_number(p.rod_length_m)};
  const double gap = std::abs(p.base_radius_m - p.platform_radius_m);
  if (p.rod_length_m <= gap)
    return ParameterProblem{"rod_length", "l = " + format_number(p.rod_length_m) +
                                              " m is not longer than |R − r| = " +
                                              format_number(gap) +
                                              " m: the rods cannot reach the platform"};
  if (auto problem = check_column_azimuths(p.column_azimuth_rad)) return problem;
  if (!p.gravity_W.allFinite()) return ParameterProblem{"gravity", "is not finite"};
  if (!positive(p.platform.mass_kg))
    return ParameterProblem{"platform.mass", "must be > 0 kg, got " + format_number(p.platform.mass_kg)};
  if (auto why = detail::check_inertia(p.platform.inertia_com_B, true))
    return ParameterProblem{"platform.inertia", *why};
  if (!p.platform.com_B_m.allFinite()) return ParameterProblem{"platform.com", "is not finite"};
  if (!non_negative(p.payload.mass_kg))
    return ParameterProblem{"payload.mass", "must be ≥ 0 kg, got " + format_number(p.payload.mass_kg)};
  if (auto why = detail::check_inertia(p.payload.inertia_com_B, false))
    return ParameterProblem{"payload.inertia", *why};
  if (!non_negative(p.rod.mass_kg))
    return ParameterProblem{"rod.mass", "must be ≥ 0 kg, got " + format_number(p.rod.mass_kg)};
  if (!(p.rod.com_from_slider_m >= 0 && p.rod.com_from_slider_m <= p.rod_length_m))
    return ParameterProblem{"rod.com_from_slider", "must lie on the rod, in [0, " +
                                                       format_number(p.rod_length_m) + "] m, got " +
                                                       format_number(p.rod.com_from_slider_m)};
  if (auto why = detail::check_inertia(p.rod.inertia_com_L, false))
    return ParameterProblem{"rod.inertia", *why};
  if (!non_negative(p.slider_mass_kg))
    return ParameterProblem{"slider.mass", "must be ≥ 0 kg, got " + format_number(p.slider_mass_kg)};
  if (auto problem = check_actuator_and_limits(p.actuator, p.limits)) return problem;
  const std::pair<const char*, const JointFriction<double>*> joints[] = {
      {"friction.prismatic", &p.friction.prismatic},
      {"friction.revolute", &p.friction.revolute},
      {"friction.spherical", &p.friction.spherical}};
  for (const auto& [name, f] : joints) {
    if (f->law == FrictionLaw::kNone) continue;
    const std::string key(name);
    if (!non_negative(f->mu)) return ParameterProblem{key + ".mu", "must be ≥ 0, got " + format_number(f->mu)};
    if (!non_negative(f->coulomb_N))
      return ParameterProblem{key + ".coulomb", "must be ≥ 0 N, got " + format_number(f->coulomb_N)};
    if (!non_negative(f->viscous_Ns_per_m))
      return ParameterProblem{key + ".viscous", "must be ≥ 0 N·s/m, got " + format_number(f->viscous_Ns_per_m)};
    if (f->law == FrictionLaw::kCoulombViscousStatic) {
      if (!(f->mu_static >= f->mu))
        return ParameterProblem{key + ".mu_static", "the static coefficient " + format_number(f->mu_static) +
                                                        " must be ≥ mu " + format_number(f->mu)};
      if (!positive(f->stribeck_velocity_m_s))
        return ParameterProblem{key + ".stribeck_velocity",
                                "must be > 0 m/s, got " + format_number(f->stribeck_velocity_m_s)};
    }
    if (f->smooth && !positive(f->smoothing_velocity_m_s))
      return ParameterProblem{key + ".smoothing_velocity",
                              "must be > 0 m/s, got " + format_number(f->smoothing_velocity_m_s)};
    if (f != &p.friction.prismatic && !positive(f->radius_m))
      return ParameterProblem{key + ".radius", "a revolute or spherical joint's friction needs its radius > 0 m "
                                               "(Chen 2021 eq. (51)–(52)), got " + format_number(f->radius_m)};
  }
  return std::nullopt;
}

/// The first difference in the geometry and the drive units between two
/// 3-PRS robots, or nothing when they are the same machine up to their
/// inertial, payload, friction and drive-force parameters: what a simulated
/// plant may differ in from the controller's robot while the controller's
/// encoder decoding and kinematics stay right (docs/control.md, plant.robot).
/// Compared: rotation chart, slider branch, base and platform radius, rod
/// length, column and platform-joint azimuths, screw lead, encoder counts
/// per revolution; to 1e-12 relative (a written robot file's degrees give the
/// radians back to 1 ulp, io/robot_writer.hpp). `problem.key` is the
/// robot-file key, the reason gives both values (`a` first).
inline std::optional<ParameterProblem> check_same_geometry(const prs3::Parameters<double>& a,
                                                           const prs3::Parameters<double>& b) {
  using detail::format_number;
  auto same = [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)}); };
  auto differs = [](const char* key, const std::string& x, const std::string& y) {
    return ParameterProblem{key, x + " against " + y};
  };
  if (a.rotation_chart != b.rotation_chart)
    return differs("rotation_chart", a.rotation_chart == RotationChart::kZyx ? "zyx" : "xyz",
                   b.rotation_chart == RotationChart::kZyx ? "zyx" : "xyz");
  if (a.slider_branch != b.slider_branch)
    return differs("slider_branch", a.slider_branch == prs3::SliderBranch::kAbove ? "above" : "below",
                   b.slider_branch == prs3::SliderBranch::kAbove ? "above" : "below");
  const std::pair<const char*, std::pair<double, double>> lengths[] = {
      {"base_radius", {a.base_radius_m, b.base_radius_m}},
      {"platform_radius", {a.platform_radius_m, b.platform_radius_m}},
      {"rod_length", {a.rod_length_m, b.rod_length_m}},
      {"actuator.screw_lead", {a.actuator.screw_lead_m, b.actuator.screw_lead_m}}};
  for (const auto& [key, v] : lengths) {
    if (!same(v.first, v.second)) return differs(key, format_number(v.first) + " m", format_number(v.second) + " m");
  }
  for (int i = 0; i < 3; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double deg = 180 / std::numbers::pi;
    if (!same(std::remainder(a.column_azimuth_rad[k] - b.column_azimuth_rad[k], 2 * std::numbers::pi), 0))
      return differs("column_azimuths_deg", format_number(a.column_azimuth_rad[k] * deg) + "°",
                     format_number(b.column_azimuth_rad[k] * deg) + "° (column " + std::to_string(i + 1) + ")");
    if (!same(std::remainder(a.platform_joint_azimuth_rad[k] - b.platform_joint_azimuth_rad[k], 2 * std::numbers::pi), 0))
      return differs("platform_joint_azimuths_deg", format_number(a.platform_joint_azimuth_rad[k] * deg) + "°",
                     format_number(b.platform_joint_azimuth_rad[k] * deg) + "° (joint " + std::to_string(i + 1) + ")");
  }
  if (!same(a.actuator.encoder_counts_per_rev, b.actuator.encoder_counts_per_rev))
    return differs("actuator.encoder_counts_per_rev", format_number(a.actuator.encoder_counts_per_rev),
                   format_number(b.actuator.encoder_counts_per_rev));
  return std::nullopt;
}

}  // namespace pkm
