/// \file firmware_header.cpp
/// Run file → C++ source for a firmware image (firmware_header.hpp).
#include "pkm/runs/firmware_header.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

#include "pkm/control/trajectory.hpp"
#include "pkm/runs/run_setup_error.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::runs {

namespace {

/// A double as a C++ literal that reads back as the same value.
std::string real(double v) {
  if (std::isnan(v)) return "std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(v)) return v > 0 ? "std::numeric_limits<double>::infinity()" : "-std::numeric_limits<double>::infinity()";
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  std::string s(text);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string vec3(const Vec3<double>& v) {
  return "pkm::Vec3<double>(" + real(v[0]) + ", " + real(v[1]) + ", " + real(v[2]) + ")";
}

std::string mat3(const Mat3<double>& m) {
  std::string s = "pkm::Mat3<double>{";
  for (int r = 0; r < 3; ++r) {
    s += r == 0 ? "{" : ", {";
    for (int c = 0; c < 3; ++c) s += (c == 0 ? "" : ", ") + real(m(r, c));
    s += "}";
  }
  return s + "}";
}

std::string boolean(bool b) { return b ? "true" : "false"; }

std::string array3(const std::array<double, 3>& a) {
  return "{" + real(a[0]) + ", " + real(a[1]) + ", " + real(a[2]) + "}";
}

const char* friction_law(FrictionLaw law) {
  switch (law) {
    case FrictionLaw::kNone: return "pkm::FrictionLaw::kNone";
    case FrictionLaw::kCoulomb: return "pkm::FrictionLaw::kCoulomb";
    case FrictionLaw::kCoulombViscous: return "pkm::FrictionLaw::kCoulombViscous";
    case FrictionLaw::kCoulombViscousStatic: return "pkm::FrictionLaw::kCoulombViscousStatic";
  }
  return "pkm::FrictionLaw::kNone";
}

std::string joint_friction(const JointFriction<double>& f, const std::string& indent) {
  std::ostringstream o;
  o << "{\n"
    << indent << "    .law = " << friction_law(f.law) << ",\n"
    << indent << "    .mu = " << real(f.mu) << ",\n"
    << indent << "    .coulomb_N = " << real(f.coulomb_N) << ",\n"
    << indent << "    .viscous_Ns_per_m = " << real(f.viscous_Ns_per_m) << ",\n"
    << indent << "    .mu_static = " << real(f.mu_static) << ",\n"
    << indent << "    .stribeck_velocity_m_s = " << real(f.stribeck_velocity_m_s) << ",\n"
    << indent << "    .radius_m = " << real(f.radius_m) << ",\n"
    << indent << "    .smooth = " << boolean(f.smooth) << ",\n"
    << indent << "    .smoothing_velocity_m_s = " << real(f.smoothing_velocity_m_s) << ",\n"
    << indent << "  }";
  return o.str();
}

std::string rigid_body(const RigidBodyInertia<double>& b) {
  return "{.mass_kg = " + real(b.mass_kg) + ", .com_B_m = " + vec3(b.com_B_m) +
         ", .inertia_com_B = " + mat3(b.inertia_com_B) + "}";
}

/// prs3::Parameters<double> as a designated aggregate initialiser (members in
/// declaration order, prs3/model.hpp).
std::string parameters(const prs3::Parameters<double>& p) {
  std::ostringstream o;
  const ActuatorParameters<double>& a = p.actuator;
  const Limits<double>& l = p.limits;
  o << "{\n"
    << "    .rotation_chart = "
    << (p.rotation_chart == RotationChart::kZyx ? "pkm::RotationChart::kZyx" : "pkm::RotationChart::kXyz") << ",\n"
    << "    .slider_branch = "
    << (p.slider_branch == SliderBranch::kAbove ? "pkm::SliderBranch::kAbove" : "pkm::SliderBranch::kBelow") << ",\n"
    << "    .base_radius_m = " << real(p.base_radius_m) << ",\n"
    << "    .platform_radius_m = " << real(p.platform_radius_m) << ",\n"
    << "    .rod_length_m = " << real(p.rod_length_m) << ",\n"
    << "    .column_azimuth_rad = " << array3(p.column_azimuth_rad) << ",\n"
    << "    .platform_joint_azimuth_rad = " << array3(p.platform_joint_azimuth_rad) << ",\n"
    << "    .gravity_W = " << vec3(p.gravity_W) << ",\n"
    << "    .platform = " << rigid_body(p.platform) << ",\n"
    << "    .payload = " << rigid_body(p.payload) << ",\n"
    << "    .rod = {.mass_kg = " << real(p.rod.mass_kg) << ", .com_from_slider_m = " << real(p.rod.com_from_slider_m)
    << ", .inertia_com_L = " << mat3(p.rod.inertia_com_L) << "},\n"
    << "    .slider_mass_kg = " << real(p.slider_mass_kg) << ",\n"
    << "    .actuator = {.screw_lead_m = " << real(a.screw_lead_m) << ", .efficiency = " << real(a.efficiency)
    << ", .rotor_inertia_kgm2 = " << real(a.rotor_inertia_kgm2) << ", .rated_torque_Nm = " << real(a.rated_torque_Nm)
    << ", .encoder_counts_per_rev = " << real(a.encoder_counts_per_rev)
    << ", .encoder_noise_counts = " << real(a.encoder_noise_counts) << "},\n"
    << "    .limits = {.slider_min_m = " << real(l.slider_min_m) << ", .slider_max_m = " << real(l.slider_max_m)
    << ", .rod_angle_max_rad = " << real(l.rod_angle_max_rad) << ", .force_max_N = " << real(l.force_max_N)
    << ", .min_jacobian_rcond = " << real(l.min_jacobian_rcond)
    << ", .slider_speed_max_m_s = " << real(l.slider_speed_max_m_s) << "},\n"
    << "    .friction = {\n"
    << "      .prismatic = " << joint_friction(p.friction.prismatic, "    ") << ",\n"
    << "      .revolute = " << joint_friction(p.friction.revolute, "    ") << ",\n"
    << "      .spherical = " << joint_friction(p.friction.spherical, "    ") << ",\n"
    << "    },\n"
    << "}";
  return o.str();
}

const char* controller_kind(rt::ControllerKind k) {
  switch (k) {
    case rt::ControllerKind::kJointPid: return "pkm::control::ControllerKind::kJointPid";
    case rt::ControllerKind::kComputedTorque: return "pkm::control::ControllerKind::kComputedTorque";
    case rt::ControllerKind::kSlidingMode: return "pkm::control::ControllerKind::kSlidingMode";
    case rt::ControllerKind::kDecoupling: return "pkm::control::ControllerKind::kDecoupling";
  }
  return "";
}

/// control::ControllerConfig (the controller step's part of the loop's
/// configuration) as a designated aggregate initialiser.
std::string controller_config(const rt::LoopConfig& c) {
  std::ostringstream o;
  o << "{\n"
    << "    .controller = " << controller_kind(c.controller) << ",\n"
    << "    .pid = {{\n";
  for (const auto& g : c.pid) {
    o << "        {.kp = " << real(g.kp) << ", .ki = " << real(g.ki) << ", .kd = " << real(g.kd)
      << ", .derivative_filter_s = " << real(g.derivative_filter_s) << ", .output_limit = " << real(g.output_limit)
      << ", .integral_limit = " << real(g.integral_limit) << "},\n";
  }
  const auto& ct = c.computed_torque;
  const auto& sm = c.sliding_mode;
  const auto& e = c.estimator;
  const auto& l = c.limits;
  o << "    }},\n"
    << "    .computed_torque = {.kp = " << vec3(ct.kp) << ", .kd = " << vec3(ct.kd) << ", .ki = " << vec3(ct.ki)
    << ", .integral_limit_m_s = " << real(ct.integral_limit_m_s) << "},\n"
    << "    .sliding_mode = {.c = " << vec3(sm.c) << ", .epsilon = " << vec3(sm.epsilon) << ", .kappa = "
    << vec3(sm.kappa) << ", .c_integral = " << vec3(sm.c_integral) << ", .boundary_layer = " << vec3(sm.boundary_layer)
    << "},\n"
    << "    .virtual_input = " << vec3(c.virtual_input) << ",\n"
    << "    .gravity_feedforward = " << boolean(c.gravity_feedforward) << ",\n"
    << "    .friction_feedforward = " << boolean(c.friction_feedforward) << ",\n"
    << "    .disturbance_compensation = " << boolean(c.disturbance_compensation) << ",\n"
    << "    .estimator = {.bandwidth_rad_s = " << real(e.bandwidth_rad_s) << ", .kind = "
    << (e.kind == control::EstimatorKind::kAlphaBeta ? "pkm::control::EstimatorKind::kAlphaBeta"
                                                     : "pkm::control::EstimatorKind::kModelObserver")
    << ", .estimate_disturbance = " << boolean(e.estimate_disturbance) << ", .latency_periods = " << e.latency_periods
    << "},\n"
    << "    .limits = {.force_max_N = " << real(l.force_max_N) << ", .slew_rate_max_N_per_s = "
    << real(l.slew_rate_max_N_per_s) << ", .slider_min_m = " << real(l.slider_min_m) << ", .slider_max_m = "
    << real(l.slider_max_m) << ", .slider_speed_max_m_s = " << real(l.slider_speed_max_m_s) << "},\n"
    << "    .encoder_offset_m = " << vec3(c.encoder_offset_m) << ",\n"
    << "}";
  return o.str();
}

/// The analytic trajectory as `inline constexpr <type> kTrajectory{…};`; a
/// table (CSV) is refused: the image would carry the whole file.
std::string trajectory(const RunConfig& cfg) {
  return std::visit(
      [&](const auto& k) -> std::string {
        using K = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<K, control::Huang2025SlidingMode>) {
          return "inline constexpr pkm::control::Huang2025SlidingMode kTrajectory{.z_gain_m_s2 = " +
                 real(k.z_gain_m_s2) + "};";
        } else if constexpr (std::is_same_v<K, control::Huang2025Experiment54>) {
          return "inline constexpr pkm::control::Huang2025Experiment54 kTrajectory{};";
        } else if constexpr (std::is_same_v<K, control::Huang2025Experiment55>) {
          return "inline constexpr pkm::control::Huang2025Experiment55 kTrajectory{};";
        } else if constexpr (std::is_same_v<K, control::Chen2021Cone>) {
          return "inline constexpr pkm::control::Chen2021Cone kTrajectory{.amplitude_rad = " + real(k.amplitude_rad) +
                 ", .omega_rad_s = " + real(k.omega_rad_s) + ", .z_m = " + real(k.z_m) + "};";
        } else if constexpr (std::is_same_v<K, control::Minh2020Circle>) {
          return "inline constexpr pkm::control::Minh2020Circle kTrajectory{.radius_m = " + real(k.radius_m) +
                 ", .frequency_hz = " + real(k.frequency_hz) + ", .z_m = " + real(k.z_m) + "};";
        } else if constexpr (std::is_same_v<K, control::QuinticMove>) {
          return "inline const pkm::control::QuinticMove kTrajectory{.start = " + vec3(k.start) + ", .goal = " +
                 vec3(k.goal) + ", .t0_s = " + real(k.t0_s) + ", .duration_s = " + real(k.duration_s) + "};";
        } else if constexpr (std::is_same_v<K, control::HoldPose>) {
          return "inline const pkm::control::HoldPose kTrajectory{.q = " + vec3(k.q) + "};";
        } else {
          throw RunSetupError(cfg.source_path + ": trajectory '" + cfg.trajectory_type +
                              "' is a table: a firmware image samples analytic trajectories only");
        }
      },
      cfg.loop.trajectory.kind);
}

/// What the firmware's RK4 plant does not model is refused, naming the key.
void check_firmware_plant(const RunConfig& cfg) {
  auto refuse = [&](const std::string& key, const std::string& why) {
    throw RunSetupError(cfg.source_path + ": " + key + ": " + why +
                        " (the firmware image's plant is the minimal-coordinate RK4 ODE without it)");
  };
  if (cfg.robot.mechanism != io::Mechanism::kPrs3) {
    throw RunSetupError(cfg.source_path + ": robot: " + cfg.robot.name +
                        " is not a 3-PRS (the firmware image runs the 3-PRS controller and plant)");
  }
  if (cfg.plant.friction) refuse("plant.friction", "slider friction");
  if (cfg.plant.disturbance != Disturbance::kNone) refuse("plant.disturbance", "a disturbance");
  if (cfg.plant.permille_torque || cfg.plant.feedback_latency) refuse("plant.drive_path", "the CAN path");
}

}  // namespace

