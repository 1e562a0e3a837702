/// \file mjcf.cpp
/// Writing a 3-PRS as MJCF, MuJoCo's model format (docs/robot-format.md §MJCF
/// export). The bodies and frames are the URDF export's (urdf.cpp): the same
/// zero configuration, the same link frames, the same negligible inertia.

#include "pkm/io/mjcf.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>

#include "pkm/io/urdf.hpp"

namespace pkm::io {

namespace {

/// Shortest text that reads back as the same double.
std::string num(double v) {
  if (v == 0) return "0";  // also turns -0 into 0
  char buffer[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

std::string triple(double a, double b, double c) { return num(a) + " " + num(b) + " " + num(c); }
std::string triple(const Vec3<double>& v) { return triple(v[0], v[1], v[2]); }

/// MJCF quaternion "w x y z" of a rotation.
std::string quat(const Mat3<double>& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// `<inertial>` with the full tensor about the COM, in the body frame.
std::string inertial(double mass, const Vec3<double>& com, const Mat3<double>& I) {
  return "<inertial pos=\"" + triple(com) + "\" mass=\"" + num(mass) + "\" fullinertia=\"" +
         triple(I(0, 0), I(1, 1), I(2, 2)) + " " + triple(I(0, 1), I(0, 2), I(1, 2)) + "\"/>";
}

Mat3<double> rot_z(double a) { return Eigen::AngleAxisd(a, Vec3<double>::UnitZ()).toRotationMatrix(); }
Mat3<double> rot_y(double a) { return Eigen::AngleAxisd(a, Vec3<double>::UnitY()).toRotationMatrix(); }

}  // namespace

std::string write_prs3_mjcf(const prs3::Parameters<double>& p, const std::string& robot_name) {
  const double R = p.base_radius_m, r = p.platform_radius_m, l = p.rod_length_m;
  const double s = p.slider_branch == prs3::SliderBranch::kAbove ? 1.0 : -1.0;
  // Zero configuration = home pose, as write_prs3_urdf: sliders at h = 0, the
  // platform level and centred at z = −s √(l² − (R − r)²); rod i leans from
  // A = R u to B = r u, in its column frame along Ry(θ) e_x with
  // θ = atan2(s √(l² − (R − r)²), r − R).
  const double vertical = std::sqrt(std::max(0.0, l * l - (R - r) * (R - r)));
  const double theta = std::atan2(s * vertical, r - R);
  // Limits as write_prs3_urdf's (docs/robot-format.md §Limits): the stroke, the
  // rod angle |θ_rod| ≤ θ_max about the hinge angle of a vertical rod, the
  // force limit as the motors' ctrlrange. What the robot leaves unlimited stays
  // unlimited (MuJoCo clamps ctrl to ctrlrange: a made-up limit would change
  // the dynamics).
  const bool force_limited = std::isfinite(p.limits.force_max_N);
  const bool stroke = std::isfinite(p.limits.slider_min_m) && std::isfinite(p.limits.slider_max_m);
  const bool rod_limited = std::isfinite(p.limits.rod_angle_max_rad) && p.limits.rod_angle_max_rad < std::numbers::pi;
  const double rod_centre = s * std::numbers::pi / 2 - theta;
  // The rotor J_m moves with the slider as a mass J_m (2π/P)² that has no
  // weight (docs/dynamics.md §1, Wang 2016 eq. (21)): MuJoCo's joint armature.
  const double lead_factor = 2 * std::numbers::pi / p.actuator.screw_lead_m;
  const double armature_kg = p.actuator.rotor_inertia_kgm2 * lead_factor * lead_factor;
  // A slender rod's axial moment may be 0; MuJoCo needs a positive definite
  // tensor, and that moment enters no dynamics (the rod turns about its hinge
  // only): lifted to the negligible value, as in the URDF.
  Mat3<double> rod_inertia = p.rod.inertia_com_L;
  if (rod_inertia(0, 0) < kUrdfNegligibleInertiaKgm2) rod_inertia(0, 0) = kUrdfNegligibleInertiaKgm2;
  const Mat3<double> slider_inertia = kUrdfNegligibleInertiaKgm2 * Mat3<double>::Identity();
  // Shapes for viewing only (contype = conaffinity = 0: no contacts), sized as
  // the URDF's (urdf.cpp shapes_for).
  const double rod_radius = l / 40, rod_clearance = l / 10, slider_side = l / 8;
  const double column_radius = slider_side / 4;
  const double column_offset = slider_side / 2 + slider_side / 8 + column_radius;
  const double column_bottom = stroke ? p.limits.slider_min_m - slider_side / 2 : -l;
  const double column_top = stroke ? p.limits.slider_max_m + slider_side / 2 : l;

  std::ostringstream out;
  const std::string name = xml_escaped(robot_name);
  // The name goes into the model attribute only (an XML comment cannot hold "--").
  out << "<!-- 3-PRS written by pkmcore (write_prs3_mjcf); convention:\n"
      << "     docs/robot-format.md §MJCF export (the frames of its URDF export). Zero configuration =\n"
      << "     home pose (sliders at h = 0, platform level at z = " << num(-s * vertical) << " m). The platform\n"
      << "     hangs from rod 1 by a ball joint; <equality><connect> closes the spherical joints of legs 2\n"
      << "     and 3. Motors: slider force along +Z in N. Shapes are for viewing (no contacts). -->\n"
      << "<mujoco model=\"" << name << "\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n"
      << "  <option timestep=\"" << num(kMjcfTimestepS) << "\" gravity=\"" << triple(p.gravity_W) << "\"/>\n"
      << "  <default>\n"
      << "    <geom contype=\"0\" conaffinity=\"0\"/>\n"
      << "  </default>\n"
      << "  <worldbody>\n"
      << "    <!-- base frame W: origin at the centre of the column circle, Z up; the three columns -->\n"
      << "    <body name=\"base\">\n";
  for (int i = 0; i < 3; ++i) {
    const double phi = p.column_azimuth_rad[i], at = R + column_offset;
    const double x = at * std::cos(phi), y = at * std::sin(phi);
    out << "      <geom name=\"column_" << i + 1 << "\" type=\"cylinder\" size=\"" << num(column_radius)
        << "\" fromto=\"" << triple(x, y, column_bottom) << " " << triple(x, y, column_top)
        << "\" rgba=\"0.6 0.6 0.6 1\"/>\n";
  }
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    const double phi = p.column_azimuth_rad[i];
    const std::string in = "      ";
    out << in << "<!-- leg " << n << " -->\n"
        << in << "<body name=\"slider_" << n << "\" pos=\"" << triple(R * std::cos(phi), R * std::sin(phi), 0)
        << "\" quat=\"" << quat(rot_z(phi)) << "\">\n"
        << in << "  <joint name=\"slider_" << n << "\" type=\"slide\" axis=\"0 0 1\"";
    if (stroke) out << " range=\"" << num(p.limits.slider_min_m) << " " << num(p.limits.slider_max_m) << "\"";
    if (armature_kg > 0) out << " armature=\"" << num(armature_kg) << "\"";
    out << "/>\n"
        << in << "  " << inertial(p.slider_mass_kg, Vec3<double>::Zero(), slider_inertia) << "\n"
        << in << "  <geom type=\"box\" size=\"" << triple(slider_side / 2, slider_side / 2, slider_side / 2)
        << "\" rgba=\"0.2 0.4 0.8 1\"/>\n"
        << in << "  <body name=\"rod_" << n << "\" quat=\"" << quat(rot_y(theta)) << "\">\n"
        << in << "    <joint name=\"rod_" << n << "\" type=\"hinge\" axis=\"0 1 0\"";
    if (rod_limited)
      out << " range=\"" << num(rod_centre - p.limits.rod_angle_max_rad) << " "
          << num(rod_centre + p.limits.rod_angle_max_rad) << "\"";
    out << "/>\n"
        << in << "    " << inertial(p.rod.mass_kg, Vec3<double>(p.rod.com_from_slider_m, 0, 0), rod_inertia) << "\n"
        << in << "    <geom type=\"cylinder\" size=\"" << num(rod_radius) << "\" fromto=\""
        << triple(rod_clearance, 0, 0) << " " << triple(l - rod_clearance, 0, 0) << "\" rgba=\"0.9 0.6 0.1 1\"/>\n"
        << in << "    <site name=\"rod_" << n << "_tip\" pos=\"" << triple(l, 0, 0) << "\"/>\n";
    if (i == 0) {
      // The platform (frame P: level at the home pose, so its quat in rod 1 is
      // the inverse of rod 1's world rotation Rz(φ₁) Ry(θ)) hangs from the tip
      // of rod 1 by a ball joint at b₁ = r u'₁.
      const Mat3<double> R_rod_P = (rot_z(phi) * rot_y(theta)).transpose();  // P in rod 1's frame, at home
      const Vec3<double> b1(r * std::cos(p.platform_joint_azimuth_rad[0]),
                            r * std::sin(p.platform_joint_azimuth_rad[0]), 0);
      const Vec3<double> p_rod_P = Vec3<double>(l, 0, 0) - R_rod_P * b1;
      const std::string pin = in + "    ";
      out << pin << "<body name=\"platform\" pos=\"" << triple(p_rod_P) << "\" quat=\"" << quat(R_rod_P) << "\">\n"
          << pin << "  <joint name=\"leg_1_sphere\" type=\"ball\" pos=\"" << triple(b1) << "\"/>\n"
          << pin << "  " << inertial(p.platform.mass_kg, p.platform.com_B_m, p.platform.inertia_com_B) << "\n"
          << pin << "  <geom type=\"cylinder\" size=\"" << num(0.8 * r) << " " << num(rod_radius)
          << "\" rgba=\"0.3 0.7 0.3 1\"/>\n";
      for (int k = 0; k < 3; ++k) {
        const double psi = p.platform_joint_azimuth_rad[k];
        out << pin << "  <site name=\"platform_joint_" << k + 1 << "\" pos=\""
            << triple(r * std::cos(psi), r * std::sin(psi), 0) << "\"/>\n";
      }
      const bool has_payload =
          p.payload.mass_kg != 0 || !p.payload.com_B_m.isZero(0) || !p.payload.inertia_com_B.isZero(0);
      if (has_payload)
        out << pin << "  <body name=\"payload\">\n"
            << pin << "    " << inertial(p.payload.mass_kg, p.payload.com_B_m, p.payload.inertia_com_B) << "\n"
            << pin << "  </body>\n";
      out << pin << "</body>\n";
    }
    out << in << "  </body>\n" << in << "</body>\n";
  }
  out << "    </body>\n"
      << "  </worldbody>\n"
      << "  <!-- loop closures: the spherical joints of legs 2 and 3 (the rod tip on the platform joint) -->\n"
      << "  <equality>\n";
  for (int i = 1; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    out << "    <connect name=\"leg_" << n << "_sphere\" site1=\"rod_" << n << "_tip\" site2=\"platform_joint_" << n
        << "\"/>\n";
  }
  out << "  </equality>\n"
      << "  <!-- actuated joints: the slider force along +Z in N (ball screw: motor torque F P / (2π η),\n"
      << "       Huang 2025 eq. (56)) -->\n"
      << "  <actuator>\n";
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    out << "    <motor name=\"motor_" << n << "\" joint=\"slider_" << n << "\" gear=\"1\"";
    if (force_limited) out << " ctrlrange=\"" << num(-p.limits.force_max_N) << " " << num(p.limits.force_max_N) << "\"";
    out << "/>\n";
  }
  out << "  </actuator>\n"
      << "</mujoco>\n";
  return out.str();
}

}  // namespace pkm::io
