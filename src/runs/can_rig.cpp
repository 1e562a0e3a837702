/// \file can_rig.cpp
/// The CAN rig of a run: link, master, drives, start-up policy (can_rig.hpp).
#include "pkm/runs/can_rig.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "pkm/can/master_config.hpp"
#include "pkm/can/socketcand_transport.hpp"
#include "pkm/can/transport_error.hpp"
#include "pkm/can/units.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/runs/run_setup_error.hpp"

namespace pkm::runs {

BusDescription bus_for_run(const RunConfig& cfg, const std::string& bus_file) {
  BusContext context;
  context.actuator = cfg.robot.prs3.actuator;
  context.force_max_N = cfg.loop.limits.force_max_N;
  context.cycle_us = static_cast<std::uint32_t>(std::llround(static_cast<double>(cfg.loop.period_ns) * 1e-3));
  if (!bus_file.empty()) return load_bus_description(bus_file, context);
  if (cfg.bus) return *cfg.bus;
  return default_bus_description(context);
}

can::StartupCheck prs3_startup_check(const prs3::Model<double>& model, const Vec3<double>& initial_pose,
                                     const StartupPolicy& policy, const std::string& bus_source) {
  const std::string where = bus_source.empty() ? std::string("the default bus (nodes 1-3, offsets 0)") : bus_source;
  return [&model, initial_pose, policy, where](const can::DriveSensors& s) -> std::string {
    char buf[512];
    const Limits<double>& lim = model.parameters().limits;
    for (int i = 0; i < 3; ++i) {
      if (!(s.h_m[i] >= lim.slider_min_m && s.h_m[i] <= lim.slider_max_m)) {
        std::snprintf(buf, sizeof buf,
                      "slider %d reads h = %.6f m (%d counts), outside the stroke [%.4f, %.4f] m: the encoder offset or "
                      "homing in %s does not match this machine",
                      i, s.h_m[i], s.encoder_counts[i], lim.slider_min_m, lim.slider_max_m, where.c_str());
        return buf;
      }
    }
    prs3::Configuration<double> config;
    Mat3<double> J;
    const prs3::ForwardKinematicsReport fk = prs3::compute_forward_kinematics(model, s.h_m, initial_pose, config, J);
    if (fk.status != KinematicsStatus::kOk || !fk.platform_upright) {
      std::snprintf(buf, sizeof buf,
                    "the slider heights h = (%.6f, %.6f, %.6f) m are not an assembled pose of the robot (forward "
                    "kinematics from the initial pose: %s%s): check the encoder offsets or homing in %s",
                    s.h_m[0], s.h_m[1], s.h_m[2], std::string(to_string(fk.status)).c_str(),
                    fk.status == KinematicsStatus::kOk ? ", platform upside down" : "", where.c_str());
      return buf;
    }
    const Vec3<double> d = config.q - initial_pose;
    if (std::abs(d[0]) > policy.max_position_error_m || std::abs(d[1]) > policy.max_angle_error_rad ||
        std::abs(d[2]) > policy.max_angle_error_rad) {
      std::snprintf(buf, sizeof buf,
                    "the slider heights h = (%.6f, %.6f, %.6f) m give the pose (z, alpha, beta) = (%.6f m, %.5f rad, "
                    "%.5f rad), %.3f mm / %.5f rad / %.5f rad from the run's initial pose (allowed %.3f mm, %.5f rad): "
                    "the machine is not where the run starts, or the encoder offsets or homing in %s do not match it",
                    s.h_m[0], s.h_m[1], s.h_m[2], config.q[0], config.q[1], config.q[2], 1e3 * d[0], d[1], d[2],
                    1e3 * policy.max_position_error_m, policy.max_angle_error_rad, where.c_str());
      return buf;
    }
    return {};
  };
}

std::unique_ptr<CanRig> open_can_rig(const RunConfig& cfg, const BusDescription& bus, const prs3::Model<double>& model,
                                     const std::string& url, bool lockstep) {
  auto rig = std::make_unique<CanRig>();
  rig->bus = bus;
  rig->url = url.empty() ? bus.url : url;
  if (rig->url.empty())
    throw RunSetupError(cfg.source_path + ": no CAN link: give --can URL or `url:` in the bus description");
  const can::MasterConfig& mc = bus.master;
  const std::uint32_t cycle_us =
      static_cast<std::uint32_t>(std::llround(static_cast<double>(cfg.loop.period_ns) * 1e-3));
  if (mc.cycle_us != cycle_us)
    throw RunSetupError((bus.source.empty() ? cfg.source_path : bus.source) + ": the bus runs a " +
                        std::to_string(mc.cycle_us) + " us SYNC, the loop a " + std::to_string(cycle_us) + " us cycle");
  const can::ConfigCheck ok = can::validate(mc);
  if (!ok.ok) throw RunSetupError(cfg.source_path + ": the CAN master cannot run this loop: " + ok.message);
  std::array<can::DriveUnits, 3> units;
  std::array<can::InnerLoopModel, 3> loops;
  for (int i = 0; i < 3; ++i) {
    units[i] = bus.axes[i].units;
    loops[i] = bus.axes[i].inner_loop;
  }
  try {
    rig->transport = can::open_transport(rig->url);
  } catch (const can::TransportError& e) {
    throw can::TransportError(std::string("--can ") + rig->url + ": " + e.what() +
                              " (is the bus there? e.g. `pkm drive-sim --listen 127.0.0.1:PORT` for socketcand)");
  }
  rig->drives = std::make_unique<can::CanDrives>(mc, *rig->transport, units, loops);
  rig->cycle.lockstep = lockstep;
  // Homing runs inside the start-up (SDO, before NMT start): its timeouts on top of the 10 s.
  can::TimeUs homing_us = 0;
  for (int i = 0; i < 3; ++i) homing_us = std::max(homing_us, mc.drives[i].homing.method != 0 ? mc.drives[i].homing.timeout_us : can::TimeUs{0});
  rig->cycle.timeout_us += homing_us;
  rig->startup = can::start_drives(*rig->drives, rig->cycle, can::holding_force_preload(model),
                                   prs3_startup_check(model, cfg.initial_pose, bus.startup, bus.source));
  can::CanPlantOptions po;
  po.clock = &can::monotonic_us;
  po.lockstep = lockstep;
  po.feedback_timeout_us = rig->cycle.feedback_timeout_us;
  // The loop reads counts in the robot's units with the run's offsets (controller_config.hpp).
  po.loop_units = std::array<can::DriveUnits, 3>{};
  for (int i = 0; i < 3; ++i)
    (*po.loop_units)[i] = can::DriveUnits(cfg.robot.prs3.actuator, 1000, cfg.loop.encoder_offset_m[i]);
  rig->plant = std::make_unique<can::CanDrivesPlant>(*rig->drives, 0, po);
  return rig;
}

bool stop_can_rig(CanRig& rig) {
  can::DriveCycleOptions stop = rig.cycle;
  stop.timeout_us = 1'000'000;
  return can::stop_drives(*rig.drives, stop);
}

}  // namespace pkm::runs