std::string firmware_header_source(const RunConfig& cfg, const FirmwareHeaderOptions& options) {
  check_firmware_plant(cfg);
  // The plant's robot as assemble_run builds it: plant.robot or robot, the
  // run's encoder noise, then the mismatch factors (sim::Plant's own model).
  prs3::Parameters<double> plant = cfg.plant.robot ? cfg.plant.robot->prs3 : cfg.robot.prs3;
  plant.actuator.encoder_noise_counts = cfg.plant.encoder_noise_counts;
  const InertiaMismatch& m = cfg.plant.mismatch;
  plant = sim::scale_inertial_parameters(
      plant, {m.platform_mass, m.platform_inertia, m.rod_mass, m.rod_inertia, m.slider_mass, m.rotor_inertia});
  const sim::EndStopParameters& stops = cfg.plant.end_stops;

  std::ostringstream o;
  o << "// Generated by " << (options.generated_by.empty() ? "pkm firmware-header" : options.generated_by) << "\n"
    << "// (pkm::runs::firmware_header_source, include/pkm/runs/firmware_header.hpp). Do not edit:\n"
    << "// regenerate it; a test compares it with the run file (docs/firmware.md).\n"
    << "//\n"
    << "// Run '" << cfg.name << "': robot " << cfg.robot.name << ", " << rt::to_string(cfg.loop.controller)
    << ", trajectory " << cfg.trajectory_type << ", " << real(cfg.duration_s) << " s at " << real(cfg.rate_hz)
    << " Hz.\n"
    << "#pragma once\n\n"
    << "#include <cstdint>\n"
    << "#include <limits>\n\n"
    << "#include \"pkm/control/controller_config.hpp\"\n"
    << "#include \"pkm/control/trajectory.hpp\"\n"
    << "#include \"pkm/core/types.hpp\"\n"
    << "#include \"pkm/prs3/model.hpp\"\n\n"
    << "namespace " << options.namespace_name << " {\n\n"
    << "inline constexpr const char* kRunName = \"" << cfg.name << "\";\n"
    << "inline constexpr double kDurationS = " << real(cfg.duration_s) << ";\n"
    << "inline constexpr double kRateHz = " << real(cfg.rate_hz) << ";\n"
    << "/// initial_pose: where the plant starts, at rest (z [m], α [rad], β [rad]).\n"
    << "inline const pkm::Vec3<double> kInitialPose = " << vec3(cfg.initial_pose) << ";\n\n"
    << "/// The controller's robot (`robot`: " << cfg.robot.name << ").\n"
    << "inline const pkm::prs3::Parameters<double> kControllerRobot" << parameters(cfg.robot.prs3) << ";\n\n"
    << "/// The simulated plant's robot (`plant.robot`, else `robot`) with the run's\n"
    << "/// encoder noise and mismatch factors applied, as sim::Plant builds it.\n"
    << "inline const pkm::prs3::Parameters<double> kPlantRobot" << parameters(plant) << ";\n\n"
    << "/// controller:, estimator:, limits: (control/controller_config.hpp).\n"
    << "inline const pkm::control::ControllerConfig kController" << controller_config(cfg.loop) << ";\n\n"
    << "/// trajectory: (control/trajectory.hpp), sampled at t = k / kRateHz from the start.\n"
    << trajectory(cfg) << "\n"
    << "inline const pkm::Vec3<double> kTrajectoryOffset = " << vec3(cfg.loop.trajectory.offset) << ";\n\n"
    << "/// plant: the encoder noise generator's seed and the slider end stops (sim/end_stop.hpp).\n"
    << "inline constexpr std::uint64_t kPlantSeed = " << cfg.plant.seed << "u;\n"
    << "inline constexpr bool kEndStopsEnabled = " << boolean(stops.enabled) << ";\n"
    << "inline constexpr double kEndStopStiffnessNPerM = " << real(stops.stiffness_N_per_m) << ";\n"
    << "inline constexpr double kEndStopDampingSPerM = " << real(stops.damping_s_per_m) << ";\n"
    << "/// plant.method of the run file; the firmware plant is the RK4 ODE, so the host\n"
    << "/// comparison runs `pkm run --plant ode`.\n"
    << "inline constexpr const char* kPlantMethod = \""
    << (cfg.plant.method == PlantMethod::kOde ? "ode" : "ida") << "\";\n\n"
    << "}  // namespace " << options.namespace_name << "\n";
  return o.str();
}

}  // namespace pkm::runs
