#pragma once
/// \file identified_robot.hpp
/// A shipped 3-PRS as identification finds it: an offset platform COM,
/// products of inertia, rotor inertia and friction in every joint — what
/// `pkm identify` writes, and the truth the identification tests recover.
/// Needs pkm::io (it loads the shipped robot file).
#include <string>

#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::test {

inline prs3::Parameters<double> identified_style_robot(const std::string& name) {
  prs3::Parameters<double> p = io::load_robot(source_path("config/robots/" + name + ".yaml")).prs3;
  p.platform.com_B_m = Vec3<double>(0.004, -0.003, 0.012);
  p.platform.inertia_com_B(0, 1) = p.platform.inertia_com_B(1, 0) = 0.0012;
  p.platform.inertia_com_B(0, 2) = p.platform.inertia_com_B(2, 0) = -0.0008;
  p.actuator.rotor_inertia_kgm2 = 2e-6;  // 3.2 kg reflected at a 5 mm lead
  prs3::FrictionParameters<double>& f = p.friction;
  f.prismatic = {};
  f.prismatic.law = FrictionLaw::kCoulombViscous;
  f.prismatic.coulomb_N = 4.0;
  f.prismatic.viscous_Ns_per_m = 25.0;
  f.prismatic.mu = 0.05;
  f.prismatic.smoothing_velocity_m_s = 1e-3;
  f.revolute = {};
  f.revolute.law = FrictionLaw::kCoulomb;
  f.revolute.mu = 0.05;
  f.revolute.radius_m = 0.010;
  f.revolute.smoothing_velocity_m_s = 1e-3;
  f.spherical = f.revolute;
  f.spherical.radius_m = 0.0125;
  return p;
}

}  // namespace pkm::test
