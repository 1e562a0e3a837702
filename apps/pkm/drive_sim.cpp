/// \file drive_sim.cpp
/// `pkm drive-sim`: three CiA 402 servo drives (pkm::can::SimulatedDrive,
/// node ids 1–3) on a simulated 3-PRS, reachable over the socketcand
/// raw-mode protocol on a TCP port. Each SYNC advances the plant by one
/// communication period (0x1006, default 1 ms) with the torques the drives
/// apply, then the drives sample their TPDOs. While not every drive is in
/// Operation enabled the plant is held (brakes), so an idle machine does not fall.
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
#include "stop_signals.hpp"
#include "pkm/can/fault_injection.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/can/socketcand_server.hpp"
#include "pkm/can/units.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::app {
namespace {

struct DriveSimOptions {
  std::string robot;
  std::string listen{"127.0.0.1:29536"};
  double duration_s{0};
  double z_m{0}, alpha_deg{0}, beta_deg{0};
  std::optional<std::string> fault;  ///< --fault given (an empty string is an error)
  bool quiet{false};
};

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
  const double deg = 3.14159265358979323846 / 180;
  const Vec3<double> q0(o.z_m, o.alpha_deg * deg, o.beta_deg * deg);
  if (plant.reset(q0) != sim::SimStatus::kOk) throw UsageError("drive-sim: the start pose is not reachable");
  const can::DriveUnits units(plant.model());

  can::SocketcandServer server(host, static_cast<std::uint16_t>(port));
  std::array<can::SimulatedDrive, 3> drives;
  for (int i = 0; i < 3; ++i) {
    drives[i] = can::SimulatedDrive(static_cast<std::uint8_t>(i + 1), &server);
    drives[i].start(monotonic_us());
  }
  sim::SensorReadings readings;
  auto publish = [&] {
    const sim::MechanismState& s = plant.state();
    for (int i = 0; i < 3; ++i) {
      drives[i].set_position_counts(units.counts_from_position(s.h_m[i]));
      drives[i].set_velocity_counts(static_cast<std::int32_t>(s.hd_m_s[i] / units.metres_per_count()));
    }
  };
  publish();
  std::printf("pkm drive-sim: 3 CiA 402 drives (nodes 1-3) on %s, socketcand raw mode on %s:%u\n",
              robot.name.c_str(), host.c_str(), server.port());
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
          enabled = enabled && drives[i].state() == can::Cia402State::kOperationEnabled;
          F[i] = units.force_from_permille(drives[i].torque_actual_permille());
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
  app->add_option("--duration-s", o->duration_s, "stop after this many seconds (0: run until killed)");
  app->add_option("--z", o->z_m, "start pose z, m");
  app->add_option("--alpha-deg", o->alpha_deg, "start pose alpha, deg");
  app->add_option("--beta-deg", o->beta_deg, "start pose beta, deg");
  app->add_option("--fault", o->fault, "inject a drive fault: AXIS@SECONDS[:HEXCODE] (SYNC time)");
  app->add_flag("--quiet", o->quiet, "no summary at exit");
  app->footer(
      "Exit codes: 0 --duration-s reached, 2 usage or input error, 130 / 143 stopped by SIGINT / SIGTERM (every\n"
      "drive goes to Quick stop active with zero torque and is not enabled again, the drives answer 50 ms more,\n"
      "then the summary).");
  return {app, [o] { return run_drive_sim(*o); }};
}

}  // namespace pkm::app
