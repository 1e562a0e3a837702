#pragma once
/// \file parameter_check.hpp
/// Consistency checks on 3-PRS parameters, shared by every loader. Setup-time
/// only (builds strings); returns the first problem found, naming the key in
/// the robot-file spelling (docs/robot-format.md).

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "pkm/prs3/model.hpp"

namespace pkm {

struct ParameterProblem {
  std::string key;     ///< robot-file key, e.g. "platform.inertia"
  std::string reason;  ///< what is wrong, with the offending value
};

namespace detail {
inline std::string format_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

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
  if (m[0] < -tol || (strict && m[0] <= tol)) {
    return "is not positive definite (smallest principal moment " + format_number(m[0]) + " kg·m²)";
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
inline std::optional<ParameterProblem> check_actuator_and_limits(const prs3::ActuatorParameters<double>& actuator,
                                                                 const prs3::Limits<double>& limits) {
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
  if (!positive(a.encoder_counts_per_rev))
    return ParameterProblem{"actuator.encoder_counts_per_rev",
                            "must be > 0, got " + format_number(a.encoder_counts_per_rev)};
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
  return std::nullopt;
}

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

}  // namespace pkm
