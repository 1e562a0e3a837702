/// \file drive_sim.cpp
/// `pkm drive-sim`: three CiA 402 servo drives (pkm::can::SimulatedDrive) on
/// a simulated 3-PRS, reachable over the socketcand raw-mode protocol on a
/// TCP port: node ids 1–3 in CST, or the drives a bus description describes
/// (--bus: node ids, modes with their inner loops, encoders with direction and
/// counts per revolution, absolute with the stored offset or incremental from
/// 0 at power-on, a home switch at the homing height). Each SYNC advances the
/// plant by one communication period (0x1006, default 1 ms) with the torques
/// the drives apply, then the drives sample their TPDOs. While not every drive
/// is in Operation enabled in a cyclic mode the plant is held (brakes), so an
/// idle machine does not fall; a home-switch search moves its slider at the
/// search speed (the pose follows by forward kinematics, at rest).
/// Faults can be injected at a time: --fault AXIS@SECONDS[:CODE].
/// SIGINT/SIGTERM (issue #18): every drive goes to Quick stop active (torque
/// 0) at once and refuses to be enabled again (SimulatedDrive::quick_stop),
/// the drives keep answering for 50 ms so a master sees the stop in their
/// TPDOs, then the summary and exit 128 + the signal.

#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "values.hpp"
#include "stop_signals.hpp"
#include "pkm/can/fault_injection.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/can/socketcand_server.hpp"
#include "pkm/can/units.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/runs/bus_config.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::app {
namespace {

struct DriveSimOptions {
  std::string robot;
  std::string listen{"127.0.0.1:29536"};
  double duration_s{0};
  double z_m{0}, alpha_rad{0}, beta_rad{0};
  std::optional<std::string> fault;  ///< --fault given (an empty string is an error)
  std::string bus_file;
  std::string supported_modes;       ///< --supported-modes: 0x6502 of every drive
  bool no_home_switch{false};
  bool quiet{false};
};

/// The drive-side settings of one slider from a bus description: the drive's
/// inner loop in its own units (‰ of rated torque per count, per count/s),
/// the encoder the drive counts with.
can::SimulatedDriveOptions drive_options(const runs::BusAxis& axis, const can::DriveConfig& d, double h_start_m,
                                         bool home_switch, can::DriveUnits& encoder) {
  can::SimulatedDriveOptions o;
  const can::DriveUnits& u = axis.units;
  // F = k Δh, Δh = d · Δcounts / counts_per_metre, ‰ = 1000 d F τ/F / τ_rated: d cancels.
  const double permille_per_N = 1000.0 * u.torque_per_force_m() / u.rated_torque_Nm();
  const double per_count = permille_per_N / u.counts_per_metre();
  o.csp_kp_permille_per_count = axis.inner_loop.kp_N_per_m * per_count;
  o.csp_kd_permille_per_count_per_s = axis.inner_loop.kd_N_s_per_m * per_count;
  o.csv_kv_permille_per_count_per_s = axis.inner_loop.kv_N_s_per_m * per_count;
  o.counts_per_rev = u.encoder_counts_per_rev();
  encoder = u;
  if (axis.encoder == runs::EncoderKind::kIncremental) {
    encoder.set_offset(h_start_m);  // an incremental encoder counts from 0 where the slider is at power-on
  }
  const bool switch_method = d.homing.method >= 19 && d.homing.method <= 22;
  o.has_home_switch = home_switch && switch_method;
  o.home_switch_counts = encoder.counts_from_position(axis.home_height_m);
  return o;
}

can::TimeUs monotonic_us() {
  timespec ts;
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return can::TimeUs(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

int run_drive_sim(const DriveSimOptions& o) {
  const StopSignals signals;
  const io::RobotDescription robot = load_robot_argument(o.robot);
  if (robot.mechanism != io::Mechanism::kPrs3) throw UsageError("drive-sim: the robot must be a 3-PRS");
  const auto colon = o.listen.rfind(':');
  if (colon == std::string::npos) throw UsageError("--listen: expected HOST:PORT, got '" + o.listen + "'");
  const std::string host = o.listen.substr(0, colon);
  const int port = std::stoi(o.listen.substr(colon + 1));
  if (port < 0 || port > 65535) throw UsageError("--listen: port must be 0..65535");

  int fault_axis = -1;
  double fault_at_s = 0;
  unsigned fault_code = 0x2310;
  if (o.fault) {
    std::string why;
    const std::optional<can::FaultInjection> f = can::parse_fault_injection(*o.fault, why);
    if (!f) throw UsageError("--fault: " + why + " (AXIS@SECONDS[:HEXCODE], AXIS 0..2)");
    fault_axis = f->axis;
    fault_at_s = f->at_s;
    fault_code = f->code;
  }

  sim::PlantOptions popt;
  popt.method = sim::Method::kOde;
  popt.encoder_noise = false;
  sim::Plant plant(robot.prs3, popt);
  const Vec3<double> q0(o.z_m, o.alpha_rad, o.beta_rad);
  check_start_pose(robot.prs3, q0, "--z/--alpha/--beta");
  if (plant.reset(q0) != sim::SimStatus::kOk) throw UsageError("drive-sim: the start pose is not reachable");

  // The drives: a bus description's, or today's nodes 1–3 in CST.
  runs::BusContext context;
  context.actuator = robot.prs3.actuator;
  context.cycle_us = 0;  // the drives follow whatever SYNC period the master writes (0x1006)
  const runs::BusDescription bus =
      o.bus_file.empty() ? runs::default_bus_description(context) : runs::load_bus_description(o.bus_file, context);
  std::optional<std::uint32_t> modes;
  if (!o.supported_modes.empty()) {
    std::size_t used = 0;
    unsigned long v = 0;
    try {
      v = std::stoul(o.supported_modes, &used, 0);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != o.supported_modes.size() || v > 0xFFFFFFFFul)
      throw UsageError("--supported-modes: expected a 0x6502 value such as 0x3A0, got '" + o.supported_modes + "'");
    modes = static_cast<std::uint32_t>(v);
  }
  can::SocketcandServer server(host, static_cast<std::uint16_t>(port));
  std::array<can::SimulatedDrive, 3> drives;
  std::array<can::DriveUnits, 3> units;  // the drives' encoders and torque scaling, slider i
  for (int i = 0; i < 3; ++i) {
    can::SimulatedDriveOptions opt =
        drive_options(bus.axes[i], bus.master.drives[i], plant.state().h_m[i], !o.no_home_switch, units[i]);
    if (modes) opt.supported_modes = *modes;
    drives[i] = can::SimulatedDrive(bus.master.drives[i].node_id, &server, opt);
    drives[i].start(monotonic_us());
  }
  sim::SensorReadings readings;
  auto publish = [&] {
    const sim::MechanismState& s = plant.state();
    for (int i = 0; i < 3; ++i) {
      drives[i].set_position_counts(units[i].counts_from_position(s.h_m[i]));
      drives[i].set_velocity_counts(units[i].counts_from_velocity(s.hd_m_s[i]));
    }
  };
  publish();
  // A home-switch search moves its slider (kinematically: the plant is held, at rest, at the new heights).
  prs3::Configuration<double> fk_config;
  Mat3<double> fk_J;
  can::TimeUs last_homing_us = monotonic_us();
  auto homing_motion = [&](can::TimeUs now) {
    const double dt = static_cast<double>(now - last_homing_us) * 1e-6;
    last_homing_us = now;
    Vec3<double> h = plant.state().h_m;
    bool moved = false;
    for (int i = 0; i < 3; ++i) {
      if (const std::int32_t v = drives[i].homing_velocity_counts_per_s(); v != 0) {
        h[i] += units[i].velocity_from_counts(v) * dt;
        moved = true;
      }
    }
    if (!moved) return;
    const prs3::ForwardKinematicsReport fk =
        prs3::compute_forward_kinematics(plant.model(), h, plant.state().q, fk_config, fk_J);
    if (fk.status != KinematicsStatus::kOk || plant.reset(fk_config.q) != sim::SimStatus::kOk) {
      for (auto& d : drives) d.inject_fault(0x6320, true);  // the search left the workspace
      return;
    }
    publish();
  };
  std::printf("pkm drive-sim: 3 CiA 402 drives (nodes %u, %u, %u; %s, %s, %s) on %s, socketcand raw mode on %s:%u\n",
              unsigned{bus.master.drives[0].node_id}, unsigned{bus.master.drives[1].node_id},
              unsigned{bus.master.drives[2].node_id}, std::string(can::to_string(bus.master.drives[0].mode)).c_str(),
              std::string(can::to_string(bus.master.drives[1].mode)).c_str(),
              std::string(can::to_string(bus.master.drives[2].mode)).c_str(), robot.name.c_str(), host.c_str(),
              server.port());
  std::fflush(stdout);

  const can::TimeUs t_start = monotonic_us();
  std::size_t syncs = 0;
  bool fault_done = fault_axis < 0;
  can::TimeUs stopping_since = -1;  // a stop signal came: the drives are in quick stop since then
  for (;;) {
    server.service(1);
    const can::TimeUs now = monotonic_us();
    if (stopping_since < 0 && g_stop_requested.load(std::memory_order_acquire)) {
      for (auto& d : drives) d.quick_stop();
      stopping_since = now;
    }
    if (stopping_since >= 0 && now - stopping_since > 50'000) break;
    can::Frame f;
    while (server.receive(f, nullptr)) {
      if (f.id == 0x080 && !f.is_error()) {
        // One period per SYNC with the torques applied since the last one.
        bool enabled = true;
        Vec3<double> F;
        for (int i = 0; i < 3; ++i) {
          const std::int8_t mode = drives[i].mode_display();
          enabled = enabled && drives[i].state() == can::Cia402State::kOperationEnabled && mode >= 8 && mode <= 10;
          F[i] = units[i].force_from_permille(drives[i].torque_actual_permille());
        }
        const std::uint32_t period_us = drives[0].value(0x1006, 0);
        const double dt = (period_us > 0 ? period_us : 1000) * 1e-6;
        if (enabled) {
          if (plant.step(F, dt, readings) != sim::SimStatus::kOk) {
            for (auto& d : drives) d.inject_fault(0x6320, true);  // plant left its valid range
          }
          publish();
        }
        ++syncs;
        if (!fault_done && syncs * dt >= fault_at_s) {
          drives[fault_axis].inject_fault(static_cast<std::uint16_t>(fault_code));
          fault_done = true;
        }
      }
      for (auto& d : drives) d.on_frame(f, now);
    }
    for (auto& d : drives) d.poll(now);
    homing_motion(now);
    if (o.duration_s > 0 && now - t_start > static_cast<can::TimeUs>(o.duration_s * 1e6)) break;
  }
  if (!o.quiet) std::printf("pkm drive-sim: %zu SYNCs, plant t = %.3f s\n", syncs, plant.state().t_s);
  if (stopping_since >= 0) {
    std::printf("pkm drive-sim: stopped by signal %d: drives quick-stopped and held off, torque 0 (states %s, %s, %s)\n",
                g_stop_signal.load(), std::string(can::to_string(drives[0].state())).c_str(),
                std::string(can::to_string(drives[1].state())).c_str(),
                std::string(can::to_string(drives[2].state())).c_str());
    std::fflush(stdout);
    return 128 + g_stop_signal.load();
  }
  return kExitOk;
}

}  // namespace

Command add_drive_sim_command(CLI::App& pkm) {
  auto o = std::make_shared<DriveSimOptions>();
  CLI::App* app = pkm.add_subcommand("drive-sim", "simulated CiA 402 drives on a simulated plant, over socketcand/TCP");
  app->add_option("--robot", o->robot, kRobotHelp)->required();
  app->add_option("--listen", o->listen, "HOST:PORT to listen on (port 0: any)")->capture_default_str();
  app->add_option("--duration,--duration-s", o->duration_s,
                  "stop after this many seconds (0: run until killed); --duration-s: the earlier spelling")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--z", o->z_m, "start pose z, m")->transform(si_number(Quantity::kLength));
  CLI::Option* alpha = app->add_option("--alpha", o->alpha_rad, "start pose alpha, rad (suffix deg for degrees)")
                           ->transform(si_number(Quantity::kAngle));
  CLI::Option* beta = app->add_option("--beta", o->beta_rad, "start pose beta, rad (suffix deg for degrees)")
                          ->transform(si_number(Quantity::kAngle));
  // The spellings before issue #16, degree-valued as they were.
  app->add_option("--alpha-deg", o->alpha_rad, "deprecated: start pose alpha in deg (use --alpha 20deg)")
      ->transform(si_number(Quantity::kAngle, true))
      ->excludes(alpha);
  app->add_option("--beta-deg", o->beta_rad, "deprecated: start pose beta in deg (use --beta 20deg)")
      ->transform(si_number(Quantity::kAngle, true))
      ->excludes(beta);
  app->add_option("--fault", o->fault, "inject a drive fault: AXIS@SECONDS[:HEXCODE] (SYNC time)");
  app->add_option("--bus", o->bus_file,
                  "bus description (config/buses/*.yaml): play the drives it describes (node ids, modes with their "
                  "inner loops, encoders, homing); default nodes 1-3 in CST")
      ->check(CLI::ExistingFile);
  app->add_option("--supported-modes", o->supported_modes,
                  "0x6502 every drive reports (default 0x3A0: csp csv cst hm), e.g. 0x200 for a CST-only drive");
  app->add_flag("--no-home-switch", o->no_home_switch, "the home switch never triggers (a homing that times out)");
  app->add_flag("--quiet", o->quiet, "no summary at exit");
  app->footer(
      "Exit codes: 0 --duration reached, 2 usage or input error, 130 / 143 stopped by SIGINT / SIGTERM (every\n"
      "drive goes to Quick stop active with zero torque and is not enabled again, the drives answer 50 ms more,\n"
      "then the summary).");
  return {app, [o] { return run_drive_sim(*o); }};
}

}  // namespace pkm::app
