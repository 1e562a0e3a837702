/// \file robot_writer.cpp
/// prs3 parameters → robot YAML (docs/robot-format.md).

#include "pkm/io/robot_writer.hpp"

#include "pkm/io/output_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "pkm/io/csv.hpp"

namespace pkm::io {

namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  return format_csv_number(v);
}

std::string vec3(const Vec3<double>& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

std::string six(const Mat3<double>& I) {
  return "[" + num(I(0, 0)) + ", " + num(I(1, 1)) + ", " + num(I(2, 2)) + ", " + num(I(0, 1)) + ", " +
         num(I(0, 2)) + ", " + num(I(1, 2)) + "]";
}

std::string degrees(const std::array<double, 3>& rad) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) s += (i ? ", " : "") + num(rad[static_cast<std::size_t>(i)] * 180.0 / std::numbers::pi);
  return s + "]";
}

const char* law_name(FrictionLaw law) {
  switch (law) {
    case FrictionLaw::kNone: return "none";
    case FrictionLaw::kCoulomb: return "coulomb";
    case FrictionLaw::kCoulombViscous: return "coulomb_viscous";
    case FrictionLaw::kCoulombViscousStatic: return "coulomb_viscous_static";
  }
  return "none";
}

std::string joint(const JointFriction<double>& f) {
  std::ostringstream o;
  o << "{law: " << law_name(f.law) << ", mu: " << num(f.mu) << ", coulomb: " << num(f.coulomb_N)
    << ", viscous: " << num(f.viscous_Ns_per_m) << ", mu_static: " << num(f.mu_static)
    << ", stribeck_velocity: " << num(f.stribeck_velocity_m_s) << ", radius: " << num(f.radius_m)
    << ", smooth: " << (f.smooth ? "true" : "false") << ", smoothing_velocity: " << num(f.smoothing_velocity_m_s)
    << "}";
  return o.str();
}

}  // namespace

std::string robot_yaml(const prs3::Parameters<double>& p, const std::string& comment) {
  std::ostringstream o;
  std::istringstream c(comment);
  for (std::string line; std::getline(c, line);) o << "# " << line << "\n";
  o << "# Format: docs/robot-format.md (written by pkm::io::save_robot).\n";
  o << "mechanism: prs3\n";
  o << "rotation_chart: " << (p.rotation_chart == RotationChart::kZyx ? "zyx" : "xyz") << "\n";
  o << "slider_branch: " << (p.slider_branch == prs3::SliderBranch::kAbove ? "above" : "below") << "\n";
  o << "base_radius: " << num(p.base_radius_m) << "\n";
  o << "platform_radius: " << num(p.platform_radius_m) << "\n";
  o << "rod_length: " << num(p.rod_length_m) << "\n";
  o << "column_azimuths_deg: " << degrees(p.column_azimuth_rad) << "\n";
  o << "platform_joint_azimuths_deg: " << degrees(p.platform_joint_azimuth_rad) << "\n";
  o << "gravity: " << vec3(p.gravity_W) << "\n";
  o << "platform:\n  mass: " << num(p.platform.mass_kg) << "\n  com: " << vec3(p.platform.com_B_m)
    << "\n  inertia: " << six(p.platform.inertia_com_B) << "\n";
  o << "rod:\n  mass: " << num(p.rod.mass_kg) << "\n  com_from_slider: " << num(p.rod.com_from_slider_m)
    << "\n  inertia: " << six(p.rod.inertia_com_L) << "\n";
  o << "slider:\n  mass: " << num(p.slider_mass_kg) << "\n";
  o << "payload:\n  mass: " << num(p.payload.mass_kg) << "\n  com: " << vec3(p.payload.com_B_m)
    << "\n  inertia: " << six(p.payload.inertia_com_B) << "\n";
  const prs3::ActuatorParameters<double>& a = p.actuator;
  o << "actuator:\n  screw_lead: " << num(a.screw_lead_m) << "\n  efficiency: " << num(a.efficiency)
    << "\n  rotor_inertia: " << num(a.rotor_inertia_kgm2) << "\n  rated_torque: " << num(a.rated_torque_Nm)
    << "\n  encoder_counts_per_rev: " << num(a.encoder_counts_per_rev)
    << "\n  encoder_noise_counts: " << num(a.encoder_noise_counts) << "\n";
  const prs3::Limits<double>& l = p.limits;
  o << "limits:\n  slider_min: " << num(l.slider_min_m) << "\n  slider_max: " << num(l.slider_max_m)
    << "\n  rod_angle_max_deg: " << num(l.rod_angle_max_rad * 180.0 / std::numbers::pi)
    << "\n  force_max: " << num(l.force_max_N) << "\n  min_jacobian_rcond: " << num(l.min_jacobian_rcond)
    << "\n  slider_speed_max: " << num(l.slider_speed_max_m_s) << "\n";
  o << "friction:\n  prismatic: " << joint(p.friction.prismatic) << "\n  revolute: " << joint(p.friction.revolute)
    << "\n  spherical: " << joint(p.friction.spherical) << "\n";
  return o.str();
}

void save_robot(const prs3::Parameters<double>& p, const std::string& path, const std::string& comment) {
  // Beside `path` (the rename stays on one file system), created exclusively
  // (io/output_file.hpp); renamed only once it loads.
  const PartialFile file = create_partial_file(path);
  {
    std::ofstream out(file.temporary);
    out << robot_yaml(p, comment);
    out.close();
    if (!out) {
      discard_partial_file(file);
      throw std::runtime_error(path + ": error while writing robot file");
    }
  }
  try {
    (void)load_robot(file.temporary);
  } catch (const RobotFileError& e) {
    discard_partial_file(file);
    throw RobotFileError(path, e.key(), e.reason() + " (the file does not load; not written)", e.line());
  }
  commit_partial_file(file, path);
}

}  // namespace pkm::io
