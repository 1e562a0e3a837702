/// \file can_rig.cpp
/// The CAN rig of a run: link, master, drives, start-up policy (can_rig.hpp).
#include "pkm/runs/can_rig.hpp"

#include <array>
#include <cmath>

#include "pkm/can/master_config.hpp"
#include "pkm/can/socketcand_transport.hpp"
#include "pkm/can/transport_error.hpp"
#include "pkm/can/units.hpp"
#include "pkm/runs/run_setup_error.hpp"

namespace pkm::runs {

std::unique_ptr<CanRig> open_can_rig(const RunConfig& cfg, const ActuatorParameters<double>& actuator,
                                     const can::HoldForce& preload, const std::string& url, bool lockstep) {
  auto rig = std::make_unique<CanRig>();
  rig->url = url;
  can::MasterConfig mc;
  mc.cycle_us = static_cast<std::uint32_t>(std::llround(static_cast<double>(cfg.loop.period_ns) * 1e-3));
  // 0x6072 just above the loop's force limit, so the drive clamps where the limiter saturates.
  const std::uint16_t limit = can::DriveUnits::permille_limit_for_force(actuator, cfg.loop.limits.force_max_N);
  for (int i = 0; i < 3; ++i) mc.drives[i].max_torque_permille = limit;
  const can::ConfigCheck check = can::validate(mc);
  if (!check.ok) throw RunSetupError(cfg.source_path + ": the CAN master cannot run this loop: " + check.message);
  const Vec3<double>& offset = cfg.loop.encoder_offset_m;  // h = counts · lead / cpr + offset, as the loop reads it
  const std::array<can::DriveUnits, 3> units{can::DriveUnits(actuator, limit, offset[0]),
                                             can::DriveUnits(actuator, limit, offset[1]),
                                             can::DriveUnits(actuator, limit, offset[2])};
  try {
    rig->transport = can::open_transport(url);
  } catch (const can::TransportError& e) {
    throw can::TransportError(std::string("--can ") + url + ": " + e.what() +
                              " (is the bus there? e.g. `pkm drive-sim --listen 127.0.0.1:PORT` for socketcand)");
  }
  rig->drives = std::make_unique<can::CanDrives>(mc, *rig->transport, units);
  rig->cycle.lockstep = lockstep;
  rig->startup = can::start_drives(*rig->drives, rig->cycle, preload);
  can::CanPlantOptions po;
  po.clock = &can::monotonic_us;
  po.lockstep = lockstep;
  po.feedback_timeout_us = rig->cycle.feedback_timeout_us;
  rig->plant = std::make_unique<can::CanDrivesPlant>(*rig->drives, 0, po);
  return rig;
}

bool stop_can_rig(CanRig& rig) {
  can::DriveCycleOptions stop = rig.cycle;
  stop.timeout_us = 1'000'000;
  return can::stop_drives(*rig.drives, stop);
}

}  // namespace pkm::runs
